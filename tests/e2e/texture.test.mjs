// The tracing image as the model's texture (x-ray projection) and the background image, in the
// app on both backends: with a two-colour image (left half red, right half blue) the model shows
// red on its left and blue on its right with the texture on, and not with it off; shading off
// shows the image's flat colour; the look is saved in the project; a background image shows
// behind the model and goes when removed.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { startServer, openApp, waitSettled, waitView, colorsAt, QUADRUPED } from './browser.mjs';

const TWO_COLOUR = readFileSync(new URL('../fixtures/two-colour.png', import.meta.url));
// On the body, away from the legs, the head and the image's middle (canvas x = 500).
const LEFT = [430, 320];
const RIGHT = [610, 320];
// Off the model, inside the canvas.
const EMPTY = [880, 700];

let server;
let base;
before(async () => { ({ server, base } = await startServer()); });
after(() => server.close());

const frames = (page) => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
const red = ([r, g, b]) => r > b + 80 && r > g + 80;
const blue = ([r, g, b]) => b > r + 80 && b > g + 60;

for (const backend of ['webgpu', 'webgl2']) {
  const query = backend === 'webgl2' ? '&backend=webgl2' : '';

  test(`${backend}: the tracing image textures the model; shading and background toggle`, { timeout: 300_000 }, async () => {
    const { browser, page, errors } = await openApp(base, query);
    try {
      assert.equal(await page.evaluate(() => window.__mm.backend), backend);
      await page.setInputFiles('#openfile', { name: 'quadruped.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(QUADRUPED)) });
      await page.waitForFunction(() => window.__mm.parts.length === 6);
      await page.setInputFiles('#imagefile', { name: 'two-colour.png', mimeType: 'image/png', buffer: TWO_COLOUR });
      await page.waitForFunction(() => window.__mm.hasImage);
      await page.keyboard.press('3');
      await waitSettled(page, 3000);
      await waitView(page);
      // Texture off (the default): one part, one colour either side.
      let [l, r] = await colorsAt(page, [LEFT, RIGHT]);
      assert.ok(!(red(l) && blue(r)), `untextured: ${l} ${r}`);
      const untextured = [l, r];
      // On: the image's colour where the rest pose lies over it.
      await page.keyboard.press('x');
      await frames(page);
      [l, r] = await colorsAt(page, [LEFT, RIGHT]);
      assert.ok(red(l) && blue(r), `textured: ${l} ${r}`);
      // Unshaded: the image's flat colour.
      await page.keyboard.press('l');
      await frames(page);
      [l, r] = await colorsAt(page, [LEFT, RIGHT]);
      assert.ok(l[0] > 220 && l[1] < 40 && l[2] < 40, `flat red: ${l}`);
      assert.ok(r[2] > 220 && r[0] < 40 && r[1] < 40, `flat blue: ${r}`);
      // The look is kept with the work.
      const settings = JSON.parse(await page.evaluate(() => window.__mm.projectJson())).settings;
      assert.equal(settings.texture, true);
      assert.equal(settings.shading, false);
      await page.keyboard.press('l');
      await page.keyboard.press('x');
      await frames(page);
      [l, r] = await colorsAt(page, [LEFT, RIGHT]);
      assert.ok(!(red(l) && blue(r)), `texture off again: ${l} ${r}`);
      for (let k = 0; k < 3; k++) assert.ok(Math.abs(l[k] - untextured[0][k]) <= 12, `back to the part colour: ${l} vs ${untextured[0]}`);

      // A background image (green) behind the model: the empty canvas shows it, the model
      // covers it.
      const green = await page.evaluate(async () => {
        const c = new OffscreenCanvas(50, 40);
        const g = c.getContext('2d');
        g.fillStyle = '#00c000';
        g.fillRect(0, 0, 50, 40);
        return Array.from(new Uint8Array(await (await c.convertToBlob({ type: 'image/png' })).arrayBuffer()));
      });
      const [emptyBefore] = await colorsAt(page, [EMPTY]);
      await page.setInputFiles('#bgfile', { name: 'green.png', mimeType: 'image/png', buffer: Buffer.from(green) });
      await page.waitForFunction(() => window.__mm.hasBackground);
      await frames(page);
      const [e, m] = await colorsAt(page, [EMPTY, LEFT]);
      assert.ok(e[1] > 150 && e[0] < 60 && e[2] < 60, `background shown: ${emptyBefore} → ${e}`);
      assert.ok(!(m[1] > 150 && m[0] < 60), `the model is in front of it: ${m}`);
      assert.ok(JSON.parse(await page.evaluate(() => window.__mm.projectJson())).background_image);
      // In Draw too, behind the sketch; the tracing image over it hides with the template
      // toggle (J).
      await page.keyboard.press('1');
      await waitView(page);
      const [withTemplate] = await colorsAt(page, [EMPTY]);
      assert.ok(withTemplate[2] > withTemplate[0] + 60, `the tracing image over it: ${withTemplate}`);
      await page.keyboard.press('j');
      await frames(page);
      assert.equal(JSON.parse(await page.evaluate(() => window.__mm.projectJson())).settings.show_template, false);
      const [d] = await colorsAt(page, [EMPTY]);
      assert.ok(d[1] > 120 && d[0] < 80, `background behind the sketch: ${d}`);
      await page.click('#removebg');
      await page.waitForFunction(() => !window.__mm.hasBackground);
      await frames(page);
      const [gone] = await colorsAt(page, [EMPTY]);
      assert.ok(!(gone[1] > 150 && gone[0] < 60), `background removed: ${gone}`);
      assert.equal(JSON.parse(await page.evaluate(() => window.__mm.projectJson())).background_image, undefined);
      assert.deepEqual(errors, []);
    } finally {
      await browser.close();
    }
  });
}
