// A long session in headless Chromium (issue 10's soak): the quadruped opened, then N times
// (default 200, about 20 minutes here): draw a new part, inflate it into the model, animate —
// record a motion on it by dragging a pin, watch it play — then undo all of it, which rebuilds
// the model without it. After every round it takes the page's JS heap (after a forced garbage
// collection, through CDP), the wasm memory of the page and of each solver worker (a module's
// memory only grows, so a leak shows as a climb), and the frame intervals shown while playing.
// It prints one line per round and, at the end, how far each figure strays after the first
// minute (the goal: within ±10 %), and writes the whole curve as JSON.
//
// `node scripts/soak.mjs [--rounds N] [--backend webgl2] [--out soak.json]` (after
// `bash scripts/build-web.sh`); numbers go to docs/PERFORMANCE.md.
import { writeFileSync } from 'node:fs';
import { openApp, startServer, drawMouse, waitView, QUADRUPED } from '../tests/e2e/browser.mjs';

const arg = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? process.argv[i + 1] : fallback;
};
const rounds = parseInt(arg('rounds', '200'), 10);
const backend = arg('backend', 'webgpu');
const out = arg('out', 'soak.json');

const circle = (cx, cy, r, n = 28) => Array.from({ length: n + 1 }, (_, k) => {
  const a = (k / n) * 2 * Math.PI;
  return [cx + r * Math.cos(a), cy + r * Math.sin(a)];
});
const median = (xs) => { const s = [...xs].sort((a, b) => a - b); return s.length ? s[s.length >> 1] : NaN; };
const quantile = (xs, q) => { const s = [...xs].sort((a, b) => a - b); return s.length ? s[Math.min(s.length - 1, Math.floor(q * s.length))] : NaN; };
const mb = (b) => (b / 2 ** 20).toFixed(1);

const { server, base } = await startServer();
const { browser, page, errors } = await openApp(base, backend === 'webgl2' ? '&backend=webgl2' : '');
const cdp = await page.context().newCDPSession(page);
const mm = (f, a) => page.evaluate(f, a);

/** Waits for a settled model other than the one with `vertices` vertices (a new build). */
async function settledBuild(vertices) {
  await page.waitForFunction((v) => window.__mm.settled && window.__mm.vertexCount !== v && window.__mm.vertexCount > 0, vertices, { timeout: 120_000 });
}

/** Intervals (ms) between the frames the page shows over `ms` of wall time. */
const frameIntervals = (ms) => mm((span) => new Promise((resolve) => {
  const times = [];
  const t0 = performance.now();
  const tick = (t) => {
    times.push(t);
    if (t - t0 < span) requestAnimationFrame(tick); else resolve(times.slice(1).map((x, i) => x - times[i]));
  };
  requestAnimationFrame(tick);
}), ms);

async function sample(round, t0, intervals) {
  await cdp.send('HeapProfiler.collectGarbage');
  const heap = await cdp.send('Runtime.getHeapUsage');
  const wasm = await mm(() => window.__mm.wasmBytes);
  return {
    round,
    s: (Date.now() - t0) / 1000,
    jsHeap: heap.usedSize,
    pageWasm: wasm.page,
    xyWasm: wasm.xy,
    zWasm: wasm.z,
    frameMedianMs: median(intervals),
    frameP95Ms: quantile(intervals, 0.95),
    frames: intervals.length,
  };
}

