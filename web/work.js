// Work coming in and going out of the page: where projects are kept, share links, the tracing
// image and the open screen. The editor decides what and when (its `autosave`, `share` and
// `tracingImage` effects); this module carries it out with the browser's storage, clipboard and
// image decoders. It reads no format: projects are the editor's bytes, stored as they came out.
import { ProjectStore, LocalStore, LEGACY_KEY, isQuotaError } from './storage.js';
import { ProjectsDialog } from './projects.js';

const $ = (id) => document.getElementById(id);
const now = () => performance.now();

let ctx = null; // { editor, run, showMessage, requestDraw, syncToolbar, scene() }
let store = null; // IndexedDB, else localStorage
let projects = null; // the open screen
let image = null; // the tracing image as decoded ({w, h, rgba}), kept to restore a lost device
let background = null; // the background image, likewise
let storageFailed = false;

/** Opens the store; what was last edited (`saved`) or an autosave from before projects
 *  (`legacy`, a sketch file's text), so the page knows whether to show the example. */
export async function openStore() {
  try {
    store = await ProjectStore.open();
  } catch (err) {
    store = new LocalStore();
    setTimeout(() => ctx?.showMessage(`Projects are kept in a smaller store in this browser (${err?.message ?? err}): save big ones to files.`, 8000, 'error'));
  }
  store.onError = onStorageError;
  store.onSaved = () => { storageFailed = false; };
  let saved = null;
  try { saved = await store.last(); } catch (_) { /* unreadable: start as on a first visit */ }
  let legacy = null;
  if (!saved) { try { legacy = localStorage.getItem(LEGACY_KEY); } catch (_) { /* storage denied */ } }
  return { saved, legacy };
}

export function attachWork(c) {
  ctx = c;
  const { editor, run } = c;
  projects = new ProjectsDialog(c.projectsEl, store, {
    open: (id) => openStored(id),
    remove: (id) => store.remove(id),
    newProject: () => run(editor.command('newProject', now())),
    current: () => store.current,
    message: (text) => c.showMessage(text, 8000, 'error'),
  });
  $('title').addEventListener('change', (e) => run(editor.title(e.target.value, now())));
  $('title').addEventListener('keydown', (e) => { if (e.key === 'Enter' || e.key === 'Escape') e.target.blur(); });
  $('share-close').addEventListener('click', () => { $('share').hidden = true; });
  $('storage-save').addEventListener('click', () => { $('storage').hidden = true; run(editor.command('save', now())); });
  $('storage-close').addEventListener('click', () => { $('storage').hidden = true; });
  $('imagefile').addEventListener('change', (e) => {
    const f = e.target.files[0];
    e.target.value = '';
    if (f) chooseImage(f, 'tracingImage');
  });
  $('bgfile').addEventListener('change', (e) => {
    const f = e.target.files[0];
    e.target.value = '';
    if (f) chooseImage(f, 'backgroundImage');
  });
  window.addEventListener('hashchange', openLinkInHash);
}

/** After the workers and the renderer are up: the last project (or the migrated old autosave),
 *  then a link in the address, which opens in the viewer over it without touching it. */
export function restoreAtStart(saved, legacy) {
  const { editor, run } = ctx;
  if (saved) {
    store.use(saved.id);
    run(editor.restore(saved.bytes));
  } else if (legacy) {
    run(editor.restore(new TextEncoder().encode(legacy)));
    autosave(true);
    store.writing?.then(() => { if (!storageFailed) localStorage.removeItem(LEGACY_KEY); });
  }
  openLinkInHash();
}

/** Stores the document (every edit). `fresh`: it is another piece of work from now on, so it
 *  gets an entry of its own. A shared animation being viewed is never stored. */
export function autosave(fresh = false) {
  const editor = ctx?.editor;
  if (!editor || !store || editor.viewer) return;
  if (location.hash) history.replaceState(null, '', location.pathname + location.search);
  if (fresh) store.startNew();
  if (fresh && editor.isBlank()) return; // stored at its first real edit
  store.save({ title: editor.projectTitle(), bytes: editor.projectBytes(), thumb: editor.thumbnailSvg(160, 120) });
}

/** Resolves when every autosave so far is stored. */
export async function whenStored() {
  while (store?.writing) await store.writing;
}
export const storedProjects = () => store.list();
export const showProjects = () => projects?.show();

function onStorageError(err) {
  // Said once per failure streak, with the file save that keeps the work.
  if (storageFailed) return;
  storageFailed = true;
  $('storage-text').textContent = isQuotaError(err)
    ? 'The browser’s storage is full, so your latest changes are not kept here.'
    : `Autosave failed (${err?.name ?? 'storage unavailable'}): your latest changes are not kept in this browser.`;
  $('storage').hidden = false;
}

