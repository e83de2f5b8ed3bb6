// In-browser benchmark (headless Chromium, SwiftShader), one run on both backends (WebGPU, then
// WebGL2) at 1280×900 with the quadruped fixture. Per backend:
// - first stroke: a fresh browser navigates to the app, draws a stroke as soon as the page can
//   take one, and times navigation → the editor has the part, and → the first frame drawn (3
//   tries), with the page's startup marks (module, editor, renderer); with the files it
//   downloaded for that and their sizes (raw, gzip -9, brotli 11; what was transferred);
// - edit → settled: the fixture opened, Animate pressed at once, until both workers have the
//   model and its settled depth;
// - turning the view only (middle-button drag, no solving) and dragging the head pin with the
//   fixture's five anchor pins (depth live), 4 s each, input at 125 Hz, sampling the app's own
//   `window.__mm.frameStats` (1 s windows; frames shown are counted with requestAnimationFrame)
//   after the first second: frames shown while dragging ÷ while turning, z staleness in frames,
//   the largest depth violation seen during the drag, xy and z steps per second;
// - playback of a recorded two-second loop of the head pin (same statistics);
// - switching to Animate after a pause in drawing (the model built ahead of time).
// Prints one JSON object per line, then a summary table.
// Usage: node scripts/bench-browser.mjs [--backend webgpu|webgl2] [--sizes] [--big] (--sizes: ×0.5 and
// ×1.4 too; --big: ×2 and ×2.4, about 18,700 and 25,000 vertices)
import { readFileSync, statSync } from 'node:fs';
import { brotliCompressSync, constants, gzipSync } from 'node:zlib';
import { chromium } from 'playwright-core';
import { FLAGS, startServer, openApp, waitView } from '../tests/e2e/browser.mjs';

const VIEWPORT = { width: 1280, height: 900 };
const fixture = JSON.parse(readFileSync(new URL('../tests/fixtures/quadruped.json', import.meta.url), 'utf8'));
const arg = (name) => (process.argv.includes(name) ? process.argv[process.argv.indexOf(name) + 1] : null);
const backends = arg('--backend') ? [arg('--backend')] : ['webgpu', 'webgl2'];
const sizes = process.argv.includes('--sizes') ? [['x0.5', 0.5], ['default', 1.0], ['x1.4', 1.4]] : [['default', 1.0]];
// The big characters of issue 10: the quadruped at ×2 (18,677 vertices at the default density)
// and at ×2.4 (≈ 25,000, the size).
if (process.argv.includes('--big')) sizes.push(['x2', 2.0], ['x2.4', 2.4]);
const median = (v) => { const s = [...v].sort((a, b) => a - b); return s.length ? s[s.length >> 1] : 0; };
const round = (x, d = 2) => +x.toFixed(d);
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const scaled = (s) => ({
  ...fixture,
  parts: fixture.parts.map((p) => ({ ...p, points: p.points.map(([x, y]) => [x * s, y * s]) })),
  pins: [],
});
const query = (backend) => (backend === 'webgl2' ? '&backend=webgl2' : '');
const results = [];
const emit = (o) => { results.push(o); console.log(JSON.stringify(o)); };

/** Raw, gzip and brotli sizes of a file the server sent (as build-web.sh compresses them). */
function fileSizes(path) {
  const file = new URL(`..${path}`, import.meta.url);
  statSync(file);
  const raw = readFileSync(file);
  const br = brotliCompressSync(raw, { params: { [constants.BROTLI_PARAM_QUALITY]: 11, [constants.BROTLI_PARAM_SIZE_HINT]: raw.length } });
  return { raw: raw.length, gz: gzipSync(raw, { level: 9 }).length, br: br.length };
}

