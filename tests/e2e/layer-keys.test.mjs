// Layer keys on both backends: a ball drawn behind a body swings across it; with the ball's pin
// selected, Shift+PgUp keys the ball in front of the body from now for a quarter of the loop. The
// span shows on the loop bar, its end is dragged (one undo step) and a double-click deletes it.
// Checked on screen by pixels: inside the span the ball's colour shows where it overlaps the
// body, outside it the body's does.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, openApp, waitSettled, waitView, colorsAt, clientAt } from './browser.mjs';

let server, base;
before(async () => ({ server, base } = await startServer()));
after(() => server.close());

const LOOP = 2; // s
const ballX = (t) => 250 + 250 * 0.5 * (1 - Math.cos(Math.PI * t));
const circle = (cx, cy, rx, ry, n) => Array.from({ length: n }, (_, k) => [cx + rx * Math.cos((2 * Math.PI * k) / n), cy + ry * Math.sin((2 * Math.PI * k) / n)]);
const SWING = {
  format: 'monster-mash-sketch',
  version: 1,
  canvas: { width: 1000, height: 800 },
  parts: [
    { name: 'ball', points: circle(250, 400, 40, 40, 48) },
    { name: 'body', points: circle(500, 400, 150, 100, 96) },
  ],
  pins: [
    { name: 'ball', at: [250, 400], motion: { samples: Array.from({ length: LOOP * 60 }, (_, k) => [ballX(k / 60), 400]), offset: 0, order: 0 } },
    { name: 'body', at: [500, 400] },
  ],
};

/** Puts the clock at `phase` of the loop by clicking the loop bar there, and waits until the
 *  ball's pin has moved to that phase's target: the pins follow the clock on the next frame
 *  drawn, and on a loaded machine a click at the pin read before that frame lands on the old
 *  target (at 0.5 of the loop exactly on the body's pin). */
async function scrubTo(page, phase) {
  const r = await page.evaluate(() => { const b = document.getElementById('timeline').getBoundingClientRect(); return { x: b.left, y: b.top, w: b.width, h: b.height }; });
  await page.mouse.click(r.x + phase * r.w, r.y + 6);
  const m = await page.evaluate(() => window.__mm.motion);
  await page.waitForFunction((x) => Math.abs(window.__mm.pins[0].to[0] - x) < 3, ballX(m.phase * LOOP));
}

/** Which part's colour shows round the ball's pin (ball: the palette's orange, red above green;
 *  body: its green), by majority of six samples off the pin's marker and trajectory; waits for
 *  the depth solve to settle on it (the same answer three times running). */
async function seenAtBall(page) {
  let last = null;
  let same = 0;
  for (let k = 0; k < 60; k++) {
    const [cx, cy] = (await page.evaluate(() => window.__mm.pins[0].to));
    const pts = [-15, 0, 15].flatMap((dx) => [[cx + dx, cy - 15], [cx + dx, cy + 15]]);
    const cols = await colorsAt(page, pts);
    const ball = cols.filter(([r, g]) => r > g + 20).length;
    const body = cols.filter(([r, g]) => g > r + 20).length;
    const seen = ball >= 4 ? 'ball' : body >= 4 ? 'body' : `mixed ${ball}/${body}`;
    same = seen === last ? same + 1 : 0;
    last = seen;
    if (same >= 2) return seen;
    await page.waitForTimeout(150);
  }
  return last;
}

