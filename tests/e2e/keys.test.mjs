// Key poses and motion parenting on both backends: K keys the head pin, a drag at half the loop
// poses a second key, the keys show on the loop bar and are dragged along it (one undo step) and
// deleted there; playing moves the head's surface between its keys (checked on screen by pixels);
// P makes the body pin ride on the head.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, openApp, waitSettled, waitView, colorsAt, clientAt, clickAt, QUADRUPED } from './browser.mjs';

let server, base;
before(async () => ({ server, base } = await startServer()));
after(() => server.close());

const HEAD = [300, 250];
const BODY = [500, 340];
// A grid round the head (canvas px): the head keyed 40 px to the right changes what is seen here.
const GRID = [];
for (let x = 220; x <= 400; x += 12) for (let y = 180; y <= 320; y += 12) GRID.push([x, y]);
const changed = (a, b) => a.filter((c, i) => c.some((v, k) => Math.abs(v - b[i][k]) > 24)).length;

/** Puts the clock at `phase` of the loop by clicking the loop bar there. */
async function scrubTo(page, phase) {
  const r = await page.evaluate(() => { const b = document.getElementById('timeline').getBoundingClientRect(); return { x: b.left, y: b.top, w: b.width, h: b.height }; });
  await page.mouse.click(r.x + phase * r.w, r.y + r.h / 2);
}

/** Drags with the mouse from one client point to another in `steps` moves. */
async function dragClient(page, a, b, steps = 10) {
  await page.mouse.move(a.x, a.y);
  await page.mouse.down();
  for (let k = 1; k <= steps; k++) await page.mouse.move(a.x + ((b.x - a.x) * k) / steps, a.y + ((b.y - a.y) * k) / steps);
  await page.mouse.up();
}

const twoFrames = (page) => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

/** Waits until the solver has followed the pins: the head's surface point under the pin is within
 *  `px` of the pin's target (the settled model lies a pixel or two from the drawing, so not
 *  exactly) and has stopped moving. */
async function waitFollowed(page, pin, px = 4) {
  const at = () => page.evaluate((pin) => {
    const p = window.__mm.pins[pin];
    const s = window.__mm.surfacePointNow('head', 'front', p.at[0], p.at[1]);
    return s ? [s[0], s[1], p.to[0], p.to[1]] : null;
  }, pin);
  const t0 = Date.now();
  let last = null;
  while (Date.now() - t0 < 60_000) {
    const s = await at();
    if (s && last && Math.hypot(s[0] - last[0], s[1] - last[1]) < 0.05 && Math.hypot(s[0] - s[2], s[1] - s[3]) < px) return s;
    last = s;
    await page.waitForTimeout(200);
  }
  throw new Error(`the head did not follow pin ${pin}: ${last}`);
}

