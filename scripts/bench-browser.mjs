// In-browser benchmark (headless Chromium, SwiftShader): for the quadruped fixture at ×0.5,
// ×1.0 and ×1.4, open it, animate, place pins and drag the head pin for 5 s with depth live,
// sampling the app's own frame statistics (`window.__mm.frameStats`): the xy and z workers'
// frame rates and step times, and the main thread's p99 gap; then records a two-second loop of
// the head pin and measures the same while it plays. Prints one JSON object per line.
// Usage: node scripts/bench-browser.mjs [--backend webgl2]
import { readFileSync } from 'node:fs';
import { startServer, openApp, waitView } from '../tests/e2e/browser.mjs';

const fixture = JSON.parse(readFileSync(new URL('../tests/fixtures/quadruped.json', import.meta.url), 'utf8'));
const backend = process.argv.includes('--backend') ? process.argv[process.argv.indexOf('--backend') + 1] : 'webgpu';
const median = (v) => { const s = [...v].sort((a, b) => a - b); return s.length ? s[s.length >> 1] : 0; };
const scaled = (s) => ({
  ...fixture,
  parts: fixture.parts.map((p) => ({ ...p, points: p.points.map(([x, y]) => [x * s, y * s]) })),
  pins: [],
});

const { server, base } = await startServer();
try {
  for (const [label, s] of [['x0.5', 0.5], ['default', 1.0], ['x1.4', 1.4]]) {
    const { browser, page } = await openApp(base, backend === 'webgl2' ? '&backend=webgl2' : '', { width: 1400, height: 1100 });
    try {
      await page.setInputFiles('#openfile', { name: 'q.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(scaled(s))) });
      await page.waitForFunction(() => window.__mm.parts.length === 6);
      const t0 = Date.now();
      await page.keyboard.press('3');
      await page.waitForFunction(() => window.__mm.vertexCount > 0 && window.__mm.settled, null, { timeout: 120_000 });
      const buildMs = Date.now() - t0;
      await waitView(page);
      const at = (x, y) => page.evaluate(([a, b]) => window.__mm.clientFromSketch(a, b), [x * s, y * s]);
      for (const [x, y] of [[500, 340], [400, 590], [600, 590], [360, 575], [560, 575]]) { const c = await at(x, y); await page.mouse.click(c.x, c.y); }
      const head = await at(300, 250);
      await page.mouse.move(head.x, head.y);
      await page.mouse.down();
      const samples = [];
      const start = Date.now();
      let k = 0;
      while (Date.now() - start < 5000) {
        const a = (k++ / 60) * 2 * Math.PI;
        await page.mouse.move(head.x - 40 * s + 40 * s * Math.cos(a), head.y + 30 * s * Math.sin(a));
        if (Date.now() - start > 1000 && k % 8 === 0) samples.push(await page.evaluate(() => window.__mm.frameStats));
      }
      await page.mouse.up();
      const vertices = await page.evaluate(() => window.__mm.vertexCount);
      const out = {
        name: `browser/drag@${label}`, backend, vertices, samples: samples.length,
        build_and_settle_ms: buildMs,
        xy_step_ms_median: +median(samples.map((x) => x.solverMsMedian)).toFixed(3),
        xy_fps_median: median(samples.map((x) => x.solverFps)),
        z_fps_median: median(samples.map((x) => x.zFps)),
        z_staleness_ms_median: +median(samples.map((x) => x.zStalenessMs)).toFixed(2),
        max_violation_px_median: median(samples.map((x) => x.maxViolationPx)),
        main_gap_p99_ms_median: +median(samples.map((x) => x.mainGapP99Ms)).toFixed(2),
      };
      console.log(JSON.stringify(out));

      // Playback: record two seconds of the head going round (E, drag), then let it loop with
      // depth live and sample the same statistics.
      await page.keyboard.press('e');
      const pin = await page.evaluate(() => window.__mm.pins.at(-1).to);
      const from = await at(pin[0] / s, pin[1] / s);
      await page.mouse.move(from.x, from.y);
      await page.mouse.down();
      const rec0 = Date.now();
      k = 0;
      while (Date.now() - rec0 < 2000) {
        const a = (k++ / 60) * 2 * Math.PI;
        await page.mouse.move(from.x - 40 * s + 40 * s * Math.cos(a), from.y + 30 * s * Math.sin(a));
        await page.waitForTimeout(10);
      }
      await page.mouse.up();
      const play = [];
      const p0 = Date.now();
      while (Date.now() - p0 < 5000) {
        await page.waitForTimeout(120);
        if (Date.now() - p0 > 1000) play.push(await page.evaluate(() => window.__mm.frameStats));
      }
      const motion = await page.evaluate(() => window.__mm.motion);
      console.log(JSON.stringify({
        name: `browser/playback@${label}`, backend, vertices, samples: play.length,
        cycle_ms: +motion.cycleMs.toFixed(1),
        xy_step_ms_median: +median(play.map((x) => x.solverMsMedian)).toFixed(3),
        xy_fps_median: median(play.map((x) => x.solverFps)),
        z_fps_median: median(play.map((x) => x.zFps)),
        max_violation_px_median: median(play.map((x) => x.maxViolationPx)),
        main_gap_p99_ms_median: +median(play.map((x) => x.mainGapP99Ms)).toFixed(2),
      }));
    } finally {
      await browser.close();
    }
  }
  // Switching to animate after a pause in drawing: the workers have built the model already.
  {
    const { browser, page } = await openApp(base, backend === 'webgl2' ? '&backend=webgl2' : '');
    try {
      await page.setInputFiles('#openfile', { name: 'q.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(scaled(1))) });
      await page.waitForFunction(() => window.__mm.parts.length === 6);
      await page.waitForFunction(() => window.__mm.vertexCount > 0 && window.__mm.settled, null, { timeout: 120_000 });
      const t0 = Date.now();
      await page.keyboard.press('3');
      await page.waitForFunction(() => window.__mm.mode === 'animate' && window.__mm.vertexCount > 0 && window.__mm.settled, null, { polling: 5 });
      console.log(JSON.stringify({ name: 'browser/switch-after-pause@default', backend, ms: Date.now() - t0 }));
    } finally {
      await browser.close();
    }
  }
} finally {
  server.close();
}
