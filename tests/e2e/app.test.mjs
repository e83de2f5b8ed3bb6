// End-to-end: draw, inflate, animate, pose with depth live, undo, autosave, bad files and worker
// crashes, in headless Chromium — once on WebGPU and once on the WebGL2 fallback.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, openApp, drawMouse, drawPen, sketchJson, waitSettled, waitView, colorsAt, clickAt, QUADRUPED } from './browser.mjs';

let server, base;
before(async () => ({ server, base } = await startServer()));
after(() => server.close());

const BACKGROUND = [240, 240, 242];
const isBackground = (c) => c.every((v, k) => Math.abs(v - BACKGROUND[k]) <= 6);
const part = (name) => QUADRUPED.parts.find((p) => p.name === name).points;

function pointInPolygon(x, y, pts) {
  let inside = false;
  for (let i = 0, j = pts.length - 1; i < pts.length; j = i++) {
    const [xi, yi] = pts[i], [xj, yj] = pts[j];
    if ((yi > y) !== (yj > y) && x < xi + ((y - yi) * (xj - xi)) / (yj - yi)) inside = !inside;
  }
  return inside;
}

/** Draws the quadruped: body, then the far legs behind it (toolbar toggle), the near legs and the
 *  head in front — the head with trusted pen input. */
async function drawQuadruped(page) {
  await drawMouse(page, part('body'));
  await page.click('#behind');
  await drawMouse(page, part('backLegL'));
  await drawMouse(page, part('backLegR'));
  await page.click('#behind');
  await drawMouse(page, part('frontLegL'));
  await drawMouse(page, part('frontLegR'));
  await drawPen(page, part('head'));
}

