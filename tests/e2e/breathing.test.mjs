// Breathing on both backends: the quadruped with no pins stands still in Animate; give its body
// breathing in the part panel (amplitude slider and beats field, one undo step each) and the
// model's silhouette round the body swells and shrinks over time with no pin moving; undo
// stops it again.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, openApp, clickAt, waitSettled, waitView, colorsAt, QUADRUPED } from './browser.mjs';

// On the body, away from the head and legs.
const BODY = [520, 320];
// A band across the body's top and side outlines (canvas px), where a swelling body covers
// background and a shrinking one uncovers it.
const GRID = [];
for (let x = 420; x <= 660; x += 12) for (let y = 236; y <= 290; y += 6) GRID.push([x, y]);
for (let x = 670; x <= 720; x += 6) for (let y = 300; y <= 400; y += 12) GRID.push([x, y]);

let server;
let base;
before(async () => { ({ server, base } = await startServer()); });
after(() => server.close());

const changed = (a, b) => a.filter((c, i) => c.some((v, k) => Math.abs(v - b[i][k]) > 40)).length;

/** Samples the grid `n` times, `ms` apart; returns the most pixels any two samples differ by. */
async function mostChanged(page, n, ms) {
  const shots = [];
  for (let k = 0; k < n; k++) {
    shots.push(await colorsAt(page, GRID));
    await page.waitForTimeout(ms);
  }
  let most = 0;
  for (let i = 0; i < shots.length; i++) for (let j = i + 1; j < shots.length; j++) most = Math.max(most, changed(shots[i], shots[j]));
  return most;
}

const body = (page) => page.evaluate(() => window.__mm.parts.find((p) => p.name === 'body'));

for (const backend of ['webgpu', 'webgl2']) {
  const query = backend === 'webgl2' ? '&backend=webgl2' : '';

  test(`${backend}: a breathing body swells and shrinks in Animate with no pin moving`, { timeout: 300_000 }, async () => {
    const { browser, page, errors } = await openApp(base, query);
    try {
      assert.equal(await page.evaluate(() => window.__mm.backend), backend);
      const still = { ...QUADRUPED, pins: [] };
      await page.setInputFiles('#openfile', { name: 'quadruped.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(still)) });
      await page.waitForFunction(() => window.__mm.parts.length === 6);
      await waitSettled(page);
      // Without breathing the model stands still in Animate.
      await page.keyboard.press('3');
      await waitView(page);
      await page.waitForTimeout(1500);
      const calm = await mostChanged(page, 4, 300);
      assert.ok(calm <= 2, `nothing breathes yet, yet ${calm} of ${GRID.length} pixels changed`);

      await page.keyboard.press('1');
      await waitView(page);
      await clickAt(page, ...BODY);
      await page.waitForSelector('#part-panel:not([hidden])');
      assert.equal(await page.textContent('#part-name'), 'body');
      assert.equal(await page.textContent('#part-breathing-value'), 'off');
      const depth0 = await page.evaluate(() => window.__mm.undoDepth);
      let generation = await page.evaluate(() => window.__mm.generation);
      // Amplitude: a drag to 0.3 (one step); beats typed: 2 (one more). At 100 bpm a breath
      // lasts 1.2 s.
      await page.evaluate(() => {
        const s = document.getElementById('part-breathing');
        for (const v of [0.1, 0.2, 0.3]) { s.value = String(v); s.dispatchEvent(new Event('input', { bubbles: true })); }
        s.dispatchEvent(new Event('change', { bubbles: true }));
      });
      // Enter commits the typed number and hands the keyboard back to the shortcuts.
      await page.fill('#part-breath-beats', '2');
      await page.press('#part-breath-beats', 'Enter');
      await page.waitForFunction(() => document.activeElement?.id !== 'part-breath-beats');
      assert.deepEqual((await body(page)).breathing, { amplitude: 0.3, beats: 2 });
      assert.equal(await page.evaluate(() => window.__mm.undoDepth), depth0 + 2);
      assert.equal(await page.textContent('#part-breathing-value'), '±30 %');
      const saved = JSON.parse(await page.evaluate(() => window.__mm.projectJson()));
      assert.deepEqual(saved.sketch.parts.find((p) => p.name === 'body').breathing, { amplitude: 0.3, beats: 2 });
      await page.waitForFunction((g) => window.__mm.generation > g, generation, { timeout: 60_000 });

      // Animate: the outline moves over a breath, though no pin exists.
      await page.keyboard.press('3');
      assert.equal(await page.evaluate(() => window.__mm.mode), 'animate');
      await waitView(page);
      await page.waitForFunction(() => window.__mm.settledNewest, null, { timeout: 120_000 });
      const breathing = await mostChanged(page, 9, 150);
      console.log(`${backend}: pixels changed of ${GRID.length}: still ${calm}, breathing ${breathing}`);
      assert.ok(breathing >= 12, `the breathing body changed only ${breathing} of ${GRID.length} pixels`);
      assert.equal(await page.evaluate(() => window.__mm.pins.length), 0);

      // Undo both steps: the body stops breathing and the model stands still again.
      await page.keyboard.press('1');
      await waitView(page);
      await page.click('#undo');
      await page.click('#undo');
      assert.equal((await body(page)).breathing, null);
      await page.keyboard.press('3');
      await waitView(page);
      await page.waitForFunction(() => window.__mm.settledNewest, null, { timeout: 120_000 });
      await page.waitForTimeout(1500);
      const after = await mostChanged(page, 4, 300);
      assert.ok(after <= 2, `undone, ${after} pixels still change`);
      assert.deepEqual(errors, []);
      assert.equal(await page.evaluate(() => window.__mm.lastError), null);
    } finally {
      await browser.close();
    }
  });
}
