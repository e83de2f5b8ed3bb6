// The export worker: bakes the project the page sends (the core's deterministic bake, as
// `mm export`) in slices of SLICE_MS, posting progress after each and yielding to its message
// queue in between, so a Cancel is honoured within a slice; then encodes the file(s) and posts
// them back (transferred). The model itself is built ahead, when the dialog opens ('prepare').
// One export at a time; the page keeps the worker between exports
// (warm: its module compiled and its hot code tiered up), so each run starts uncancelled.
import init, { ExportBaker, installPanicHook, prepareExport } from '../dist/pkg/worker/mm_worker.js';

const SLICE_MS = 40;
let cancelled = false;
self.__mmPanic = (message) => self.postMessage({ type: 'panic', message });
const ready = init().then(() => installPanicHook());

// A macrotask boundary, so messages (Cancel) queued meanwhile are handled.
const yieldToQueue = () => new Promise((r) => { const c = new MessageChannel(); c.port1.onmessage = () => r(); c.port2.postMessage(0); });

async function run(m) {
  await ready;
  const t0 = performance.now();
  let baker = null;
  try {
    self.postMessage({ type: 'progress', stage: 'model', done: 0, total: 1 });
    baker = new ExportBaker(m.project, m.format, m.fps ?? 30, m.cycles ?? 0, m.time ?? 0, Boolean(m.texture));
    const setupMs = performance.now() - t0;
    for (;;) {
      await yieldToQueue();
      if (cancelled) { self.postMessage({ type: 'cancelled' }); return; }
      const finished = baker.step(SLICE_MS);
      self.postMessage({ type: 'progress', stage: 'bake', done: baker.done, total: baker.total });
      if (finished) break;
    }
    const bakeMs = performance.now() - t0;
    self.postMessage({ type: 'progress', stage: 'encode', done: baker.total, total: baker.total });
    const out = baker.finish();
    const ms = { setup: setupMs, bake: bakeMs, total: performance.now() - t0 };
    const transfer = out.files.map((f) => f.bytes.buffer);
    if (out.positions) transfer.push(out.positions.buffer, out.indices.buffer, out.facePart.buffer, out.rest.buffer);
    self.postMessage({ type: 'done', result: { ...out, ms } }, transfer);
  } catch (err) {
    self.postMessage({ type: 'error', message: String(err?.message ?? err) });
  } finally {
    baker?.free();
  }
}

self.onmessage = (e) => {
  const m = e.data;
  // The dialog opened (or an export ended) on this project: its model is built now, while the
  // user picks the options; an export of the same project starts from it.
  if (m.type === 'prepare') ready.then(() => prepareExport(m.project));
  else if (m.type === 'export') { cancelled = false; run(m); }
  else if (m.type === 'cancel') cancelled = true;
};
