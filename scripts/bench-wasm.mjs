// The solver workers' wasm module (dist/pkg/worker, as the browser loads it) timed in Node's V8:
// the same code the two workers run, without the page, the renderer or the messages between
// them. The quadruped settled, then the fixture's pins dragged 0 → 1 → 0 along their paths, 40
// frames a sweep, as `mm bench` does natively; per frame one xy step (as many iterations as the
// worker runs in one step, 24) and one depth step on its xy. Prints one JSON line, in ms: the
// medians and minima of an xy iteration and a depth step, a frame as `mm bench` counts it (four
// xy iterations and a depth step), and each phase's median per frame (the xy phases scaled to
// four iterations), named as in `mm bench`; and nine more builds once warm, phase by phase
// (`rebuild_ms`, see below).
// Usage: node scripts/bench-wasm.mjs [frames=160] [module dir=dist/pkg/worker]
import { readFileSync } from 'node:fs';
import { pathToFileURL } from 'node:url';
import { resolve } from 'node:path';

const frames = Number(process.argv[2] ?? 160);
const dir = resolve(process.argv[3] ?? 'dist/pkg/worker');
const wasm = await import(pathToFileURL(`${dir}/mm_worker.js`).href);
wasm.initSync({ module: readFileSync(`${dir}/mm_worker_bg.wasm`) });
const fixture = readFileSync(new URL('../tests/fixtures/quadruped.json', import.meta.url), 'utf8');
const pins = JSON.parse(fixture).pins;

const t0 = performance.now();
const xy = new wasm.XyWorker(fixture, NaN, false);
const t1 = performance.now();
const z = wasm.ZWorker.fromPacket(xy.packet());
const t2 = performance.now();
xy.settled(z.z());

const median = (v) => [...v].sort((a, b) => a - b)[v.length >> 1];
const xyPerIteration = [];
const zStep = [];
const phases = { rotation_fit: [], rhs: [], back_substitution: [], correspondence: [], active_set: [], relief: [] };
const warmup = 10;
for (let f = 0; f < frames + warmup; f++) {
  const phase = (f % 80) / 40;
  const t = phase <= 1 ? phase : 2 - phase;
  const request = pins.map((p, id) => {
    const to = p.to ?? p.at;
    return { id, at: p.at, to: [p.at[0] + (to[0] - p.at[0]) * t, p.at[1] + (to[1] - p.at[1]) * t] };
  });
  xy.setPins(JSON.stringify({ pins: request }));
  const a = performance.now();
  const r = xy.step(1e9);
  const b = performance.now();
  z.setXy(xy.xy());
  const c = performance.now();
  z.step(1e9);
  const d = performance.now();
  const [tx, tz] = [xy.takeTimes(), z.takeTimes()];
  if (f >= warmup) {
    xyPerIteration.push((b - a) / r.iterations);
    zStep.push(d - c);
    const k = 4 / r.iterations;
    phases.rotation_fit.push(tx.rotationFit * k);
    phases.rhs.push(tx.rhs * k + tz.rhs);
    phases.back_substitution.push(tx.backSubstitution * k + tz.backSubstitution);
    phases.correspondence.push(tz.correspondence);
    phases.active_set.push(tz.activeSet);
    phases.relief.push(tz.relief);
  }
}
// Edit → settled in both workers, again once the module is warm (the first build above also
// pays for compiling the module's code paths), in the workers' order: worker xy builds the model
// (`XyBuild`: the reconstruction and the rest), hands the packet to worker z, which sets up its
// half and settles the depth (`ZWorker.fromPacket`) while worker xy sets up its own
// (`XyWorker.fromBuild`: rest data, symbolic analysis, factorisation). Here they run in turn;
// in the page the two set-ups overlap, so edit → settled is the build plus the longer one.
const builds = [];
const reconstructions = [];
const xySetUps = [];
const depthSetUps = [];
const editToSettled = [];
for (let k = 0; k < 9; k++) {
  const a = performance.now();
  const built = new wasm.XyBuild(fixture, NaN);
  const packet = built.packet();
  const b = performance.now();
  const zw = wasm.ZWorker.fromPacket(packet);
  const c = performance.now();
  // The mesh for the page: worker xy makes it before its set-up, so it is timed with that.
  reconstructions.push(built.mesh().buildMs);
  const w = wasm.XyWorker.fromBuild(built, false);
  const d = performance.now();
  builds.push(b - a);
  depthSetUps.push(c - b);
  xySetUps.push(d - c);
  editToSettled.push(b - a + Math.max(c - b, d - c));
  w.free();
  zw.free();
}
const stat = (v) => ({ median: round(median(v)), min: round(Math.min(...v)) });
function round(x) { return +x.toFixed(3); }
console.log(JSON.stringify({
  name: 'wasm/solver@default', module: dir, frames,
  build_ms: round(t1 - t0), settle_ms: round(t2 - t1),
  rebuild_ms: {
    build: stat(builds), of_which_reconstruction: stat(reconstructions),
    xy_set_up: stat(xySetUps), depth_set_up_and_settle: stat(depthSetUps),
    edit_to_settled: stat(editToSettled),
  },
  xy_iteration_ms_median: round(median(xyPerIteration)), xy_iteration_ms_min: round(Math.min(...xyPerIteration)),
  z_step_ms_median: round(median(zStep)), z_step_ms_min: round(Math.min(...zStep)),
  frame_ms_median_4_iterations: round(4 * median(xyPerIteration) + median(zStep)),
  phase_ms_median: Object.fromEntries(Object.entries(phases).map(([k, v]) => [k, round(median(v))])),
}));
