// Worker xy: owns the xy half of ARAP-L. Receives pin targets, iterates while anything moves,
// publishes xy to the page and (over a MessageChannel) to worker z. Sleeps at rest.
import init, { XyWorker, installPanicHook, injectPanic } from '../dist/pkg/monster_mash.js';

let solver = null;
let zPort = null;
let running = false;
let dirty = false;
let generation = 0;
let lastPost = 0;
const stepTimes = [];
const stepMs = [];
self.__mmPanic = (message) => self.postMessage({ type: 'panic', worker: 'xy', message });
const ready = init().then(() => installPanicHook());

const loop = new MessageChannel();
loop.port1.onmessage = tick;

function kick() {
  if (!running && solver) {
    running = true;
    loop.port2.postMessage(0);
  }
}

function stats(now) {
  while (stepTimes.length && stepTimes[0] < now - 1000) { stepTimes.shift(); stepMs.shift(); }
  const sorted = [...stepMs].sort((a, b) => a - b);
  return { fps: stepTimes.length, msMedian: sorted.length ? sorted[sorted.length >> 1] : 0 };
}

function tick() {
  if (!solver) { running = false; return; }
  let report;
  try {
    report = solver.step(6);
  } catch (err) {
    running = false;
    self.postMessage({ type: 'error', worker: 'xy', message: String(err?.message ?? err) });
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
    zPort.postMessage({ type: 'xy', generation, xy: copy, time: performance.timeOrigin + now }, [copy.buffer]);
  }
  if (atRest || now - lastPost >= 8) {
    lastPost = now;
    self.postMessage({ type: 'xy', generation, xy, time: now, report, stats: stats(now), atRest }, [xy.buffer]);
  }
  if (atRest) { running = false; return; }
  loop.port2.postMessage(0);
}

self.onmessage = async (e) => {
  await ready;
  const m = e.data;
  try {
    if (m.type === 'port') {
      zPort = m.port;
    } else if (m.type === 'build') {
      if (solver) solver.free();
      solver = null;
      generation = m.generation;
      const s = new XyWorker(m.sketch, m.density ?? NaN);
      const mesh = s.mesh();
      solver = s;
      self.postMessage({ type: 'built', generation, mesh },
        [mesh.positions.buffer, mesh.indices.buffer, mesh.facePart.buffer, mesh.faceSide.buffer]);
      dirty = true;
      kick();
    } else if (m.type === 'pins' && solver && m.generation === generation) {
      solver.setPins(new Float64Array(m.pins));
      dirty = true;
      kick();
    } else if (m.type === 'reset' && solver) {
      solver.setPins(new Float64Array(0));
      solver.reset();
      dirty = true;
      kick();
    } else if (m.type === 'panic') {
      injectPanic('xy');
    }
  } catch (err) {
    self.postMessage({ type: 'error', worker: 'xy', generation: m.generation, message: String(err?.message ?? err) });
  }
};
