// Worker xy: owns the xy half of ARAP-L. Builds the model (and hands it to worker z), binds the pins (on the settled
// depths worker z sends it) and holds their targets, iterates while anything moves and
// publishes xy to the page and (over a MessageChannel) to worker z. Paced to the display: it
// solves again only when the page has drawn what it sent (a credit per frame shown), spending
// the frame's time on more iterations instead of solutions nobody sees. Sleeps at rest.
// With full 3D rotations (the project's setting) the halves are coupled: each xy goes to worker z
// with the rotations fitted for it, and worker z sends each depth back; xy fits on the newest
// depth it has and never waits for one (a depth that moved wakes it like a pin does).
import init, { XyBuild, XyWorker, installPanicHook, injectPanic } from '../dist/pkg/worker/mm_worker.js';

let solver = null;
let zPort = null;
let running = false;
let dirty = false;
let generation = 0;
// Results the page may have in hand that it has not drawn yet: one being drawn, one in flight.
const MAX_CREDITS = 2;
let credits = MAX_CREDITS;
// Milliseconds a step may take: a share of the page's frame interval (it tells us).
let budgetMs = 6;
let intervalMs = 16.7; // the page's frame interval, passed on to worker z
let partScales = null; // breathing: each part's rest-shape factor now (Float64Array), or null at rest
let settledLater = null; // worker z's settled depths for a build this worker has not finished
const stepTimes = [];
const stepMs = [];
self.__mmPanic = (message) => self.postMessage({ type: 'panic', worker: 'xy', message });
let wasm = null; // the module's exports: its memory is reported with the stats (the soak watches it)
const ready = init().then((w) => { wasm = w; installPanicHook(); });

const loop = new MessageChannel();
loop.port1.onmessage = tick;

// The last step moved nothing and nothing has changed since: only a change (pins, depth, a
// build…) wakes the solver again, not the page's acknowledgement of that last result — else each
// drawn result asked for another step, and a model at rest was solved and drawn for ever.
let resting = false;

// An export is baking on the page: no steps until it ends (changes still mark the model dirty).
let held = false;

function kick() {
  if (!running && solver && credits > 0 && !resting && !held) {
    running = true;
    loop.port2.postMessage(0);
  }
}

/** Something changed: solve until the model is at rest again. */
function wake() {
  dirty = true;
  resting = false;
  kick();
}

function stats(now) {
  while (stepTimes.length && stepTimes[0] < now - 1000) { stepTimes.shift(); stepMs.shift(); }
  const sorted = [...stepMs].sort((a, b) => a - b);
  return { fps: stepTimes.length, msMedian: sorted.length ? sorted[sorted.length >> 1] : 0, wasmBytes: wasm?.memory.buffer.byteLength ?? 0 };
}

function lost(ids) {
  if (ids.length) self.postMessage({ type: 'lost', generation, ids: Array.from(ids) });
}

function tick() {
  if (!solver || credits <= 0 || held) { running = false; return; }
  let report;
  try {
    report = solver.step(budgetMs);
  } catch (err) {
    running = false;
    self.postMessage({ type: 'solverError', worker: 'xy', message: String(err?.message ?? err) });
    return;
  }
  const now = performance.now();
  stepTimes.push(now);
  stepMs.push(report.ms);
  const xy = solver.xy();
  const atRest = report.displacement < 0.01 && !dirty;
  dirty = false;
  if (zPort) {
    const copy = xy.slice();
    const msg = { type: 'xy', generation, xy: copy, time: performance.timeOrigin + now, intervalMs };
    const transfer = [copy.buffer];
    if (solver.fullRotations) { msg.rot = solver.rotations(); transfer.push(msg.rot.buffer); }
    if (partScales) msg.scales = partScales.slice();
    zPort.postMessage(msg, transfer);
  }
  self.postMessage({ type: 'xy', generation, xy, time: now, report, stats: stats(now), atRest }, [xy.buffer]);
  credits--;
  if (atRest) resting = true;
  if (atRest || credits <= 0) { running = false; return; }
  loop.port2.postMessage(0);
}

function settle(m) {
  if (!solver || m.generation !== generation) { settledLater = m; return; }
  settledLater = null;
  lost(solver.settled(m.z));
  wake();
}

// Full rotations: worker z's newest depth, which the next steps fit their rotations on.
function depth(m) {
  if (!solver || m.generation !== generation) return;
  try {
    solver.setZ(m.z);
  } catch (err) {
    self.postMessage({ type: 'solverError', worker: 'xy', message: String(err?.message ?? err) });
    return;
  }
  if (m.moved >= 0.01) wake();
}

self.onmessage = async (e) => {
  await ready;
  const m = e.data;
  try {
    if (m.type === 'port') {
      zPort = m.port;
      zPort.onmessage = (p) => {
        if (p.data.type === 'settled') settle(p.data);
        else if (p.data.type === 'z') depth(p.data);
      };
    } else if (m.type === 'build') {
      if (solver) solver.free();
      solver = null;
      partScales = null;
      generation = m.generation;
      const built = new XyBuild(m.sketch, m.density ?? NaN);
      // Worker z settles this model rather than building it again, and starts while this
      // worker sets up its own half (nothing from z is read before this handler returns). If
      // that set-up fails, the page gets a buildError after 'built', as when worker z fails.
      const packet = built.packet();
      zPort?.postMessage({ type: 'model', generation, packet }, [packet.buffer]);
      const mesh = built.mesh();
      self.postMessage({ type: 'built', generation, mesh },
        [mesh.positions.buffer, mesh.indices.buffer, mesh.facePart.buffer, mesh.faceSide.buffer]);
      solver = XyWorker.fromBuild(built, m.fullRotations === true);
      credits = MAX_CREDITS;
      if (settledLater?.generation === generation) settle(settledLater);
      wake();
    } else if (m.type === 'frame') {
      // The page drew a frame with our last result: one more may be solved, with most of a
      // frame's time (the page draws at `intervalMs`).
      credits = Math.min(MAX_CREDITS, credits + 1);
      if (Number.isFinite(m.intervalMs)) {
        intervalMs = m.intervalMs;
        budgetMs = Math.min(30, Math.max(6, 0.6 * m.intervalMs));
      }
      kick();
    } else if (m.type === 'pins' && solver && m.generation === generation) {
      lost(solver.setPins(m.pins));
      wake();
    } else if (m.type === 'partScales' && solver && m.generation === generation) {
      // Breathing: the editor's factors for this moment; an empty list is the rest size.
      partScales = Float64Array.from(m.scales);
      solver.setPartScales(partScales);
      wake();
    } else if (m.type === 'jiggle' && solver && m.generation === generation) {
      // Jiggle: the springs run while Animate plays (in the solver's step), else rest.
      solver.setJiggle(m.active === true);
      wake();
    } else if (m.type === 'hold') {
      held = m.on === true;
      kick();
    } else if (m.type === 'reset' && solver) {
      solver.setPins('{}');
      solver.reset();
      wake();
    } else if (m.type === 'panic') {
      injectPanic('xy');
    }
  } catch (err) {
    const type = m.type === 'build' ? 'buildError' : 'solverError';
    self.postMessage({ type, worker: 'xy', generation: m.generation, message: String(err?.message ?? err) });
  }
};