async function openStored(id) {
  const bytes = await store.bytes(id);
  if (!bytes) { ctx.showMessage('That project is no longer stored.', 6000, 'error'); return; }
  if (location.hash) history.replaceState(null, '', location.pathname + location.search);
  store.use(id);
  ctx.run(ctx.editor.restore(bytes));
  ctx.syncToolbar();
  ctx.requestDraw();
}

// ---------------------------------------------------------------- share links
export const linkUrl = (fragment) => `${location.origin}${location.pathname}#${fragment}`;

export async function share(fragment, notes) {
  const url = linkUrl(fragment);
  let copied = false;
  try { await navigator.clipboard.writeText(url); copied = true; } catch (_) { /* shown to copy by hand */ }
  $('share-url').value = url;
  $('share-text').textContent = `${copied ? 'Link copied to the clipboard' : 'Copy this link'} (${url.length.toLocaleString()} characters): it plays the animation for anyone who opens it.`
    + (notes.length ? ` Note: ${notes.join('; ')}.` : '');
  $('share').hidden = false;
  $('share-url').select();
}

function openLinkInHash() {
  const fragment = location.hash.slice(1);
  if (fragment && ctx) ctx.run(ctx.editor.openLink(fragment, now()));
}

// ---------------------------------------------------------------- the tracing and background images
const generations = { tracing: 0, background: 0 };
export const decodedImage = () => image;
export const decodedBackground = () => background;

/** Decodes `bytes` fitted into a canvas-sized picture: as large as fits, centred, the rest
 *  transparent (the placement `formats::texture::Placement::contain` gives exports). */
async function decodeFitted(bytes, type) {
  const bitmap = await createImageBitmap(new Blob([bytes], { type }));
  const [w, h] = ctx.editor.canvasSize();
  const s = Math.min(w / bitmap.width, h / bitmap.height);
  const c = new OffscreenCanvas(w, h);
  const g = c.getContext('2d');
  g.drawImage(bitmap, (w - bitmap.width * s) / 2, (h - bitmap.height * s) / 2, bitmap.width * s, bitmap.height * s);
  return { w, h, rgba: new Uint8Array(g.getImageData(0, 0, w, h).data.buffer) };
}

/** Decodes the project's tracing image and hands it to the renderer (to trace over and as the
 *  model's texture), fitted to the drawing area. */
export async function showImage() {
  const { editor } = ctx;
  const generation = ++generations.tracing;
  const bytes = editor.tracingImageBytes();
  if (!bytes) {
    image = null;
    ctx.scene()?.setImage(0, 0, new Uint8Array());
    ctx.requestDraw();
    return;
  }
  try {
    const decoded = await decodeFitted(bytes, editor.tracingImageType());
    if (generation !== generations.tracing) return;
    image = decoded;
    ctx.scene()?.setImage(image.w, image.h, image.rgba);
    ctx.requestDraw();
  } catch (_) {
    if (generation === generations.tracing) ctx.showMessage('The project’s image could not be decoded by this browser; it is kept in the project.', 8000, 'error');
  }
}

/** The same for the background image, drawn behind the model and the sketch. */
export async function showBackground() {
  const { editor } = ctx;
  const generation = ++generations.background;
  const bytes = editor.backgroundImageBytes();
  if (!bytes) {
    background = null;
    ctx.scene()?.setBackground(0, 0, new Uint8Array());
    ctx.requestDraw();
    return;
  }
  try {
    const decoded = await decodeFitted(bytes, editor.backgroundImageType());
    if (generation !== generations.background) return;
    background = decoded;
    ctx.scene()?.setBackground(background.w, background.h, background.rgba);
    ctx.requestDraw();
  } catch (_) {
    if (generation === generations.background) ctx.showMessage('The project’s background image could not be decoded by this browser; it is kept in the project.', 8000, 'error');
  }
}

/** An image file the user chose (`input`: the editor's `tracingImage` or `backgroundImage`):
 *  PNG and JPEG go in as they are; anything else the browser can decode (WebP, GIF, …) is
 *  converted to PNG first. */
async function chooseImage(f, input) {
  const { editor, run } = ctx;
  let bitmap;
  try { bitmap = await createImageBitmap(f); } catch (_) { run(editor.imageUnreadable(f.name, now())); return; }
  let bytes;
  if (f.type === 'image/png' || f.type === 'image/jpeg') {
    bytes = new Uint8Array(await f.arrayBuffer());
  } else {
    const c = new OffscreenCanvas(bitmap.width, bitmap.height);
    c.getContext('2d').drawImage(bitmap, 0, 0);
    bytes = new Uint8Array(await (await c.convertToBlob({ type: 'image/png' })).arrayBuffer());
  }
  run(editor[input](f.name, bytes, now()));
}
