// Exports from the page (Ctrl+E), on the quadruped with its recorded walk opened in the app:
// the GLB passes the Khronos validator with no error or warning and plays in three.js, its
// frame at ¼ cycle differing from frame 0 and matching the app's own pose at that time (the
// page's OBJ pose export, rasterised) within 2 px; the WebM decodes in a <video> with the
// expected size and duration (± 1 frame); the GIF has the expected frame count and length; the
// PNG has the chosen size and a transparent background; with a tracing image, Texture embeds it
// in the GLB (UVs on every side) and writes it beside the OBJ with its .mtl, and a GIF of the
// textured view shows it; the model holds still while the dialog is open and, with Keep the
// model playing ticked, plays on (drawn and solved) through an export; Cancel stops a long
// export while the page keeps taking keys. Every test runs on WebGPU and on the WebGL2 fallback.
import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { validateBytes } from 'gltf-validator';
import { openApp, startServer, waitSettled } from './browser.mjs';
import { WALK, readObj } from '../formats/mm.mjs';
import { count, maskFromString, mismatches, rasterise, windowAround } from './silhouette.mjs';

const TOLERANCE_PX = 2;
const PLAYER_W = 400;
const PLAYER_H = 300;

let server;
let base;
let app;

before(async () => {
  ({ server, base } = await startServer());
});

after(() => server?.close());

/** Opens the dialog with Ctrl+E, sets the options, exports and returns the downloads. */
async function exportFromPage(page, options, files = 1) {
  const focused = await page.evaluate(() => `${document.activeElement?.tagName}#${document.activeElement?.id} ${document.querySelector('#export-dialog')?.open}`);
  await page.keyboard.press('Control+e');
  await page.waitForSelector('#export-dialog[open]', { timeout: 10_000 }).catch((e) => { throw new Error(`${e.message}; focus was ${focused}`); });
  const d = '#export-dialog';
  await page.selectOption(`${d} select[name=format]`, options.format);
  for (const [k, v] of Object.entries(options)) {
    if (k === 'format') continue;
    if (typeof v === 'boolean') await page.setChecked(`${d} input[name=${k}]`, v);
    else if (k === 'scale') await page.selectOption(`${d} select[name=scale]`, String(v));
    else await page.fill(`${d} input[name=${k}]`, String(v));
  }
  const size = await page.textContent(`${d} output[name=size]`);
  const got = [];
  const downloads = new Promise((resolve) => {
    page.on('download', async function onDownload(dl) {
      got.push({ name: dl.suggestedFilename(), bytes: new Uint8Array(readFileSync(await dl.path())) });
      if (got.length === files) { page.off('download', onDownload); resolve(got); }
    });
    if (files === 0) resolve(got);
  });
  let result;
  let out;
  try {
    await page.click(`${d} button[value=export]`);
    await page.waitForFunction(() => window.__mm.lastExport && !window.__mm.lastExport.pending, null, { timeout: 180_000 });
    result = await page.evaluate(() => window.__mm.lastExport);
    assert.ok(!result.error && !result.cancelled, `export failed: ${JSON.stringify(result)}`);
    out = await downloads;
  } finally {
    // Closed whatever happened, so that a failed export does not leave the dialog open under
    // the next test's Ctrl+E.
    if (await page.isVisible(`${d} button[value=close]`)) await page.click(`${d} button[value=close]`);
  }
  const [w, h] = size.split(' × ').map((s) => parseInt(s, 10));
  return { files: out, result, size: [w, h] };
}

/** Replaces Chromium's folder picker with a folder in memory (`window.__pickedFolder`: name →
 *  text, or → byte array with `bytes`), where the real picker would give a folder on disk. */
async function fakeFolder(page, bytes = false) {
  await page.evaluate((keepBytes) => {
    window.__pickedFolder = new Map();
    window.showDirectoryPicker = async () => ({
      getFileHandle: async (name) => ({
        createWritable: async () => {
          const parts = [];
          const content = async () => (keepBytes ? Array.from(new Uint8Array(await new Blob(parts).arrayBuffer())) : new Blob(parts).text());
          return { write: async (b) => parts.push(b), close: async () => window.__pickedFolder.set(name, await content()) };
        },
      }),
    });
  }, bytes);
}

/** Pixels of a decoded image (PNG or the first frame of a GIF) in the image's pure red and pure
 *  blue — the two halves of tests/fixtures/two-colour.png, shaded or not — which no part's own
 *  colour comes near. */