const curve = [];
try {
  await page.setInputFiles('#openfile', { name: 'q.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify({ ...QUADRUPED, pins: [] })) });
  await page.waitForFunction(() => window.__mm.parts.length === 6);
  await page.keyboard.press('3');
  await settledBuild(0);
  const restVertices = await mm(() => window.__mm.vertexCount);
  const t0 = Date.now();
  console.log('round     s  js heap MB  page wasm  xy wasm  z wasm  frame ms (median / p95)  draw/build/take/play/undo s');
  for (let round = 1; round <= rounds; round++) {
    // Where a round's time goes (ms): drawing, the build with the ball, the take, playing, undo
    // with the rebuild without it.
    const phase = {};
    let mark = Date.now();
    const lap = () => { const now = Date.now(); const d = now - mark; mark = now; return d; };
    // Draw: a ball beside the body, somewhere else each round.
    await page.keyboard.press('1');
    await waitView(page);
    const cx = 760 + 60 * Math.sin(round * 1.3);
    const cy = 260 + 40 * Math.cos(round * 0.7);
    await drawMouse(page, circle(cx, cy, 34));
    await page.waitForFunction(() => window.__mm.parts.length === 7, null, { timeout: 30_000 });
    phase.draw = lap();
    // Inflate and animate: the model with the ball; record a motion on it.
    await page.keyboard.press('3');
    await settledBuild(restVertices);
    await waitView(page);
    const withBall = await mm(() => window.__mm.vertexCount);
    await page.keyboard.press('e');
    // The take's path in client px, asked for once (the view does not move while recording).
    const path = await mm((pts) => pts.map(([x, y]) => window.__mm.clientFromCanvas(x, y)), Array.from({ length: 31 }, (_, k) => {
      const a = (k / 30) * 2 * Math.PI;
      return [cx + 25 * Math.sin(a), cy + 25 * (1 - Math.cos(a))];
    }));
    phase.build = lap();
    await page.mouse.move(path[0].x, path[0].y);
    await page.mouse.down();
    for (const p of path.slice(1)) {
      await page.mouse.move(p.x, p.y);
      await page.waitForTimeout(25);
    }
    await page.mouse.up();
    await page.waitForFunction(() => window.__mm.pins.some((p) => p.animated), null, { timeout: 30_000 });
    phase.take = lap();
    const intervals = await frameIntervals(1500);
    phase.play = lap();
    // Undo it all: the motion, the pin, the ball; the model is rebuilt without it.
    for (let k = 0; k < 10; k++) {
      const s = await mm(() => ({ parts: window.__mm.parts.length, pins: window.__mm.pins.length }));
      if (s.parts === 6 && s.pins === 0) break;
      await page.keyboard.press('Control+z');
      await page.waitForTimeout(50);
    }
    const s = await mm(() => ({ parts: window.__mm.parts.length, pins: window.__mm.pins.length }));
    if (s.parts !== 6 || s.pins !== 0) throw new Error(`round ${round}: undo left ${s.parts} parts and ${s.pins} pins`);
    await settledBuild(withBall);
    phase.undo = lap();
    const lastError = await mm(() => window.__mm.lastError);
    if (lastError) throw new Error(`round ${round}: ${lastError}`);
    const row = { ...(await sample(round, t0, intervals)), phaseMs: phase };
    curve.push(row);
    console.log(`${String(round).padStart(5)} ${row.s.toFixed(0).padStart(5)} ${mb(row.jsHeap).padStart(11)} ${mb(row.pageWasm).padStart(10)} ${mb(row.xyWasm).padStart(8)} ${mb(row.zWasm).padStart(7)}  ${row.frameMedianMs.toFixed(1)} / ${row.frameP95Ms.toFixed(1)}  ${['draw', 'build', 'take', 'play', 'undo'].map((k) => (phase[k] / 1000).toFixed(1)).join('/')}`);
  }
} finally {
  writeFileSync(out, JSON.stringify({ backend, rounds: curve.length, errors, curve }, null, 1));
  await browser.close();
  server.close();
}

// After the first minute: each figure against its value at the first round past 60 s.
const base0 = curve.find((r) => r.s >= 60) ?? curve[0];
const later = curve.filter((r) => r.s >= base0.s);
console.log(`\n${curve.length} rounds in ${curve.at(-1).s.toFixed(0)} s on ${backend}; page errors: ${errors.length}`);
console.log('after the first minute (from round ' + base0.round + '): lowest / highest against that round');
for (const k of ['jsHeap', 'pageWasm', 'xyWasm', 'zWasm', 'frameMedianMs', 'frameP95Ms']) {
  const xs = later.map((r) => r[k]);
  const lo = Math.min(...xs) / base0[k] - 1;
  const hi = Math.max(...xs) / base0[k] - 1;
  console.log(`  ${k.padEnd(14)} ${(100 * lo).toFixed(1).padStart(6)} % … ${(100 * hi).toFixed(1).padStart(6)} %`);
}
if (errors.length) process.exitCode = 1;
