// Autosave and the list of stored projects, in IndexedDB: each project is the bytes the editor
// writes (`WebEditor.projectBytes`, images included), a title, a thumbnail and a date. The page
// never reads a project itself: the bytes go back to the editor as they came out.
//
// Writes are queued one at a time and the newest document always wins, so an edit made while a
// write is in flight is stored right after it and a closed tab loses at most the write under way.

const DB_NAME = 'monster-mash';
const DB_VERSION = 1;
/** Projects kept; the oldest beyond this are dropped when a new one is stored. */
export const MAX_PROJECTS = 40;
/** Where autosave lived before projects (one sketch file's text in localStorage). */
export const LEGACY_KEY = 'monster-mash/sketch-v1';

function request(r) {
  return new Promise((resolve, reject) => {
    r.onsuccess = () => resolve(r.result);
    r.onerror = () => reject(r.error);
  });
}
function done(tx) {
  return new Promise((resolve, reject) => {
    tx.oncomplete = () => resolve();
    tx.onerror = () => reject(tx.error);
    tx.onabort = () => reject(tx.error ?? new DOMException('The write was aborted', 'AbortError'));
  });
}

export class ProjectStore {
  /** Opens the database; rejects where IndexedDB is missing or refused (private modes). */
  static async open() {
    if (!globalThis.indexedDB) throw new Error('this browser has no IndexedDB');
    const r = indexedDB.open(DB_NAME, DB_VERSION);
    r.onupgradeneeded = () => {
      const db = r.result;
      if (!db.objectStoreNames.contains('projects')) {
        db.createObjectStore('projects', { keyPath: 'id' }).createIndex('updated', 'updated');
      }
      if (!db.objectStoreNames.contains('meta')) db.createObjectStore('meta');
    };
    const store = new ProjectStore(await request(r));
    return store;
  }

  constructor(db) {
    this.db = db;
    this.current = null; // id of the project being edited
    this.pending = null; // newest unsaved record
    this.writing = null; // promise of the write in flight
    this.onError = () => {};
    this.onSaved = () => {};
  }

  /** The id and bytes of the project last edited, or null. */
  async last() {
    const tx = this.db.transaction(['meta', 'projects']);
    const id = await request(tx.objectStore('meta').get('current'));
    if (id == null) return null;
    const p = await request(tx.objectStore('projects').get(id));
    return p ? { id: p.id, bytes: p.bytes } : null;
  }

  /** All stored projects, newest first, without their bytes. */
  async list() {
    const tx = this.db.transaction('projects');
    const all = await request(tx.objectStore('projects').getAll());
    return all
      .map(({ id, title, updated, thumb, size }) => ({ id, title, updated, thumb, size }))
      .sort((a, b) => b.updated - a.updated);
  }

  async bytes(id) {
    const p = await request(this.db.transaction('projects').objectStore('projects').get(id));
    return p?.bytes ?? null;
  }

  async remove(id) {
    const tx = this.db.transaction('projects', 'readwrite');
    tx.objectStore('projects').delete(id);
    await done(tx);
  }

  /** Work from now on goes into a new entry (the one before is kept). */
  startNew() {
    this.current = newId();
  }

  /** Makes `id` the project being edited. */
  use(id) {
    this.current = id;
  }

  /** Queues `record` ({title, bytes, thumb}) as the current project's newest state. Resolves
   *  when it (or a newer one) is stored; failures go to `onError` (a quota error among them). */
  save(record) {
    if (this.current == null) this.startNew();
    this.pending = { ...record, id: this.current, updated: Date.now(), size: record.bytes.byteLength };
    if (!this.writing) this.writing = this.flush().finally(() => { this.writing = null; });
    return this.writing;
  }

  async flush() {
    while (this.pending) {
      const p = this.pending;
      this.pending = null;
      try {
        const tx = this.db.transaction(['projects', 'meta'], 'readwrite');
        tx.objectStore('projects').put(p);
        tx.objectStore('meta').put(p.id, 'current');
        await done(tx);
        this.onSaved();
        await this.prune();
      } catch (err) {
        this.onError(err);
      }
    }
  }

  async prune() {
    const list = await this.list();
    if (list.length <= MAX_PROJECTS) return;
    const tx = this.db.transaction('projects', 'readwrite');
    for (const p of list.slice(MAX_PROJECTS)) if (p.id !== this.current) tx.objectStore('projects').delete(p.id);
    await done(tx);
  }
}

/** Where IndexedDB is missing or refused: the current project only, in localStorage (a few MB,
 *  so a big image may not fit; the quota error then says so). */
export class LocalStore {
  static KEY = 'monster-mash/project-v1';

  constructor() {
    this.current = 'local';
    this.writing = null;
    this.onError = () => {};
    this.onSaved = () => {};
  }

  async last() {
    const text = localStorage.getItem(LocalStore.KEY);
    return text == null ? null : { id: 'local', bytes: new TextEncoder().encode(text) };
  }

  async list() {
    const text = localStorage.getItem(LocalStore.KEY);
    return text == null ? [] : [{ id: 'local', title: '', updated: Date.now(), thumb: null, size: text.length }];
  }

  async bytes() { return (await this.last())?.bytes ?? null; }
  async remove() { localStorage.removeItem(LocalStore.KEY); }
  startNew() {}
  use() {}

  save(record) {
    try {
      localStorage.setItem(LocalStore.KEY, new TextDecoder().decode(record.bytes));
      this.onSaved();
    } catch (err) {
      this.onError(err);
    }
    return Promise.resolve();
  }
}

function newId() {
  return `${Date.now().toString(36)}-${Math.random().toString(36).slice(2, 10)}`;
}

/** Whether `err` says the storage is full. */
export function isQuotaError(err) {
  return err?.name === 'QuotaExceededError' || err?.code === 22 || /quota/i.test(String(err?.message ?? ''));
}