for (const backend of ['webgpu', 'webgl2']) {
  const query = backend === 'webgl2' ? '&backend=webgl2' : '';

  test(`${backend}: draw, animate, pose with depth order live, undo, reload`, { timeout: 600_000 }, async () => {
    const { browser, page, errors } = await openApp(base, query);
    try {
      assert.equal(await page.evaluate(() => window.__mm.backend), backend);
      assert.equal(await page.evaluate(() => window.__mm.parts.length), 0, '?test opens empty');
      await drawQuadruped(page);
      const parts = await page.evaluate(() => window.__mm.parts.map((p) => p.depth));
      assert.equal(parts.length, 6);
      const drawn = JSON.parse(await sketchJson(page));
      // The pen stroke keeps its pressure in the file; mouse strokes have none.
      assert.equal(drawn.parts[5].pressures?.length, drawn.parts[5].points.length, 'pen pressure saved');
      assert.ok(drawn.parts[5].pressures.every((p) => p > 0 && p <= 1));
      assert.equal(drawn.parts[0].pressures, undefined);
      const order = drawn.parts.map((p) => p.points[0]);
      // Back to front as in the fixture: far legs, body, near legs, head.
      const expect = ['backLegL', 'backLegR', 'body', 'frontLegL', 'frontLegR', 'head'].map((n) => part(n)[0]);
      for (let i = 0; i < 6; i++) {
        assert.ok(Math.hypot(order[i][0] - expect[i][0], order[i][1] - expect[i][1]) < 1.5, `part ${i} out of order`);
      }

      await page.keyboard.press('2');
      assert.equal(await page.evaluate(() => window.__mm.mode), 'inflate');
      await page.keyboard.press('3');
      assert.equal(await page.evaluate(() => window.__mm.mode), 'animate');
      await waitSettled(page, 6000);
      await waitView(page); // the 500 ms view transition

      // The front view shows the model where the sketch was.
      const samples = [];
      for (let y = 150; y < 650; y += 12) for (let x = 200; x < 800; x += 12) samples.push([x, y]);
      const cols = await colorsAt(page, samples);
      let inter = 0, uni = 0;
      samples.forEach(([x, y], i) => {
        const inside = drawn.parts.some((p) => pointInPolygon(x, y, p.points));
        const covered = !isBackground(cols[i]);
        inter += inside && covered; uni += inside || covered;
      });
      assert.ok(inter / uni > 0.9, `silhouette IoU ${inter / uni}`);

      // Pins on the body and the four feet (as in the fixture), then drag a head pin.
      const click = (x, y) => clickAt(page, x, y);
      for (const [x, y] of [[500, 340], [400, 590], [600, 590], [360, 575], [560, 575]]) await click(x, y);
      const head0 = await page.evaluate(() => window.__mm.clientFromSketch(300, 250));
      await page.mouse.move(head0.x, head0.y);
      await page.mouse.down();
      assert.equal(await page.evaluate(() => window.__mm.pins.length), 6);
      const midDrag = [];
      for (let k = 1; k <= 20; k++) {
        await page.mouse.move(head0.x - 4 * k, head0.y - 3 * k);
        await page.waitForTimeout(40);
        if (k === 10) {
          // Mid-drag: near legs over the body show the leg, far legs under the body show the body.
          // Sampled where those leg points are now, not where they rested.
          const legs = [[3, 400], [4, 600], [0, 360], [1, 560]].map(([i, x]) => [drawn.parts[i].name, x]);
          const now = await page.evaluate((ls) => ls.map(([p, x]) => window.__mm.surfacePointNow(p, 'front', x, 415)), legs);
          midDrag.push(...(await colorsAt(page, now)));
        }
      }
      const stats = await page.evaluate(() => window.__mm.frameStats);
      await page.mouse.up();
      const [nearL, nearR, farL, farR] = midDrag;
      const blue = (c) => c[2] > c[0] + 20;
      assert.ok(!blue(nearL) && !blue(nearR), `near legs should cover the body mid-drag: ${nearL} ${nearR}`);
      assert.ok(blue(farL) && blue(farR), `the body should cover the far legs mid-drag: ${farL} ${farR}`);
      // Within the 0.5 px separation margin the surfaces still do not pass through each other;
      // exact convergence per frame is checked natively with a fake clock (a loaded machine may
      // cut a frame's active-set iterations short here).
      assert.ok(stats.maxViolationPx < 0.5, `depth order violated mid-drag by ${stats.maxViolationPx} px`);
      const pins = await page.evaluate(() => window.__mm.pins);
      assert.ok(pins[5].to[0] < pins[5].at[0] - 40, 'the head pin moved');

      // 50 random edits, undone one by one, give back the starting sketch exactly.
      await page.keyboard.press('1');
      const start = await sketchJson(page);
      let seed = 12345;
      const rand = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648);
      for (let i = 0; i < 50; i++) {
        const r = rand();
        if (r < 0.5) {
          const cx = 150 + rand() * 700, cy = 150 + rand() * 500, s = 20 + rand() * 40;
          const pts = Array.from({ length: 12 }, (_, k) => [cx + s * Math.cos((k / 12) * 6.283), cy + s * Math.sin((k / 12) * 6.283)]);
          await drawMouse(page, pts);
        } else if (r < 0.7) {
          await page.keyboard.press('Delete');
        } else if (r < 0.85) {
          await click(500, 340);
          await page.keyboard.press(rand() < 0.5 ? 'PageUp' : 'PageDown');
          await page.keyboard.press('Escape');
        } else {
          await click(400, 500);
          await page.keyboard.press('d');
        }
      }
      let guard = 0;
      while ((await page.evaluate(() => window.__mm.canUndo)) && (await sketchJson(page)) !== start && guard++ < 200) {
        await page.keyboard.press('Control+z');
      }
      assert.equal(await sketchJson(page), start, 'undo returns to the starting sketch');

      // A reload restores the autosaved work.
      await page.reload();
      await page.waitForFunction(() => window.__mm && window.__mm.backend);
      assert.equal(await sketchJson(page), start);
      assert.deepEqual(errors, []);
      assert.equal(await page.evaluate(() => window.__mm.lastError), null);
    } finally {
      await browser.close();
    }
  });

  test(`${backend}: a corrupt file shows a message and loses nothing`, { timeout: 120_000 }, async () => {
    const { browser, page, errors } = await openApp(base, query);
    try {
      await drawMouse(page, part('body'));
      const before = await sketchJson(page);
      await page.setInputFiles('#openfile', { name: 'broken.json', mimeType: 'application/json', buffer: Buffer.from('{"format": "monster-mash-sketch", "version": 1, "parts": [{"points": "oops"}') });
      await page.waitForSelector('#message:not([hidden])');
      const text = await page.textContent('#message');
      assert.match(text, /Could not open broken\.json/);
      assert.equal(await sketchJson(page), before);
      // A file whose recorded motion is damaged is refused whole, with the reason.
      const badMotion = { ...QUADRUPED, pins: [{ ...QUADRUPED.pins[0], motion: { samples: [], offset: 0, order: 0 } }] };
      await page.setInputFiles('#openfile', { name: 'motion.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(badMotion)) });
      await page.waitForFunction(() => /motion\.json/.test(document.getElementById('message').textContent));
      assert.match(await page.textContent('#message'), /recorded motions are damaged \(pin 0: a recorded motion has no samples\)/);
      assert.equal(await sketchJson(page), before);
      await page.setInputFiles('#openfile', { name: 'quadruped.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(QUADRUPED)) });
      await page.waitForFunction(() => window.__mm.parts.length === 6);

      // An image to trace over shows under the strokes, at partial opacity, in draw mode.
      const png = await page.evaluate(async () => {
        const c = new OffscreenCanvas(40, 32);
        const g = c.getContext('2d');
        g.fillStyle = '#ff0000';
        g.fillRect(0, 0, 40, 32);
        const bytes = new Uint8Array(await (await c.convertToBlob({ type: 'image/png' })).arrayBuffer());
        return Array.from(bytes);
      });
      const [beforeImage] = await colorsAt(page, [[900, 700]]);
      await page.setInputFiles('#imagefile', { name: 'red.png', mimeType: 'image/png', buffer: Buffer.from(png) });
      await page.waitForTimeout(500);
      const [withImage] = await colorsAt(page, [[900, 700]]);
      assert.ok(withImage[0] > withImage[2] + 60 && beforeImage[0] < beforeImage[2] + 10, `image not shown: ${beforeImage} → ${withImage}`);
      assert.deepEqual(errors, []);
    } finally {
      await browser.close();
    }
  });

  test(`${backend}: a worker panic shows the recovery message and the sketch survives`, { timeout: 180_000 }, async () => {
    const { browser, context, page } = await openApp(base, query);
    try {
      await drawMouse(page, part('body'));
      const before = await sketchJson(page);
      const crashed = await context.newPage();
      await crashed.goto(`${base}/?test&panic=z${query}`);
      await crashed.waitForSelector('#recovery:not([hidden])', { timeout: 60_000 });
      assert.match(await crashed.textContent('#recovery-text'), /injected panic/);
      assert.equal(await crashed.evaluate(() => window.__mm.sketchJson()), before);
    } finally {
      await browser.close();
    }
  });
}

test('two fingers drag two pins at once; redraw keeps a part\'s depth', { timeout: 300_000 }, async () => {
  const { browser, page, errors } = await openApp(base, '&backend=webgl2');
  try {
    const noPins = { ...QUADRUPED, pins: [] };
    await page.setInputFiles('#openfile', { name: 'q.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(noPins)) });
    await page.waitForFunction(() => window.__mm.parts.length === 6);

    // Redraw the body (depth index 2) with a smaller outline.
    const click = (x, y) => clickAt(page, x, y);
    await click(500, 300);
    await page.keyboard.press('4');
    const body = Array.from({ length: 120 }, (_, i) => [500 + 185 * Math.cos((i / 120) * 6.283), 340 + 95 * Math.sin((i / 120) * 6.283)]);
    await drawMouse(page, body);
    const after = JSON.parse(await page.evaluate(() => window.__mm.sketchJson()));
    assert.equal(after.parts.length, 6);
    assert.equal(after.parts[2].name, 'body');
    assert.ok(Math.abs(after.parts[2].points[0][0] - 685) < 2, 'the body has the new outline');

    await page.keyboard.press('3');
    await waitSettled(page, 5000);
    await waitView(page);
    await click(400, 590);
    await click(600, 590);
    assert.equal(await page.evaluate(() => window.__mm.pins.length), 2);
    const [a, b] = await page.evaluate(() => [window.__mm.clientFromSketch(400, 590), window.__mm.clientFromSketch(600, 590)]);
    const cdp = await page.context().newCDPSession(page);
    const touch = (type, pts) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: pts.map((p, id) => ({ x: p.x, y: p.y, id })) });
    const c = await page.evaluate(() => window.__mm.clientFromSketch(500, 340));
    await touch('touchStart', [a, b]);
    for (let k = 1; k <= 10; k++) {
      await touch('touchMove', [{ x: a.x - 3 * k, y: a.y - 2 * k }, { x: b.x + 3 * k, y: b.y - 2 * k }]);
      await page.waitForTimeout(30);
      // Halfway, a third finger places a pin on the body; the other two keep dragging.
      if (k === 5) await touch('touchStart', [{ x: a.x - 3 * k, y: a.y - 2 * k }, { x: b.x + 3 * k, y: b.y - 2 * k }, c]);
    }
    await touch('touchEnd', []);
    await cdp.detach();
    const pins = await page.evaluate(() => window.__mm.pins);
    assert.equal(pins.length, 3, 'the third finger placed a pin');
    assert.ok(pins[0].to[0] < pins[0].at[0] - 25, `left pin moved left all the way: ${pins[0].to}`);
    assert.ok(pins[1].to[0] > pins[1].at[0] + 25, `right pin moved right all the way: ${pins[1].to}`);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

// The WebGPU-only page module holds the editor, so it stays: a new WebGPU device on a fresh canvas.
test('webgpu: a lost GPU device comes back on a fresh canvas and keeps the model', { timeout: 300_000 }, async () => {
  const { browser, page, errors } = await openApp(base, '');
  try {
    assert.equal(await page.evaluate(() => window.__mm.backend), 'webgpu');
    await page.setInputFiles('#openfile', { name: 'q.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify({ ...QUADRUPED, pins: [] })) });
    await page.waitForFunction(() => window.__mm.parts.length === 6);
    await page.keyboard.press('3');
    await waitSettled(page, 6000);
    await page.evaluate(() => window.__mm.loseDevice());
    await page.waitForFunction(() => /graphics device was reset/.test(document.getElementById('message').textContent) && window.__mm.backend, null, { timeout: 60_000 });
    assert.equal(await page.evaluate(() => window.__mm.backend), 'webgpu');
    assert.equal(await page.evaluate(() => window.__mm.pageModule), 'page');
    await page.waitForTimeout(800);
    const [body] = await colorsAt(page, [[500, 330]]);
    assert.ok(body[2] > body[0] + 20, `the body is drawn again: ${body}`);
    assert.match(await page.textContent('#message'), /graphics device was reset; drawing continues with WebGPU/);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('keys before the app has loaded, or without graphics, throw nothing; the sheet shows one key cap per key', { timeout: 120_000 }, async () => {
  const { chromium } = await import('playwright-core');
  const { FLAGS } = await import('./browser.mjs');
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: FLAGS });
  try {
    const page = await browser.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    // Before the module has loaded: the keys go to a page with no editor yet.
    await page.goto(`${base}/?test`, { waitUntil: 'commit' });
    for (const k of [' ', 'h', 't', '2', '3']) await page.keyboard.press(k);
    await page.waitForFunction(() => window.__mm && window.__mm.backend, null, { timeout: 60_000 });
    for (const k of [' ', 'h', 't', '2', '3']) await page.keyboard.press(k);
    assert.equal(await page.evaluate(() => window.__mm.mode), 'draw', 'nothing to inflate: still drawing');
    // The shortcut sheet: B is one key cap, the rest in words.
    await page.keyboard.press('?');
    const row = await page.evaluate(() => [...document.querySelectorAll('#sheet tr')].find((r) => /Draw behind/.test(r.textContent)));
    assert.ok(row !== undefined);
    const caps = await page.evaluate(() => [...[...document.querySelectorAll('#sheet tr')].find((r) => /Draw behind/.test(r.textContent)).querySelectorAll('kbd')].map((k) => k.textContent));
    assert.deepEqual(caps, ['B']);
    assert.match(await page.textContent('#sheet'), /or hold Alt, or draw with the right button/);
    assert.match(await page.textContent('#sheet'), /or to pan it \(Draw\)/);

    // Graphics set-up failed: the message says so and the keys still throw nothing.
    const broken = await browser.newPage();
    broken.on('pageerror', (e) => errors.push(e.message));
    await broken.goto(`${base}/?test&graphics=fail`);
    await broken.waitForFunction(() => /cannot draw the model/.test(document.getElementById('message').textContent), null, { timeout: 60_000 });
    for (const k of [' ', 'h', 't', '2', '3', '1', 'Delete']) await broken.keyboard.press(k);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});