for (const backend of ['webgpu', 'webgl2']) {
  const query = backend === 'webgl2' ? '&backend=webgl2' : '';

  test(`${backend}: Shift+PgUp keys the ball in front of the body for a span of the loop, edited and deleted on the loop bar`, { timeout: 400_000 }, async () => {
    const { browser, page, errors } = await openApp(base, query);
    const mm = (f, arg) => page.evaluate(f, arg);
    try {
      assert.equal(await mm(() => window.__mm.backend), backend);
      await page.setInputFiles('#openfile', { name: 'swing.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(SWING)) });
      await page.waitForFunction(() => window.__mm.parts.length === 2);
      await page.keyboard.press('3');
      await waitSettled(page, 300);
      await waitView(page);
      await page.waitForSelector('#timeline:not([hidden])');
      await page.keyboard.press(' '); // pause
      await page.waitForFunction(() => !window.__mm.motion.playing);

      // Before any key: at 1 s (the ball over the body's middle) the body is in front.
      await scrubTo(page, 0.5);
      assert.equal(await seenAtBall(page), 'body', 'drawn order: the body in front');

      // Scrub to 0.4 of the loop, select the ball's pin, Shift+PgUp: a key from 0.8 s to 1.3 s.
      await scrubTo(page, 0.4);
      const m = await mm(() => window.__mm.motion);
      const ball = await clientAt(page, ...(await mm(() => window.__mm.pins[0].to)));
      await page.mouse.click(ball.x, ball.y);
      assert.deepEqual(await mm(() => window.__mm.selectedPins), [0]);
      const depth = await mm(() => window.__mm.undoDepth);
      await page.keyboard.press('Shift+PageUp');
      let keys = JSON.parse(await mm(() => window.__mm.sketchJson())).layer_keys ?? [];
      assert.equal(keys.length, 1, `one layer key (the page says: ${await page.textContent('#message')})`);
      assert.equal(keys[0].front, 'ball');
      assert.equal(keys[0].behind, 'body');
      assert.ok(Math.abs(keys[0].from - m.phase * LOOP) < 0.05, `from ${keys[0].from} s at phase ${m.phase}`);
      assert.ok(Math.abs(keys[0].to - keys[0].from - LOOP / 4) < 0.02, `to ${keys[0].to} s`);
      assert.equal(await mm(() => window.__mm.undoDepth), depth + 1);
      await page.waitForFunction(() => document.querySelectorAll('#timeline .layers s').length === 1);

      // Inside the span (past its blend) the ball shows in front; before it, the body.
      await scrubTo(page, 0.5);
      assert.equal(await seenAtBall(page), 'ball', 'inside the layer key the ball is in front');
      await scrubTo(page, 0.35);
      assert.equal(await seenAtBall(page), 'body', 'before the layer key the body is in front');

      // The span's end handle dragged to 0.9 of the loop: the key ends at 1.8 s, one undo step.
      const handle = await page.evaluate(() => { const b = document.querySelector('#timeline .layers s i.to').getBoundingClientRect(); return { x: b.left + b.width / 2, y: b.top + b.height / 2 }; });
      const bar = await page.evaluate(() => { const b = document.getElementById('timeline').getBoundingClientRect(); return { x: b.left, w: b.width }; });
      await page.mouse.move(handle.x, handle.y);
      await page.mouse.down();
      for (let k = 1; k <= 6; k++) await page.mouse.move(handle.x + ((bar.x + 0.9 * bar.w - handle.x) * k) / 6, handle.y);
      await page.mouse.up();
      keys = JSON.parse(await mm(() => window.__mm.sketchJson())).layer_keys;
      assert.ok(Math.abs(keys[0].to - 0.9 * LOOP) < 0.05, `moved to ${keys[0].to} s`);
      assert.equal(await mm(() => window.__mm.undoDepth), depth + 2);
      await page.keyboard.press('Control+z');
      keys = JSON.parse(await mm(() => window.__mm.sketchJson())).layer_keys;
      assert.ok(Math.abs(keys[0].to - keys[0].from - LOOP / 4) < 0.02, 'undo puts the end back');

      // A double-click on the span deletes it: at 1 s the body is in front again.
      await page.dblclick('#timeline .layers s');
      keys = JSON.parse(await mm(() => window.__mm.sketchJson())).layer_keys ?? [];
      assert.equal(keys.length, 0);
      await scrubTo(page, 0.5);
      assert.equal(await seenAtBall(page), 'body', 'without the key the body is in front');
      assert.deepEqual(errors, []);
    } finally {
      await browser.close();
    }
  });
}
