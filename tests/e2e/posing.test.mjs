// Out-of-plane posing (paper Fig. 7) in the app on both backends: the 3D pose toggle switches the
// project to full 3D rotations and the workers go on posing with it; with the view turned a pin
// is shown on the turned model and dragging it poses the model (finite, and differently from the
// same pins with planar rotations); the setting survives a reload (autosave).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, openApp, waitSettled, waitView, QUADRUPED } from './browser.mjs';

let server;
let base;
before(async () => { ({ server, base } = await startServer()); });
after(() => server.close());

const frames = (page) => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

/** Waits for the newest build to be settled (not a model from before a rebuild) and the solver
 *  to come to rest: no pose change over two 300 ms intervals running (full rotations couple xy
 *  and depth, so xy can pause while depth still moves). */
async function waitRest(page) {
  await waitSettled(page, 1000);
  await page.waitForFunction(() => window.__mm.settledNewest, null, { timeout: 120_000 });
  await page.waitForTimeout(500);
  let last = null;
  let still = 0;
  for (let k = 0; k < 60; k++) {
    const now = await page.evaluate(() => window.__mm.surfacePointNow('head', 'front', 280, 230));
    still = last && now && Math.hypot(now[0] - last[0], now[1] - last[1]) < 0.05 ? still + 1 : 0;
    if (still >= 2) return now;
    last = now;
    await page.waitForTimeout(300);
  }
  return last;
}

/** The page's pixels as RGBA (from a screenshot). */
async function pixels(page) {
  const shot = await page.screenshot();
  return page.evaluate(async (b64) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = new OffscreenCanvas(img.width, img.height);
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    return Array.from(g.getImageData(0, 0, img.width, img.height).data);
  }, shot.toString('base64'));
}

function differing(a, b) {
  let n = 0;
  for (let i = 0; i < a.length; i += 4) {
    if (Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]) > 60) n++;
  }
  return n;
}