/** Moves the mouse along `at(k)` at 125 Hz for `ms`, sampling frameStats every 250 ms after 1 s. */
async function paced(page, ms, at) {
  const samples = [];
  const start = Date.now();
  let nextSample = start + 1000;
  for (let k = 0; Date.now() - start < ms; k++) {
    const p = at(k);
    await page.mouse.move(p.x, p.y);
    if (Date.now() >= nextSample) { nextSample += 250; samples.push(await page.evaluate(() => window.__mm.frameStats)); }
    const wait = start + (k + 1) * 8 - Date.now();
    if (wait > 0) await sleep(wait);
  }
  return samples;
}

async function firstStroke(base, backend) {
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: FLAGS });
  try {
    const context = await browser.newContext({ viewport: VIEWPORT });
    const page = await context.newPage();
    const files = [];
    page.on('requestfinished', async (req) => {
      const url = new URL(req.url());
      const s = await req.sizes().catch(() => null);
      files.push({ path: url.pathname, transferred: s ? s.responseBodySize : null, encoding: (await req.response())?.headers()['content-encoding'] ?? null });
    });
    const t0 = Date.now();
    await page.goto(`${base}/?test${query(backend)}`, { waitUntil: 'commit' });
    await page.waitForFunction(() => window.__mm && window.__mm.backend, null, { timeout: 60_000, polling: 10 });
    const ready = Date.now() - t0;
    const pts = Array.from({ length: 24 }, (_, k) => [400 + 80 * Math.cos((k / 23) * 2 * Math.PI), 400 + 60 * Math.sin((k / 23) * 2 * Math.PI)]);
    const c = await page.evaluate((p) => p.map(([x, y]) => window.__mm.clientFromSketch(x, y)), pts);
    await page.mouse.move(c[0].x, c[0].y);
    await page.mouse.down();
    for (const p of c.slice(1)) await page.mouse.move(p.x, p.y);
    await page.mouse.up();
    const drawn = Date.now() - t0;
    await page.waitForFunction(() => window.__mm.parts.length === 1, null, { timeout: 60_000, polling: 10 });
    const ms = Date.now() - t0;
    await page.waitForFunction(() => window.__mm.backend && window.__mm.frameStats.framesShown > 0, null, { timeout: 60_000, polling: 10 });
    const shown = Date.now() - t0;
    const marks = await page.evaluate(() => Object.fromEntries(performance.getEntriesByType('mark').map((e) => [e.name, Math.round(e.startTime)])));
    await sleep(300); // late requestfinished events
    return { ms, ready, drawn, shown, marks, files };
  } finally {
    await browser.close();
  }
}

