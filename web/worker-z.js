// Worker z: owns the depth half of ARAP-L (layering constraints, depth QP). Settles the model
// worker xy built and handed over — and hands the settled depths back, on which xy binds the
// pins — then re-solves depth whenever worker xy sends new xy; only the newest xy is used. With
// full 3D rotations the xy comes with the rotations fitted for it, and each depth goes back to
// worker xy too (it fits the next rotations on it).
import init, { ZWorker, installPanicHook, injectPanic } from '../dist/pkg/worker/mm_worker.js';

let solver = null;
let xyPort = null;
let generation = 0;
let pending = null;
let running = false;
const stepTimes = [];
// Layer keys: the newest depth order from the editor ({ generation, pairs, fresh }); applied
// before the next step of that model's generation (it may arrive before the model does).
let layerOrder = null;
self.__mmPanic = (message) => self.postMessage({ type: 'panic', worker: 'z', message });
let wasm = null; // the module's exports: its memory is reported with the stats (the soak watches it)
const ready = init().then((w) => { wasm = w; installPanicHook(); });

const loop = new MessageChannel();
loop.port1.onmessage = tick;

function stats(now) {
  while (stepTimes.length && stepTimes[0] < now - 1000) stepTimes.shift();
  return { fps: stepTimes.length, wasmBytes: wasm?.memory.buffer.byteLength ?? 0 };
}

function post(report, xyTime) {
  const z = solver.z();
  const now = performance.now();
  self.postMessage({ type: 'z', generation, z, report, xyTime, stats: stats(now) }, [z.buffer]);
}

function tick() {
  if (!solver || !pending) { running = false; return; }
  const m = pending;
  pending = null;
  try {
    solver.setXy(m.xy);
    const full = m.rot !== undefined;
    if (full) solver.setRotations(m.rot);
    if (m.scales) solver.setPartScales(m.scales); // breathing: as xy was solved
    if (layerOrder?.fresh && layerOrder.generation === generation) {
      solver.setLayerOrder(Float64Array.from(layerOrder.pairs));
      layerOrder.fresh = false;
    }
    // One depth solve per frame shown (xy is paced to the display): most of a frame's time. The
    // depth QP of a big character needs more than xy's share when frames come slowly (measured
    // at 18,700 vertices and 6 frames a second: cut at 30 ms, violations of 1–4 px), and worker
    // z has the whole interval until the next xy: up to 0.8 of it, at most 100 ms.
    // (xy's own budget, 0.6 of the interval and at most 30 ms, is never more than this.)
    const interval = Number.isFinite(m.intervalMs) ? m.intervalMs : 0;
    const report = solver.step(Math.max(12, Math.min(100, 0.8 * interval)));
    stepTimes.push(performance.now());
    if (full) {
      const back = solver.z();
      xyPort.postMessage({ type: 'z', generation, z: back, moved: report.displacement }, [back.buffer]);
    }
    post(report, m.time);
  } catch (err) {
    self.postMessage({ type: 'solverError', worker: 'z', message: String(err?.message ?? err) });
  }
  if (pending) loop.port2.postMessage(0); else running = false;
}

function fromModel(m) {
  try {
    if (solver) solver.free();
    solver = null;
    generation = m.generation;
    pending = null;
    solver = ZWorker.fromPacket(m.packet);
    const settled = solver.z();
    xyPort.postMessage({ type: 'settled', generation, z: settled }, [settled.buffer]);
    post({ maxViolation: 0, active: 0, ms: 0 }, performance.timeOrigin + performance.now());
  } catch (err) {
    self.postMessage({ type: 'buildError', worker: 'z', generation: m.generation, message: String(err?.message ?? err) });
  }
}

function fromXy(e) {
  const m = e.data;
  if (m.type === 'model') { ready.then(() => fromModel(m)); return; }
  if (m.type !== 'xy' || m.generation !== generation) return;
  pending = m;
  if (!running && solver) { running = true; loop.port2.postMessage(0); }
}

self.onmessage = async (e) => {
  await ready;
  const m = e.data;
  try {
    if (m.type === 'port') {
      xyPort = m.port;
      xyPort.onmessage = fromXy;
    } else if (m.type === 'layerOrder') {
      layerOrder = { generation: m.generation, pairs: m.pairs, fresh: true };
    } else if (m.type === 'reset' && solver) {
      solver.reset();
    } else if (m.type === 'panic') {
      injectPanic('z');
    }
  } catch (err) {
    self.postMessage({ type: 'solverError', worker: 'z', message: String(err?.message ?? err) });
  }
};
