// The example gallery on both backends (and the mirrored duplicate's key): with work open, Examples… lists the examples; picking
// one opens it as a new project in Animate, playing (the model is on screen and moves from one
// screenshot to the next); the work before is still among the stored projects, and undo
// brings it back.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { chromium } from 'playwright-core';
import { startServer, openApp, clickAt, waitSettled, waitView, colorsAt, shotsAcrossLoop, QUADRUPED, FLAGS } from './browser.mjs';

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
      // Moving: five shots a fifth of a loop apart by the loop's phase (the tail swings ±34 px; no two a half
      // loop apart, where a swing can look the same); most steps between them change many pixels.
      const shots = await shotsAcrossLoop(page, GRID, 4);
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

// The first visit: with nothing stored the gallery opens by itself (`&firstvisit`: the test hook,
// yet a visitor's start), every example with a picture that is drawn (not blank); Escape or
// "Start drawing" dismisses it for good (a reload does not show it again); an example opened
// from it plays, on screen and moving; and a test's usual start (`?test`) never shows it.
async function visit(backend) {
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: FLAGS });
  const context = await browser.newContext({ viewport: { width: 1200, height: 900 } });
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  const url = `${base}/?test&firstvisit${backend === 'webgl2' ? '&backend=webgl2' : ''}`;
  const load = async () => {
    await page.goto(url);
    await page.waitForFunction(() => window.__mm && window.__mm.backend, null, { timeout: 60_000 });
  };
  await load();
  return { browser, page, errors, load };
}

/** Of each gallery picture, how many of its pixels are not the white of its card. */
const inkInThumbnails = (page) => page.$$eval('#gallery .open-example img', async (imgs) => Promise.all(imgs.map(async (img) => {
  await img.decode();
  const c = new OffscreenCanvas(img.naturalWidth, img.naturalHeight);
  const g = c.getContext('2d');
  g.drawImage(img, 0, 0);
  const d = g.getImageData(0, 0, c.width, c.height).data;
  let ink = 0;
  for (let k = 0; k < d.length; k += 4) if (d[k + 3] > 0 && (d[k] < 200 || d[k + 1] < 200 || d[k + 2] < 200)) ink++;
  return { w: img.naturalWidth, h: img.naturalHeight, ink };
})));

test('webgpu: a first visit opens the gallery; Escape dismisses it for good; an example from it plays', { timeout: 300_000 }, async () => {
  const { browser, page, errors, load } = await visit('webgpu');
  try {
    await page.waitForSelector('#gallery:not([hidden])', { timeout: 30_000 });
    assert.ok(await page.isVisible('#gallery .start-drawing'), 'a way to start drawing');
    const keys = await page.$$eval('#gallery .open-example', (b) => b.map((x) => x.dataset.example));
    assert.deepEqual(keys, ['walker', 'waver', 'hopper', 'fish', 'bird', 'caterpillar', 'octopus', 'dancer']);
    const thumbs = await inkInThumbnails(page);
    console.log(`thumbnails (w×h: drawn pixels): ${thumbs.map((t) => `${t.w}×${t.h}: ${t.ink}`).join(', ')}`);
    assert.ok(thumbs.every((t) => t.w === 160 && t.h === 120 && t.ink > 300), JSON.stringify(thumbs));
    // Behind it, the first-visit example in Draw mode; Escape closes the gallery (the keyboard
    // is on its "Start drawing") and leaves the example as it is.
    assert.equal(await page.evaluate(() => window.__mm.mode), 'draw');
    assert.equal(await page.evaluate(() => window.__mm.parts.length), 6);
    await page.keyboard.press('Escape');
    assert.ok(await page.isHidden('#gallery'));
    assert.equal(await page.evaluate(() => window.__mm.parts.length), 6, 'Escape went to the gallery only');
    assert.ok((await page.textContent('#message')).includes('Draw over the example'));

    // Dismissed: a reload does not show it again.
    await load();
    await page.waitForFunction(() => window.__mm.vertexCount > 0 || window.__mm.parts.length === 6);
    await page.waitForTimeout(1500);
    assert.ok(await page.isHidden('#gallery'), 'not shown again once dismissed');

    // Opening an example still works: the octopus, on screen and moving.
    const background = (await colorsAt(page, [[990, 790]]))[0];
    await page.click('#examples');
    await page.waitForSelector('#gallery:not([hidden])');
    assert.ok(await page.isHidden('#gallery .start-drawing'), '"Start drawing" is for the first visit');
    await page.click('#gallery .open-example[data-example="octopus"]');
    await page.waitForFunction(() => window.__mm.mode === 'animate' && window.__mm.parts.length === 7);
    assert.equal(await page.evaluate(() => window.__mm.title), 'Bobbing octopus');
    const m = await page.evaluate(() => window.__mm.motion);
    assert.ok(m.playing && m.cycleMs > 1000, JSON.stringify(m));
    await waitSettled(page);
    await page.waitForFunction(() => window.__mm.settledNewest, null, { timeout: 120_000 });
    await waitView(page);
    // A grid over the octopus (canvas px: head 380–620 × 190–450, arms out to about 250–750, down to 590).
    const grid = [];
    for (let x = 260; x <= 740; x += 12) for (let y = 200; y <= 580; y += 12) grid.push([x, y]);
    const shots = await shotsAcrossLoop(page, grid, 4);
    const covered = shots[0].filter((c) => differs(c, background)).length;
    assert.ok(covered > grid.length / 5, `the model covers ${covered} of ${grid.length} sampled pixels`);
    const moved = shots.slice(1).map((s, k) => s.filter((p, i) => differs(p, shots[k][i])).length);
    console.log(`webgpu: octopus covers ${covered} of ${grid.length}; pixels changed between shots: ${moved}`);
    assert.ok(moved.filter((n) => n >= 20).length >= 3, `pixels changed as it bobs: ${moved}`);
    assert.ok(await page.evaluate(() => window.__mm.frameStats.maxViolationPx) < 50);

    // With a project of its own the visitor is not greeted with the gallery either.
    await page.evaluate(() => window.__mm.stored());
    await load();
    await page.waitForFunction(() => window.__mm.parts.length === 7);
    await page.waitForTimeout(1000);
    assert.ok(await page.isHidden('#gallery'));
    assert.deepEqual(errors, []);
    assert.equal(await page.evaluate(() => window.__mm.lastError), null);
  } finally {
    await browser.close();
  }
});

test('webgl2: "Start drawing" dismisses the first-visit gallery for good; the tests\' own start never shows it', { timeout: 180_000 }, async () => {
  const { browser, page, errors, load } = await visit('webgl2');
  try {
    assert.equal(await page.evaluate(() => window.__mm.backend), 'webgl2');
    await page.waitForSelector('#gallery:not([hidden])', { timeout: 30_000 });
    assert.ok((await page.textContent('#gallery .hint')).startsWith('Welcome'));
    await page.click('#gallery .start-drawing');
    assert.ok(await page.isHidden('#gallery'));
    // Drawing goes on at once: a tap selects the example's head.
    await clickAt(page, 300, 250);
    await page.waitForFunction(() => window.__mm.selectedParts.length === 1);
    await load();
    await page.waitForTimeout(1500);
    assert.ok(await page.isHidden('#gallery'), 'not shown again once dismissed');
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
  const plain = await openApp(base, '&backend=webgl2');
  try {
    await plain.page.waitForTimeout(1500);
    assert.ok(await plain.page.isHidden('#gallery'), '?test starts as before');
    assert.equal(await plain.page.evaluate(() => window.__mm.parts.length), 0);
  } finally {
    await plain.browser.close();
  }
});
