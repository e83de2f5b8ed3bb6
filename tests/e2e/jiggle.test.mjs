// Jiggle on both backends: a body carried left and right by a recorded motion, with a tail
// hanging from it. Without jiggle the tail is carried rigidly (the tip keeps its offset from the
// body); give the tail jiggle in the part panel (the checkbox and the damping slider, one undo
// step each) and, while Animate plays, the tip lags and swings (its offset from the body varies
// by several px); undo takes it back. And `mm export` of the project passes the glTF validator.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { validateBytes } from 'gltf-validator';
import { startServer, openApp, clickAt, waitSettled, waitView } from './browser.mjs';
import { ROOT, mm, tempDir } from '../formats/mm.mjs';

const FIXTURE = join(ROOT, 'tests/fixtures/body-and-tail.json');
const SKETCH = JSON.parse(readFileSync(FIXTURE, 'utf8'));
// The tail's tip and a point on the body's far side (rest canvas px).
const TIP = [500, 615];
const BODY = [290, 400];

let server;
let base;
before(async () => { ({ server, base } = await startServer()); });
after(() => server.close());

const tail = (page) => page.evaluate(() => window.__mm.parts.find((p) => p.name === 'tail'));

/** Samples the tip's offset from the body as drawn, `n` times `ms` apart while Animate plays,
 * with the loop's phase; and how far the body travelled (px). */
async function sway(page, n = 60, ms = 50) {
  const samples = [];
  const bodies = [];
  for (let k = 0; k < n; k++) {
    const [t, b, phase] = await page.evaluate(([t, b]) => [window.__mm.surfacePointNow('tail', 'front', ...t), window.__mm.surfacePointNow('body', 'front', ...b), window.__mm.motion.phase], [TIP, BODY]);
    samples.push([phase, t[0] - b[0], t[1] - b[1]]);
    bodies.push(b[0]);
    await page.waitForTimeout(ms);
  }
  return { samples, travel: Math.max(...bodies) - Math.min(...bodies) };
}

/** How far apart two runs' mean tip offsets are at the same phase of the loop (px): the
 * largest gap over phase bins both runs sampled. The page's solver lags on its own (it is
 * paced to the display), the same way at the same phase; jiggle adds the spring's lag. */
function apart(a, b, bins = 10) {
  const mean = (s) => {
    const m = Array.from({ length: bins }, () => [0, 0, 0]);
    for (const [p, x, y] of s) { const k = Math.min(bins - 1, Math.floor(p * bins)); m[k][0] += x; m[k][1] += y; m[k][2]++; }
    return m.map(([x, y, c]) => (c ? [x / c, y / c] : null));
  };
  const [ma, mb] = [mean(a.samples), mean(b.samples)];
  let most = 0;
  for (let k = 0; k < bins; k++) if (ma[k] && mb[k]) most = Math.max(most, Math.hypot(ma[k][0] - mb[k][0], ma[k][1] - mb[k][1]));
  return most;
}

async function animate(page) {
  await page.keyboard.press('3');
  await waitView(page);
  assert.equal(await page.evaluate(() => window.__mm.mode), 'animate');
  await page.waitForFunction(() => window.__mm.settledNewest && window.__mm.motion.playing, null, { timeout: 120_000 });
  await page.waitForTimeout(500);
}