for (const backend of ['webgpu', 'webgl2']) {
  const query = backend === 'webgl2' ? '&backend=webgl2' : '';

  test(`${backend}: keys set with K and a drag play in a loop, are edited on the loop bar, and a pin rides on another`, { timeout: 400_000 }, async () => {
    const { browser, page, errors } = await openApp(base, query);
    const mm = (f, arg) => page.evaluate(f, arg);
    try {
      assert.equal(await mm(() => window.__mm.backend), backend);
      await page.setInputFiles('#openfile', { name: 'q.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify({ ...QUADRUPED, pins: [] })) });
      await page.waitForFunction(() => window.__mm.parts.length === 6);
      await page.keyboard.press('3');
      await waitSettled(page, 5000);
      await waitView(page);
      await clickAt(page, ...BODY);
      await clickAt(page, ...HEAD);
      assert.deepEqual(await mm(() => window.__mm.selectedPins), [1]);
      assert.ok(await page.isHidden('#timeline'), 'no loop yet');

      // K: a key at 0 s where the head is; a 2 s loop of keys; the bar shows one diamond.
      await page.keyboard.press('k');
      let pins = await mm(() => window.__mm.pins);
      assert.equal(pins[1].keys.length, 1);
      assert.equal(pins[1].keys[0].t, 0);
      let m = await mm(() => window.__mm.motion);
      assert.equal(m.cycleMs, 2000);
      assert.equal(m.playing, false, 'K pauses');
      await page.waitForSelector('#timeline:not([hidden])');
      await page.waitForFunction(() => document.querySelectorAll('#timeline .keys b').length === 1);
      await waitFollowed(page, 1);
      await twoFrames(page);
      const atStart = await colorsAt(page, GRID);

      // Half the loop, then drag the head 40 px right: a second key at 1 s.
      await scrubTo(page, 0.5);
      m = await mm(() => window.__mm.motion);
      assert.ok(Math.abs(m.phase - 0.5) < 0.02, `phase ${m.phase}`);
      const phase = m.phase;
      await dragClient(page, await clientAt(page, ...HEAD), await clientAt(page, HEAD[0] + 40, HEAD[1]));
      pins = await mm(() => window.__mm.pins);
      assert.equal(pins[1].keys.length, 2, JSON.stringify(pins[1].keys));
      assert.ok(Math.abs(pins[1].keys[1].t - Math.round(phase * 120) / 60) < 1e-9, `key at ${pins[1].keys[1].t} s`);
      assert.ok(Math.hypot(pins[1].keys[1].to[0] - 340, pins[1].keys[1].to[1] - 250) < 1.5, `key to ${pins[1].keys[1].to}`);
      await page.waitForFunction(() => document.querySelectorAll('#timeline .keys b').length === 2);
      await waitFollowed(page, 1);
      await twoFrames(page);
      const atKey = await colorsAt(page, GRID);
      const moved = changed(atStart, atKey);
      assert.ok(moved > 15, `the posed head shows on screen: ${moved} of ${GRID.length} samples changed`);

      // Back to the start (Home) the head is where it was.
      await page.keyboard.press('Home');
      await waitFollowed(page, 1);
      pins = await mm(() => window.__mm.pins);
      assert.ok(Math.hypot(pins[1].to[0] - HEAD[0], pins[1].to[1] - HEAD[1]) < 1, `at 0 s the head pin is at ${pins[1].to}`);

      // The second diamond dragged along the bar to a quarter: key at 0.5 s, one undo step.
      const depth = await mm(() => window.__mm.undoDepth);
      const diamond = await page.evaluate(() => { const b = document.querySelectorAll('#timeline .keys b')[1].getBoundingClientRect(); return { x: b.left + b.width / 2, y: b.top + b.height / 2 }; });
      const bar = await page.evaluate(() => { const b = document.getElementById('timeline').getBoundingClientRect(); return { x: b.left, w: b.width }; });
      await dragClient(page, diamond, { x: bar.x + 0.25 * bar.w, y: diamond.y }, 6);
      pins = await mm(() => window.__mm.pins);
      assert.ok(Math.abs(pins[1].keys[1].t - 0.5) < 0.05, `moved to ${pins[1].keys[1].t} s`);
      assert.equal(await mm(() => window.__mm.undoDepth), depth + 1);
      await page.keyboard.press('Control+z');
      pins = await mm(() => window.__mm.pins);
      assert.ok(Math.abs(pins[1].keys[1].t - Math.round(phase * 120) / 60) < 1e-9, 'undo puts the key back');

      // Playing: the head's surface goes out to its key and back by wall time.
      await page.keyboard.press(' ');
      const xs = [];
      for (let k = 0; k < 16; k++) {
        const s = await mm(() => window.__mm.surfacePointNow('head', 'front', 300, 250));
        xs.push(s[0]);
        await page.waitForTimeout(150);
      }
      const span = Math.max(...xs) - Math.min(...xs);
      assert.ok(span > 20, `the head plays between its keys: x spans ${span.toFixed(1)} px`);

      // P: the body pin rides on the head (select the body, then the head, last).
      await page.keyboard.press(' ');
      await page.keyboard.press('Escape');
      await clickAt(page, ...BODY);
      pins = await mm(() => window.__mm.pins);
      const headNow = await clientAt(page, ...pins[1].to);
      await page.keyboard.down('Shift');
      await page.mouse.click(headNow.x, headNow.y);
      await page.keyboard.up('Shift');
      assert.deepEqual(await mm(() => window.__mm.selectedPins), [0, 1]);
      await page.keyboard.press('p');
      pins = await mm(() => window.__mm.pins);
      assert.equal(pins[0].parent, 1);
      await page.keyboard.press(' ');
      const body = [];
      for (let k = 0; k < 12; k++) {
        const p = (await mm(() => window.__mm.pins))[0].to;
        body.push(p[0]);
        await page.waitForTimeout(150);
      }
      const bodySpan = Math.max(...body) - Math.min(...body);
      assert.ok(bodySpan > 20, `the riding body pin follows the head: x spans ${bodySpan.toFixed(1)} px`);

      // A double-click on a diamond deletes that key (the head is selected again).
      await page.keyboard.press(' ');
      await page.keyboard.press('Escape');
      pins = await mm(() => window.__mm.pins);
      const h2 = await clientAt(page, ...pins[1].to);
      await page.mouse.click(h2.x, h2.y);
      await page.waitForFunction(() => document.querySelectorAll('#timeline .keys b').length === 2);
      await page.dblclick('#timeline .keys b:nth-child(2)');
      pins = await mm(() => window.__mm.pins);
      assert.equal(pins[1].keys.length, 1);
      assert.deepEqual(errors, []);
    } finally {
      await browser.close();
    }
  });
}