async function pureColours(page, bytes, type) {
  return page.evaluate(async ([b64, mime]) => {
    const data = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0)); // no fetch: the CSP's connect-src is 'self'
    const bmp = await createImageBitmap(new Blob([data], { type: mime }));
    const c = new OffscreenCanvas(bmp.width, bmp.height);
    const g = c.getContext('2d');
    g.drawImage(bmp, 0, 0);
    const d = g.getImageData(0, 0, bmp.width, bmp.height).data;
    let red = 0;
    let blue = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (d[i] > 120 && d[i + 1] < 60 && d[i + 2] < 60) red++;
      if (d[i + 2] > 120 && d[i] < 60 && d[i + 1] < 60) blue++;
    }
    return { red, blue };
  }, [Buffer.from(bytes).toString('base64'), type]);
}

// Every export on both backends: the page's renderer draws the pictures and the app's pose.
for (const backend of ['webgpu', 'webgl2']) {
  describe(backend, () => {
    before(async () => {
      app = await openApp(base, backend === 'webgl2' ? '&backend=webgl2' : '');
      assert.equal(await app.page.evaluate(() => window.__mm.backend), backend);
      const { page } = app;
      await page.setInputFiles('#openfile', { name: 'quadruped-walk.json', mimeType: 'application/json', buffer: readFileSync(WALK) });
      await page.waitForFunction(() => window.__mm.pins.some((p) => p.animated), null, { timeout: 60_000 });
      await waitSettled(page);
    });

    after(async () => {
      await app?.browser.close();
    });

    test('the GLB from the page passes the validator and plays in three.js where the app poses it', { timeout: 300_000 }, async () => {
      const { page } = app;
      const { files } = await exportFromPage(page, { format: 'glb', fps: 30, cycles: 0 });
      assert.equal(files.length, 1);
      assert.match(files[0].name, /\.glb$/);
      const glb = files[0].bytes;
      const report = await validateBytes(glb, { maxIssues: 200 });
      const issues = JSON.stringify(report.issues.messages.slice(0, 20), null, 1);
      assert.equal(report.issues.numErrors, 0, issues);
      assert.equal(report.issues.numWarnings, 0, issues);
      assert.equal(report.info.animationCount, 1);
      assert.ok(glb.byteLength <= 2 << 20, `${glb.byteLength} bytes`);

      // The app's own pose at 0 and at ¼ of the cycle (the walk's cycle is 2 s: 0.5 s).
      const cycle = await page.evaluate(() => window.__mm.motion.cycleMs / 1000);
      const quarter = cycle / 4;
      const pose0 = readObj(new TextDecoder().decode((await exportFromPage(page, { format: 'obj-pose', time: 0 })).files[0].bytes));
      const poseQ = readObj(new TextDecoder().decode((await exportFromPage(page, { format: 'obj-pose', time: quarter.toFixed(4) })).files[0].bytes));
      const view = windowAround(pose0, PLAYER_W, PLAYER_H);

      const player = await app.context.newPage();
      const errors = [];
      player.on('pageerror', (e) => errors.push(e.message));
      await player.route('**/__export/page.glb', (route) => route.fulfill({ body: Buffer.from(glb), contentType: 'model/gltf-binary' }));
      await player.goto(`${base}/tests/e2e/gltf-player.html`);
      await player.waitForFunction(() => window.playerReady, null, { timeout: 60_000 });
      const info = await player.evaluate((v) => window.player.load('/__export/page.glb', v), view);
      assert.ok(Math.abs(info.duration - cycle) < 1 / 30, `clip lasts ${info.duration} s, the cycle ${cycle} s`);
      const render0 = maskFromString(await player.evaluate(() => window.player.maskAt(0)));
      const renderQ = maskFromString(await player.evaluate((t) => window.player.maskAt(t), quarter));
      await player.close();
      assert.deepEqual(errors, []);
      assert.ok(count(render0) > 5000, `the model covers ${count(render0)} px`);
      const changed = render0.reduce((s, x, i) => s + (x !== renderQ[i] ? 1 : 0), 0);
      assert.ok(changed > 200, `only ${changed} px changed between 0 and ¼ cycle`);
      const app0 = rasterise(pose0, view, PLAYER_W, PLAYER_H);
      const appQ = rasterise(poseQ, view, PLAYER_W, PLAYER_H);
      assert.equal(mismatches(render0, app0, TOLERANCE_PX, PLAYER_W, PLAYER_H), 0, 'frame 0 against the app');
      assert.equal(mismatches(renderQ, appQ, TOLERANCE_PX, PLAYER_W, PLAYER_H), 0, '¼ cycle against the app');
      assert.ok(mismatches(render0, appQ, TOLERANCE_PX, PLAYER_W, PLAYER_H) > 50, 'the check tells the two poses apart');
    });

    test('the OBJ sequence goes into the folder picked, one file per frame, the same vertices in each', { timeout: 180_000 }, async () => {
      const { page } = app;
      await fakeFolder(page);
      const cycle = await page.evaluate(() => window.__mm.motion.cycleMs / 1000);
      const frames = Math.round(cycle * 10);
      await exportFromPage(page, { format: 'obj-sequence', fps: 10, cycles: 0 }, 0);
      const files = await page.evaluate(() => [...window.__pickedFolder.entries()]);
      assert.equal(files.length, frames);
      const names = files.map(([n]) => n).sort();
      assert.match(names[0], /-0000\.obj$/);
      assert.match(names[frames - 1], new RegExp(`-${String(frames - 1).padStart(4, '0')}\\.obj$`));
      const objs = files.map(([, text]) => readObj(text));
      assert.ok(objs[0].v.length > 1000);
      assert.ok(objs.every((o) => o.v.length === objs[0].v.length && o.f.length === objs[0].f.length));
      const moved = objs[0].v.some((p, i) => Math.hypot(p[0] - objs[frames / 2].v[i][0], p[1] - objs[frames / 2].v[i][1]) > 0.01);
      assert.ok(moved, 'the frames differ');
    });

    test('the WebM decodes with the expected size and duration', { timeout: 300_000 }, async () => {
      const { page } = app;
      const fps = 15;
      const loops = 2;
      const { files, size } = await exportFromPage(page, { format: 'webm', fps, loops, scale: 0.5, click: true });
      assert.match(files[0].name, /\.webm$/);
      const cycle = await page.evaluate(() => window.__mm.motion.cycleMs / 1000);
      // Decoded in a page of its own: the app's CSP allows no media (the app plays none).
      const decoder = await app.context.newPage();
      const video = await decoder.evaluate(async (b64) => {
        const v = document.createElement('video');
        v.muted = true;
        v.src = URL.createObjectURL(new Blob([Uint8Array.from(atob(b64), (c) => c.charCodeAt(0))], { type: 'video/webm' }));
        await new Promise((ok, fail) => { v.onloadeddata = ok; v.onerror = () => fail(new Error(`video error ${v.error?.code}: ${v.error?.message}`)); });
        if (!Number.isFinite(v.duration)) { v.currentTime = 1e6; await new Promise((r) => { v.ondurationchange = r; setTimeout(r, 2000); }); }
        v.currentTime = 0.3;
        await new Promise((r) => { v.onseeked = r; });
        const c = new OffscreenCanvas(v.videoWidth, v.videoHeight);
        const g = c.getContext('2d');
        g.drawImage(v, 0, 0);
        const px = g.getImageData(0, 0, v.videoWidth, v.videoHeight).data;
        let lit = 0;
        for (let i = 0; i < px.length; i += 4) if (px[i] + px[i + 1] + px[i + 2] > 30) lit++;
        return { w: v.videoWidth, h: v.videoHeight, duration: v.duration, lit };
      }, Buffer.from(files[0].bytes).toString('base64')).finally(() => decoder.close());
      assert.deepEqual([video.w, video.h], size);
      assert.ok(Math.abs(video.duration - loops * cycle) <= 1 / fps + 1e-3, `${video.duration} s, expected ${loops * cycle} s`);
      assert.ok(video.lit > (video.w * video.h) / 2, 'a decoded frame has the picture');
    });

    test('the GIF has one frame per frame of the loop and lasts the loop', { timeout: 300_000 }, async () => {
      const { page } = app;
      const fps = 10;
      const { files, size } = await exportFromPage(page, { format: 'gif', fps, scale: 0.5 });
      const gif = files[0].bytes;
      assert.equal(new TextDecoder().decode(gif.subarray(0, 6)), 'GIF89a');
      const w = gif[6] | (gif[7] << 8);
      const h = gif[8] | (gif[9] << 8);
      assert.deepEqual([w, h], size);
      const { frames, centiseconds } = gifFrames(gif);
      const cycle = await page.evaluate(() => window.__mm.motion.cycleMs / 1000);
      assert.equal(frames, Math.round(cycle * fps));
      assert.ok(Math.abs(centiseconds / 100 - cycle) <= 0.01, `${centiseconds} cs for a ${cycle} s loop`);
      const plain = await pureColours(page, gif, 'image/gif');
      assert.ok(plain.red < 50 && plain.blue < 50, `no tracing image, no texture: ${JSON.stringify(plain)}`);
    });

    test('the PNG has the chosen size and a transparent background', { timeout: 120_000 }, async () => {
      const { page } = app;
      const { files, size } = await exportFromPage(page, { format: 'png', scale: 0.5, transparent: true });
      const png = files[0].bytes;
      const dv = new DataView(png.buffer, png.byteOffset);
      assert.deepEqual([dv.getUint32(16), dv.getUint32(20)], size);
      const alpha = await page.evaluate(async (b64) => {
        const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0)); // no fetch: the CSP's connect-src is 'self'
        const bmp = await createImageBitmap(new Blob([bytes], { type: 'image/png' }), { premultiplyAlpha: 'none' });
        const c = new OffscreenCanvas(bmp.width, bmp.height);
        const g = c.getContext('2d');
        g.drawImage(bmp, 0, 0);
        const d = g.getImageData(0, 0, bmp.width, bmp.height).data;
        const at = (x, y) => d[4 * (y * bmp.width + x) + 3];
        let opaque = 0;
        for (let i = 3; i < d.length; i += 4) if (d[i] === 255) opaque++;
        return { corners: [at(0, 0), at(bmp.width - 1, 0), at(0, bmp.height - 1), at(bmp.width - 1, bmp.height - 1)], opaque };
      }, Buffer.from(png).toString('base64'));
      assert.deepEqual(alpha.corners, [0, 0, 0, 0]);
      assert.ok(alpha.opaque > 1000, `${alpha.opaque} opaque px: the model is in the picture`);
    });

    test('with a tracing image, Texture puts it into the GLB and beside the OBJ', { timeout: 300_000 }, async () => {
      const { page } = app;
      const png = readFileSync(new URL('../fixtures/two-colour.png', import.meta.url));
      await page.setInputFiles('#imagefile', { name: 'two-colour.png', mimeType: 'image/png', buffer: png });
      await page.waitForFunction(() => window.__mm.hasImage);
      const { files } = await exportFromPage(page, { format: 'glb', fps: 10, cycles: 0, texture: true });
      const glb = files[0].bytes;
      const report = await validateBytes(glb, { maxIssues: 200 });
      const issues = JSON.stringify(report.issues.messages.slice(0, 20));
      assert.equal(report.issues.numErrors, 0, issues);
      assert.equal(report.issues.numWarnings, 0, issues);
      const dv = new DataView(glb.buffer, glb.byteOffset);
      const jsonLen = dv.getUint32(12, true);
      const json = JSON.parse(new TextDecoder().decode(glb.subarray(20, 20 + jsonLen)));
      const bin = glb.subarray(20 + jsonLen + 8);
      const view = json.bufferViews[json.images[0].bufferView];
      assert.deepEqual(Buffer.from(bin.subarray(view.byteOffset ?? 0, (view.byteOffset ?? 0) + view.byteLength)), png);
      assert.ok(json.meshes.every((m) => m.primitives[0].attributes.TEXCOORD_0 !== undefined));
      // The pose as OBJ: the OBJ, its material and the image — three files, so they go into
      // the folder the user picks.
      await fakeFolder(page, true);
      await exportFromPage(page, { format: 'obj-pose', time: 0.5, texture: true }, 0);
      const pose = new Map((await page.evaluate(() => [...window.__pickedFolder.entries()])).map(([n, b]) => [n, Buffer.from(b)]));
      const named = (ext) => [...pose.entries()].find(([n]) => n.endsWith(ext))?.[1];
      assert.deepEqual([...pose.keys()].map((n) => n.split('.').pop()).sort(), ['mtl', 'obj', 'png']);
      const obj = named('.obj').toString('utf8');
      const mtl = named('.mtl').toString('utf8');
      assert.match(obj, /^mtllib .*\.mtl$/m);
      assert.match(obj, /^vt /m);
      assert.match(mtl, /^map_Kd .*\.png$/m);
      assert.deepEqual(named('.png'), png);
      // The view textured (X): a GIF's frames are drawn the same way, red on the left, blue on
      // the right.
      await page.keyboard.press('x');
      assert.equal((await page.evaluate(() => window.__mm.toolbar())).texture, true);
      const gif = (await exportFromPage(page, { format: 'gif', fps: 5, scale: 0.5 })).files[0].bytes;
      const textured = await pureColours(page, gif, 'image/gif');
      assert.ok(textured.red > 500 && textured.blue > 500, `the GIF's first frame: ${JSON.stringify(textured)}`);
      await page.keyboard.press('x');
    });

    test('the model holds still while the dialog is open, and plays on through an export with Keep playing', { timeout: 180_000 }, async () => {
      const { page } = app;
      const activity = () => page.evaluate(() => window.__mm.activity);
      const playButton = async (text, why) => {
        await page.waitForFunction((t) => document.querySelector('#play').textContent === t, text, { timeout: 5_000 })
          .catch(async () => assert.fail(`${why}: the Play button says ${await page.textContent('#play')}`));
      };
      await page.keyboard.press('3');
      if ((await page.textContent('#play')) !== 'Pause') await page.click('#play');
      await playButton('Pause', 'the loop plays');
      await page.keyboard.press('Control+e');
      await page.waitForSelector('#export-dialog[open]');
      await playButton('Play', 'the loop pauses while the dialog is open');
      await page.waitForTimeout(1500); // a step under way when the hold came is still answered
      const a = await activity();
      await page.waitForTimeout(1000);
      const b = await activity();
      assert.equal(b.xyResults, a.xyResults, 'no solver steps while the model is held');
      await page.setChecked('#export-dialog input[name=play]', true);
      await playButton('Pause', 'Keep playing plays the loop again');
      await page.selectOption('#export-dialog select[name=format]', 'glb');
      await page.fill('#export-dialog input[name=cycles]', '0');
      const c = await activity();
      await page.click('#export-dialog button[value=export]');
      await page.waitForFunction(() => window.__mm.lastExport && !window.__mm.lastExport.pending, null, { timeout: 180_000 });
      const d = await activity();
      const r = await page.evaluate(() => window.__mm.lastExport);
      assert.ok(!r.error && !r.cancelled && r.bytes > 100_000, JSON.stringify(r));
      const drawn = d.framesDrawn - c.framesDrawn;
      const solved = d.xyResults - c.xyResults;
      assert.ok(drawn >= 3 && solved >= 3, `while the GLB baked the page drew ${drawn} frames and had ${solved} solver results`);
      // Back to the default for the next test; the loop plays on after the dialog closes.
      await page.setChecked('#export-dialog input[name=play]', false);
      await playButton('Play', 'unticked, the model holds again');
      await page.click('#export-dialog button[value=close]');
      await playButton('Pause', 'closing the dialog plays the loop again');
    });

    test('Cancel stops a long export and the page keeps taking keys meanwhile', { timeout: 120_000 }, async () => {
      const { page } = app;
      await page.keyboard.press('Control+e');
      await page.waitForSelector('#export-dialog[open]');
      await page.selectOption('#export-dialog select[name=format]', 'glb');
      await page.fill('#export-dialog input[name=cycles]', '16');
      await page.click('#export-dialog button[value=export]');
      await page.waitForFunction(() => /Baking frame [1-9]/.test(document.querySelector('#export-dialog .export-note').textContent), null, { timeout: 60_000 });
      // The editor still answers while the worker bakes.
      const before = await page.evaluate(() => window.__mm.mode);
      await page.evaluate((key) => window.dispatchEvent(new KeyboardEvent('keydown', { key })), before === 'inflate' ? '3' : '2');
      const during = await page.evaluate(() => window.__mm.mode);
      assert.notEqual(during, before, 'a mode key is handled during the export');
      await page.click('#export-dialog button[value=cancel]');
      await page.waitForFunction(() => window.__mm.lastExport?.cancelled === true, null, { timeout: 5_000 });
      assert.match(await page.textContent('#export-dialog .export-note'), /cancelled/i);
      assert.equal(await page.isDisabled('#export-dialog button[value=export]'), false, 'a new export can start');
      await page.click('#export-dialog button[value=close]');
    });
  });
}

/** Image descriptors and the sum of frame delays of a GIF, walking its blocks. */
function gifFrames(b) {
  let at = 13;
  if (b[10] & 0x80) at += 3 * (1 << ((b[10] & 7) + 1));
  let frames = 0;
  let centiseconds = 0;
  const skipSubBlocks = () => { while (b[at] !== 0) at += b[at] + 1; at += 1; };
  while (at < b.length) {
    const t = b[at];
    if (t === 0x3b) break;
    if (t === 0x21) {
      if (b[at + 1] === 0xf9) centiseconds += b[at + 4] | (b[at + 5] << 8);
      at += 2;
      skipSubBlocks();
    } else if (t === 0x2c) {
      frames += 1;
      const packed = b[at + 9];
      at += 10;
      if (packed & 0x80) at += 3 * (1 << ((packed & 7) + 1));
      at += 1; // LZW minimum code size
      skipSubBlocks();
    } else {
      throw new Error(`unexpected GIF block 0x${t.toString(16)} at ${at}`);
    }
  }
  return { frames, centiseconds };
}