const { server, base } = await startServer();
try {
  for (const backend of backends) {
    // ---------------------------------------------------------------- first stroke
    const tries = [];
    for (let i = 0; i < 3; i++) tries.push(await firstStroke(base, backend));
    const files = tries[0].files.filter((f) => f.path !== '/favicon.ico').map((f) => {
      const local = f.path === '/' ? '/index.html' : f.path;
      try { return { ...f, ...fileSizes(local) }; } catch (_) { return f; }
    });
    // Each file once (both workers load the workers' module; the second is answered 304).
    const once = [...new Map([...files].sort((a, b) => (a.transferred ?? 0) - (b.transferred ?? 0)).map((f) => [f.path, f])).values()];
    const sum = (k) => once.reduce((a, f) => a + (f[k] ?? 0), 0);
    // What the first stroke needs: the page and its module (the workers' load beside it).
    const pageOnly = once.filter((f) => !/worker/.test(f.path));
    const sumPage = (k) => pageOnly.reduce((a, f) => a + (f[k] ?? 0), 0);
    emit({
      name: 'browser/first-stroke', backend, tries_ms: tries.map((t) => t.ms), ms_median: median(tries.map((t) => t.ms)),
      page_ready_ms: tries.map((t) => t.ready), stroke_drawn_ms: tries.map((t) => t.drawn),
      first_frame_ms: tries.map((t) => t.shown), marks: tries.map((t) => t.marks),
      files, total: { raw: sum('raw'), gz: sum('gz'), br: sum('br'), transferred: sum('transferred') },
      page_only: { raw: sumPage('raw'), gz: sumPage('gz'), br: sumPage('br') },
    });

    for (const [label, s] of sizes) {
      const { browser, page } = await openApp(base, query(backend), VIEWPORT);
      try {
        // ---------------------------------------------------------------- edit → settled
        await page.setInputFiles('#openfile', { name: 'q.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(scaled(s))) });
        await page.waitForFunction(() => window.__mm.parts.length === 6, null, { timeout: 60_000 }).catch(async (err) => {
          const why = await page.evaluate(() => ({ parts: window.__mm.parts.length, error: window.__mm.lastError, message: document.getElementById('message').textContent }));
          throw new Error(`the fixture did not open: ${JSON.stringify(why)} (${err.message})`);
        });
        const t0 = Date.now();
        await page.keyboard.press('3');
        await page.waitForFunction(() => window.__mm.vertexCount > 0 && window.__mm.settled, null, { timeout: 120_000, polling: 5 });
        const settleMs = Date.now() - t0;
        await waitView(page);
        const vertices = await page.evaluate(() => window.__mm.vertexCount);

        // ---------------------------------------------------------------- turning the view only
        const centre = { x: VIEWPORT.width / 2, y: VIEWPORT.height / 2 };
        await page.mouse.move(centre.x, centre.y);
        await page.mouse.down({ button: 'middle' });
        const turn = await paced(page, 4000, (k) => ({ x: centre.x + 120 * Math.sin((k / 250) * 2 * Math.PI), y: centre.y + 20 * Math.sin((k / 125) * 2 * Math.PI) }));
        await page.mouse.move(centre.x, centre.y);
        await page.mouse.up({ button: 'middle' }); // back at the start: the view is as it was

        // ---------------------------------------------------------------- dragging a pin
        const at = (x, y) => page.evaluate(([a, b]) => window.__mm.clientFromSketch(a, b), [x * s, y * s]);
        for (const [x, y] of [[500, 340], [400, 590], [600, 590], [360, 575], [560, 575]]) { const c = await at(x, y); await page.mouse.click(c.x, c.y); }
        const head = await at(300, 250);
        await page.mouse.move(head.x, head.y);
        await page.mouse.down();
        const drag = await paced(page, 4000, (k) => {
          const a = (k / 125) * 2 * Math.PI;
          return { x: head.x - 40 * s + 40 * s * Math.cos(a), y: head.y + 30 * s * Math.sin(a) };
        });
        await page.mouse.up();
        const turnFrames = median(turn.map((x) => x.framesShown));
        const dragFrames = median(drag.map((x) => x.framesShown));
        emit({
          name: `browser/drag@${label}`, backend, vertices, samples: drag.length,
          edit_to_settled_ms: settleMs,
          frames_turning: turnFrames, frames_dragging: dragFrames, drag_over_turn: round(dragFrames / Math.max(1, turnFrames)),
          z_staleness_frames_median: round(median(drag.map((x) => (x.zStalenessMs * x.framesShown) / 1000))),
          z_staleness_ms_median: round(median(drag.map((x) => x.zStalenessMs))),
          max_violation_px: Math.max(0, ...drag.map((x) => x.maxViolationPx)),
          xy_steps_per_s: median(drag.map((x) => x.solverFps)), z_steps_per_s: median(drag.map((x) => x.zFps)),
          xy_step_ms_median: round(median(drag.map((x) => x.solverMsMedian)), 3),
          main_gap_p99_ms_median: round(median(drag.map((x) => x.mainGapP99Ms))),
        });

        // ---------------------------------------------------------------- playback
        await page.keyboard.press('e');
        const pin = await page.evaluate(() => window.__mm.pins.at(-1).to);
        const from = await at(pin[0] / s, pin[1] / s);
        await page.mouse.move(from.x, from.y);
        await page.mouse.down();
        const rec0 = Date.now();
        for (let k = 0; Date.now() - rec0 < 2000; k++) {
          const a = (k / 60) * 2 * Math.PI;
          await page.mouse.move(from.x - 40 * s + 40 * s * Math.cos(a), from.y + 30 * s * Math.sin(a));
          await page.waitForTimeout(10);
        }
        await page.mouse.up();
        const play = [];
        const p0 = Date.now();
        while (Date.now() - p0 < 4000) {
          await page.waitForTimeout(250);
          if (Date.now() - p0 > 1000) play.push(await page.evaluate(() => window.__mm.frameStats));
        }
        const motion = await page.evaluate(() => window.__mm.motion);
        emit({
          name: `browser/playback@${label}`, backend, vertices, samples: play.length, cycle_ms: round(motion.cycleMs, 1),
          frames_playing: median(play.map((x) => x.framesShown)),
          z_staleness_frames_median: round(median(play.map((x) => (x.zStalenessMs * x.framesShown) / 1000))),
          max_violation_px: Math.max(0, ...play.map((x) => x.maxViolationPx)),
          xy_steps_per_s: median(play.map((x) => x.solverFps)), z_steps_per_s: median(play.map((x) => x.zFps)),
          main_gap_p99_ms_median: round(median(play.map((x) => x.mainGapP99Ms))),
        });
      } finally {
        await browser.close();
      }
    }

    // ---------------------------------------------------------------- switch after a pause
    const { browser, page } = await openApp(base, query(backend), VIEWPORT);
    try {
      await page.setInputFiles('#openfile', { name: 'q.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(scaled(1))) });
      await page.waitForFunction(() => window.__mm.parts.length === 6);
      await page.waitForFunction(() => window.__mm.vertexCount > 0 && window.__mm.settled, null, { timeout: 120_000 });
      const t0 = Date.now();
      await page.keyboard.press('3');
      await page.waitForFunction(() => window.__mm.mode === 'animate' && window.__mm.vertexCount > 0 && window.__mm.settled, null, { polling: 5 });
      emit({ name: 'browser/switch-after-pause@default', backend, ms: Date.now() - t0 });
    } finally {
      await browser.close();
    }
  }
} finally {
  server.close();
}

// ---------------------------------------------------------------- summary
const kb = (n) => `${(n / 1024).toFixed(1)} KB`;
console.log('\nbackend | first stroke ms (tries) | edit→settled ms | frames turning | frames dragging | drag÷turn | z staleness (frames) | max violation px | xy/s | z/s');
for (const backend of backends) {
  const f = results.find((r) => r.backend === backend && r.name === 'browser/first-stroke');
  for (const d of results.filter((r) => r.backend === backend && r.name.startsWith('browser/drag@'))) {
    console.log([`${backend} ${d.name.split('@')[1]}`, `${f.ms_median} (${f.tries_ms.join(', ')})`, d.edit_to_settled_ms, d.frames_turning, d.frames_dragging,
      d.drag_over_turn, d.z_staleness_frames_median, d.max_violation_px.toPrecision(2), d.xy_steps_per_s, d.z_steps_per_s].join(' | '));
  }
}
const f = results.find((r) => r.name === 'browser/first-stroke');
if (f) {
  console.log('\nfile | raw | gzip | brotli | transferred (encoding)');
  for (const x of [...new Map(f.files.map((y) => [y.path, y])).values()]) console.log(`${x.path} | ${kb(x.raw ?? 0)} | ${kb(x.gz ?? 0)} | ${kb(x.br ?? 0)} | ${x.transferred ?? '?'} B (${x.encoding ?? 'none'})`);
  console.log(`total | ${kb(f.total.raw)} | ${kb(f.total.gz)} | ${kb(f.total.br)} | ${kb(f.total.transferred)}`);
  console.log(`without the workers' files | ${kb(f.page_only.raw)} | ${kb(f.page_only.gz)} | ${kb(f.page_only.br)} |`);
}
