// The part panel on both backends: select a part in Draw mode, drag its thickness and
// stiffness sliders; each drag is one undo step, the model is rebuilt (the head's surface moves
// as thick shows in Inflate's turned view), undo restores both, and the values survive a reload.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, openApp, clickAt, waitSettled, waitView, colorsAt, QUADRUPED } from './browser.mjs';

// On the head, away from its outline.
const HEAD = [300, 250];

let server;
let base;
before(async () => { ({ server, base } = await startServer()); });
after(() => server.close());

/** A slider drag as the browser reports it: `input` at each value, `change` when let go. */
async function dragSlider(page, id, values) {
  await page.evaluate(([id, values]) => {
    const s = document.getElementById(id);
    for (const v of values) {
      s.value = String(v);
      s.dispatchEvent(new Event('input', { bubbles: true }));
    }
    s.dispatchEvent(new Event('change', { bubbles: true }));
  }, [id, values]);
}

const head = (page) => page.evaluate(() => window.__mm.parts.find((p) => p.name === 'head'));
// A grid over the head and round it (canvas px), sampled in Inflate's turned view, where a
// thicker head shows a different silhouette and shading.
const GRID = [];
for (let x = 200; x <= 400; x += 10) for (let y = 150; y <= 350; y += 10) GRID.push([x, y]);
const inflateView = async (page) => {
  await page.keyboard.press('2');
  await waitSettled(page);
  await waitView(page);
  return colorsAt(page, GRID);
};
const changed = (a, b) => a.filter((c, i) => c.some((v, k) => Math.abs(v - b[i][k]) > 24)).length;

/** Waits for a model built after `generation` and settled; returns its generation. */
async function rebuiltAfter(page, generation) {
  await page.waitForFunction((g) => window.__mm.generation > g, generation, { timeout: 60_000 });
  await waitSettled(page);
  await page.waitForFunction(() => window.__mm.settledNewest, null, { timeout: 120_000 });
  return page.evaluate(() => window.__mm.generation);
}

for (const backend of ['webgpu', 'webgl2']) {
  const query = backend === 'webgl2' ? '&backend=webgl2' : '';

  test(`${backend}: the part panel sets thickness and stiffness, undoably, and keeps them`, { timeout: 300_000 }, async () => {
    const { browser, page, errors } = await openApp(base, query);
    try {
      assert.equal(await page.evaluate(() => window.__mm.backend), backend);
      await page.setInputFiles('#openfile', { name: 'quadruped.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(QUADRUPED)) });
      await page.waitForFunction(() => window.__mm.parts.length === 6);
      await waitSettled(page);
      assert.ok(await page.isHidden('#part-panel'), 'no panel without a selection');
      const before = await inflateView(page);
      assert.ok(await page.isHidden('#part-panel'), 'no panel in Inflate');
      await page.keyboard.press('1');
      await waitView(page);
      await clickAt(page, ...HEAD);
      await page.waitForSelector('#part-panel:not([hidden])');
      assert.equal(await page.textContent('#part-name'), 'head');
      assert.equal(await page.inputValue('#part-thickness'), '1');
      assert.equal(Number(await page.inputValue('#part-stiffness')), 0, 'stiffness 1 sits mid-slider (log scale)');
      let generation = await page.evaluate(() => window.__mm.generation);
      const depth0 = await page.evaluate(() => window.__mm.undoDepth);

      // Thickness: one drag, one undo step; the model is rebuilt.
      await dragSlider(page, 'part-thickness', [1.2, 1.6, 2.1, 2.5]);
      assert.equal((await head(page)).inflation, 2.5);
      assert.equal(await page.evaluate(() => window.__mm.undoDepth), depth0 + 1);
      assert.equal(await page.textContent('#part-thickness-value'), '2.50');
      generation = await rebuiltAfter(page, generation);

      // Stiffness to rigid (the slider's right end is 10): one more step, a new model.
      await dragSlider(page, 'part-stiffness', [0.3, 0.7, 1]);
      assert.equal((await head(page)).stiffness, 10);
      assert.equal(await page.evaluate(() => window.__mm.toolbar().part.stiffness), 10);
      assert.equal(await page.evaluate(() => window.__mm.undoDepth), depth0 + 2);
      assert.equal(await page.textContent('#part-stiffness-value'), '10.0');
      generation = await rebuiltAfter(page, generation);
      const saved = JSON.parse(await page.evaluate(() => window.__mm.projectJson()));
      const savedHead = saved.sketch.parts.find((p) => p.name === 'head');
      assert.deepEqual([savedHead.inflation, savedHead.stiffness], [2.5, 10]);
      assert.ok(saved.sketch.parts.filter((p) => p.name !== 'head').every((p) => !('stiffness' in p)), 'the others stay at the default, unwritten');

      // The rebuilt model looks different in Inflate (the head is thicker).
      const thick = await inflateView(page);
      const n = changed(before, thick);
      assert.ok(n >= 10, `the thicker head changes ${n} of ${GRID.length} sampled pixels`);

      // Undo: stiffness back, then thickness back and the head as thin as before.
      await page.click('#undo');
      assert.equal((await head(page)).stiffness, 1);
      await page.click('#undo');
      assert.equal((await head(page)).inflation, 1);
      generation = await rebuiltAfter(page, generation);
      await waitView(page);
      const undone = await colorsAt(page, GRID);
      const m = changed(before, undone);
      assert.ok(m <= n / 4, `undone, the head looks as before: ${m} pixels differ (${n} when thick)`);
      await page.click('#redo');
      await page.click('#redo');
      assert.deepEqual([(await head(page)).inflation, (await head(page)).stiffness], [2.5, 10]);

      // A reload opens the autosaved work with both values.
      await page.evaluate(() => window.__mm.stored());
      await page.reload();
      await page.waitForFunction(() => window.__mm && window.__mm.backend && window.__mm.parts.length === 6, null, { timeout: 60_000 });
      assert.deepEqual([(await head(page)).inflation, (await head(page)).stiffness], [2.5, 10]);
      // The panel shows them again for the selected head.
      await clickAt(page, ...HEAD);
      await page.waitForSelector('#part-panel:not([hidden])');
      assert.equal(await page.textContent('#part-thickness-value'), '2.50');
      assert.equal(Number(await page.inputValue('#part-stiffness')), 1);
      assert.deepEqual(errors, []);
      assert.equal(await page.evaluate(() => window.__mm.lastError), null);
    } finally {
      await browser.close();
    }
  });
}
