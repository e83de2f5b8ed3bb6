// The example gallery on both backends (and the mirrored duplicate's key): with work open, Examples… lists the examples; picking
// one opens it as a new project in Animate, playing (the model is on screen and moves from one
// screenshot to the next); the work before is still among the stored projects, and undo
// brings it back.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, openApp, clickAt, waitSettled, waitView, colorsAt, QUADRUPED } from './browser.mjs';

let server;
let base;
before(async () => { ({ server, base } = await startServer()); });
after(() => server.close());

// A grid over the fish (canvas px: its body spans x 270–730, y 310–490; the tail reaches 823).
const GRID = [];
for (let x = 280; x <= 820; x += 12) for (let y = 290; y <= 510; y += 10) GRID.push([x, y]);
const differs = (a, b) => a.some((v, k) => Math.abs(v - b[k]) > 24);

for (const backend of ['webgpu', 'webgl2']) {
  const query = backend === 'webgl2' ? '&backend=webgl2' : '';

  test(`${backend}: an example from the gallery opens as a new project, shown and moving`, { timeout: 300_000 }, async () => {
    const { browser, page, errors } = await openApp(base, query);
    try {
      assert.equal(await page.evaluate(() => window.__mm.backend), backend);
      // Work of one's own first.
      await page.setInputFiles('#openfile', { name: 'quadruped.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(QUADRUPED)) });
      await page.waitForFunction(() => window.__mm.parts.length === 6);
      // Shift+D on the selected head: a mirrored copy in front, undone again.
      await clickAt(page, 300, 250);
      await page.waitForFunction(() => window.__mm.selectedParts.length === 1);
      await page.keyboard.press('Shift+D');
      await page.waitForFunction(() => window.__mm.parts.length === 7);
      const [head, copy] = await page.evaluate(() => { const p = JSON.parse(window.__mm.sketchJson()).parts; return [p.find((q) => q.name === 'head'), p[p.length - 1]]; });
      assert.ok(copy.name.startsWith('head-') && copy.points.length === head.points.length, copy.name);
      const xs = (q) => q.points.map((pt) => pt[0] ?? pt.x);
      assert.ok(Math.min(...xs(copy)) > Math.max(...xs(head)), 'the mirrored head lies beside the head');
      await page.click('#undo');
      await page.waitForFunction(() => window.__mm.parts.length === 6);
      const mine = await page.evaluate(() => window.__mm.sketchJson());
      await page.evaluate(() => window.__mm.stored());
      const background = (await colorsAt(page, [[990, 790]]))[0];

      // The gallery, from the toolbar and from the project list.
      await page.click('#projectlist');
      await page.waitForSelector('#projects:not([hidden])');
      await page.click('#projects .examples');
      await page.waitForSelector('#gallery:not([hidden])');
      assert.ok(await page.isHidden('#projects'), 'the project list makes way for the gallery');
      const keys = await page.$$eval('#gallery .open-example', (b) => b.map((x) => x.dataset.example));
      assert.ok(keys.length >= 4 && keys.includes('fish'), `examples: ${keys}`);
      assert.ok(await page.$$eval('#gallery img', (imgs) => imgs.every((i) => i.src.startsWith('blob:'))), 'every example has a picture');
      await page.click('#gallery .close');
      assert.ok(await page.isHidden('#gallery'));
      await page.click('#examples');
      await page.waitForSelector('#gallery:not([hidden])');
      await page.click('#gallery .open-example[data-example="fish"]');
      assert.ok(await page.isHidden('#gallery'));

      // Open, in Animate, playing, with its motions.
      await page.waitForFunction(() => window.__mm.mode === 'animate' && window.__mm.parts.length === 4);
      assert.equal(await page.evaluate(() => window.__mm.title), 'Swimming fish');
      const m = await page.evaluate(() => window.__mm.motion);
      assert.ok(m.playing && m.cycleMs > 1000, JSON.stringify(m));
      assert.equal(await page.evaluate(() => window.__mm.pins.length), 4);
      await waitSettled(page);
      await page.waitForFunction(() => window.__mm.settledNewest, null, { timeout: 120_000 });
      await waitView(page);

      // Shown: much of the grid is not the background.
      const a = await colorsAt(page, GRID);
      const covered = a.filter((c) => differs(c, background)).length;
      assert.ok(covered > GRID.length / 3, `the model covers ${covered} of ${GRID.length} sampled pixels`);
      // Moving: four more shots a fifth of a loop apart (the tail swings ±34 px; no two a half
      // loop apart, where a swing can look the same); most steps between them change many pixels.
      const shots = [a];
      for (let k = 0; k < 4; k++) {
        await page.waitForTimeout(m.cycleMs / 5);
        shots.push(await colorsAt(page, GRID));
      }
      const moved = shots.slice(1).map((s, k) => s.filter((p, i) => differs(p, shots[k][i])).length);
      console.log(`${backend}: pixels changed between shots: ${moved}`);
      assert.ok(moved.filter((n) => n >= 30).length >= 3 && Math.max(...moved) >= 80, `pixels changed as it swims: ${moved}`);
      assert.ok(await page.evaluate(() => window.__mm.frameStats.maxViolationPx) < 50);

      // The work before is kept: a project of its own, and undo brings it back here.
      await page.evaluate(() => window.__mm.stored());
      const stored = await page.evaluate(() => window.__mm.storedProjects());
      assert.equal(stored.length, 2, JSON.stringify(stored.map((p) => p.title)));
      assert.ok(stored.some((p) => p.title === 'Swimming fish'));
      await page.click('#undo');
      await page.waitForFunction(() => window.__mm.parts.length === 6);
      assert.equal(await page.evaluate(() => window.__mm.sketchJson()), mine);
      assert.deepEqual(errors, []);
      assert.equal(await page.evaluate(() => window.__mm.lastError), null);
    } finally {
      await browser.close();
    }
  });
}