for (const backend of ['webgpu', 'webgl2']) {
  const query = backend === 'webgl2' ? '&backend=webgl2' : '';

  test(`${backend}: a jiggling tail lags and swings behind its moving body; undo stops it`, { timeout: 300_000 }, async () => {
    const { browser, page, errors } = await openApp(base, query);
    try {
      assert.equal(await page.evaluate(() => window.__mm.backend), backend);
      await page.setInputFiles('#openfile', { name: 'body-and-tail.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(SKETCH)) });
      await page.waitForFunction(() => window.__mm.parts.length === 2);
      await waitSettled(page, 100);
      await animate(page);
      const plain = await sway(page);
      assert.ok(plain.travel > 40, `the body moves: ${plain.travel} px`);

      await page.keyboard.press('1');
      await waitView(page);
      await clickAt(page, 500, 560);
      await page.waitForSelector('#part-panel:not([hidden])');
      assert.equal(await page.textContent('#part-name'), 'tail');
      assert.equal(await page.isChecked('#part-jiggle'), false);
      const depth0 = await page.evaluate(() => window.__mm.undoDepth);
      let generation = await page.evaluate(() => window.__mm.generation);
      await page.check('#part-jiggle');
      await page.waitForFunction(() => window.__mm.parts.find((p) => p.name === 'tail').jiggle);
      assert.deepEqual((await tail(page)).jiggle, { stiffness: 0.3, damping: 0.2 });
      // Springiness dragged to floppy and damping down to 0.1: one step each.
      const drag = (id, values) => page.evaluate(([id, values]) => {
        const s = document.getElementById(id);
        for (const v of values) { s.value = String(v); s.dispatchEvent(new Event('input', { bubbles: true })); }
        s.dispatchEvent(new Event('change', { bubbles: true }));
      }, [id, values]);
      await drag('part-jiggle-stiffness', [0.2, 0.1, 0]);
      await drag('part-jiggle-damping', [0.18, 0.14, 0.1]);
      const want = { stiffness: 0, damping: 0.1 };
      assert.deepEqual((await tail(page)).jiggle, want);
      assert.equal(await page.evaluate(() => window.__mm.undoDepth), depth0 + 3);
      assert.equal(await page.textContent('#part-jiggle-damping-value'), '0.10');
      assert.equal(await page.textContent('#part-jiggle-stiffness-value'), '1.0 Hz');
      const saved = JSON.parse(await page.evaluate(() => window.__mm.projectJson()));
      assert.deepEqual(saved.sketch.parts.find((p) => p.name === 'tail').jiggle, want);
      await page.waitForFunction((g) => window.__mm.generation > g, generation, { timeout: 60_000 });

      await animate(page);
      const jiggling = await sway(page);
      const lagged = apart(jiggling, plain);
      assert.ok(jiggling.travel > 40, `the body moves: ${jiggling.travel} px`);

      // Undo the three steps: the tail is carried as before.
      await page.keyboard.press('1');
      await waitView(page);
      generation = await page.evaluate(() => window.__mm.generation);
      for (let k = 0; k < 3; k++) await page.click('#undo');
      assert.equal((await tail(page)).jiggle, null);
      await page.waitForFunction((g) => window.__mm.generation > g, generation, { timeout: 60_000 });
      await animate(page);
      const undone = await sway(page);
      const back = apart(undone, plain);
      console.log(`${backend}: the tip's offset from the body, same phase, apart from the plain run by: jiggling ${lagged.toFixed(2)} px, undone ${back.toFixed(2)} px`);
      assert.ok(lagged > 8, `jiggle moved the tip by only ${lagged} px`);
      assert.ok(back < 0.5 * lagged, `undone, the tip is still ${back} px off (jiggling: ${lagged} px)`);
      assert.deepEqual(errors, []);
      assert.equal(await page.evaluate(() => window.__mm.lastError), null);
    } finally {
      await browser.close();
    }
  });
}

test('mm export of a jiggling project passes the glTF validator with no error or warning', async () => {
  const dir = tempDir();
  const sketch = structuredClone(SKETCH);
  sketch.parts[1].jiggle = { stiffness: 0.3, damping: 0.1 };
  const file = join(dir, 'jiggle.json');
  writeFileSync(file, JSON.stringify(sketch));
  for (const extra of [[], ['--float']]) {
    const out = join(dir, `jiggle${extra.join('')}.glb`);
    const stats = mm(['export', file, '--out', out, '--density', '20', ...extra]);
    assert.ok(stats.frames > 0);
    const report = await validateBytes(new Uint8Array(readFileSync(out)), { maxIssues: 200 });
    const issues = JSON.stringify(report.issues.messages.slice(0, 20), null, 1);
    assert.equal(report.issues.numErrors, 0, issues);
    assert.equal(report.issues.numWarnings, 0, issues);
    assert.equal(report.info.animationCount, 1);
  }
});