for (const backend of ['webgpu', 'webgl2']) {
  const query = backend === 'webgl2' ? '&backend=webgl2' : '';

  test(`${backend}: full 3D rotations pose in a turned view and are kept`, { timeout: 300_000 }, async () => {
    const { browser, page, errors } = await openApp(base, query);
    try {
      assert.equal(await page.evaluate(() => window.__mm.backend), backend);
      const sketch = { ...QUADRUPED, pins: QUADRUPED.pins.filter((p) => p.name !== 'head') };
      await page.setInputFiles('#openfile', { name: 'quadruped.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(sketch)) });
      await page.waitForFunction(() => window.__mm.parts.length === 6);
      await page.keyboard.press('3');
      await waitSettled(page, 3000);
      await waitView(page);
      assert.equal(await page.getAttribute('#rotations', 'aria-pressed'), 'false');

      // The toggle: full rotations, saved with the work; the model is built again with them.
      await page.click('#rotations');
      assert.equal(await page.getAttribute('#rotations', 'aria-pressed'), 'true');
      assert.equal(JSON.parse(await page.evaluate(() => window.__mm.projectJson())).settings.rotations, 'full');
      await waitRest(page);

      // Turn the view (the rotate tool, a drag on the empty canvas): 30° about the vertical.
      await page.keyboard.press('v');
      const from = await page.evaluate(() => window.__mm.clientFromCanvas(900, 720));
      await page.mouse.move(from.x, from.y);
      await page.mouse.down();
      for (let k = 1; k <= 6; k++) await page.mouse.move(from.x + 10 * k, from.y);
      await page.mouse.up();
      await page.keyboard.press('v');
      const turn = await page.evaluate(() => window.__mm.turn);
      assert.ok(Math.abs(turn.yaw) > 0.4, `the view turned: ${JSON.stringify(turn)}`);

      // A new pin on the head as the turned view shows it, then dragged up and left.
      const head = await page.evaluate(() => window.__mm.surfacePointNow('head', 'front', 300, 250));
      assert.ok(head);
      const pinsBefore = (await page.evaluate(() => window.__mm.pins)).length;
      // Where the head's point is seen: press on the turned model there (the pick is of the turned view).
      const shownBefore = await page.evaluate(() => window.__mm.pinsShown);
      // The body pin (500, 340) is shown on the turned model, not where the front view has it.
      const bodyFront = await page.evaluate(() => window.__mm.clientFromCanvas(500, 340));
      const body = shownBefore[QUADRUPED.pins.findIndex((p) => p.name === 'body')];
      assert.ok(Math.hypot(body.x - bodyFront.x, body.y - bodyFront.y) > 1, 'pins follow the turn');
      const press = await page.evaluate(() => window.__mm.clientFromCanvas(330, 270));
      await page.mouse.click(press.x, press.y);
      let pins = await page.evaluate(() => window.__mm.pins);
      assert.equal(pins.length, pinsBefore + 1, 'a pin placed on the turned model');
      assert.equal(pins[pinsBefore].part, 'head');
      const shown = (await page.evaluate(() => window.__mm.pinsShown))[pinsBefore];
      // Shown at its surface's depth now: in a view turned about the vertical, depth the solver
      // is still settling moves a pin sideways on screen (sin 30° per px) but never up or down.
      assert.ok(Math.abs(shown.y - press.y) < 3 && Math.abs(shown.x - press.x) < 8, `the new pin is shown where it was pressed: ${JSON.stringify(shown)} vs ${JSON.stringify(press)}`);
      await page.mouse.move(shown.x, shown.y);
      await page.mouse.down();
      for (let k = 1; k <= 15; k++) {
        await page.mouse.move(shown.x - 5 * k, shown.y - 3 * k);
        await page.waitForTimeout(30);
      }
      await page.mouse.up();
      pins = await page.evaluate(() => window.__mm.pins);
      const moved = pins[pinsBefore];
      assert.ok(moved.to.every(Number.isFinite));
      assert.ok(moved.to[0] < moved.at[0] - 40, `the pin moved left: ${JSON.stringify(moved)}`);
      // The pin stays under the pointer in the turned view (the drag follows its depth plane).
      const after = (await page.evaluate(() => window.__mm.pinsShown))[pinsBefore];
      // (Exactly, in tests/posing.rs; here the depth still settling shifts it sideways, as above.)
      assert.ok(Math.abs(after.y - (shown.y - 45)) < 6 && Math.abs(after.x - (shown.x - 75)) < 12, `pin under the pointer: ${JSON.stringify(after)} vs ${JSON.stringify({ x: shown.x - 75, y: shown.y - 45 })}`);
      const fullPoint = await waitRest(page);
      assert.ok(fullPoint.every(Number.isFinite), 'a finite pose');
      await frames(page);
      const fullShot = await pixels(page);

      // The same pins with planar rotations: another pose.
      await page.click('#rotations');
      assert.equal(await page.getAttribute('#rotations', 'aria-pressed'), 'false');
      await waitRest(page);
      await frames(page);
      const planarShot = await pixels(page);
      const diff = differing(fullShot, planarShot);
      assert.ok(diff > 200, `full and planar poses look the same (${diff} px differ)`);

      // Full again, kept over a reload.
      await page.keyboard.press('o');
      assert.equal(await page.getAttribute('#rotations', 'aria-pressed'), 'true');
      await page.evaluate(() => window.__mm.stored());
      await page.reload();
      await page.waitForFunction(() => window.__mm && window.__mm.backend);
      await page.waitForFunction(() => window.__mm.parts.length === 6);
      assert.equal(await page.getAttribute('#rotations', 'aria-pressed'), 'true');
      assert.equal(JSON.parse(await page.evaluate(() => window.__mm.projectJson())).settings.rotations, 'full');
      await page.keyboard.press('3');
      await waitSettled(page, 3000);
      const again = await waitRest(page);
      assert.ok(again.every(Number.isFinite));
      assert.deepEqual(errors, []);
      assert.equal(await page.evaluate(() => window.__mm.lastError), null);
    } finally {
      await browser.close();
    }
  });
}
