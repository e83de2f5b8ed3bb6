// The exported GLB loads and plays in three.js (GLTFLoader + AnimationMixer) in headless
// Chromium: the frame at a quarter of the cycle differs from the first, and its silhouette is
// where the baked positions at that time project (rasterised here from the OBJ of that frame),
// within 2 px.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { chromium } from 'playwright-core';
import { FLAGS, startServer } from './browser.mjs';
import { ROOT, WALK, mm, readObj, tempDir } from '../formats/mm.mjs';
import { count, maskFromString as fromString, mismatches as mismatchesAt, rasterise as rasteriseAt } from './silhouette.mjs';

const W = 400;
const H = 300;
const TOLERANCE_PX = 2;

// The silhouette checks the page's export test uses, at this test's image size.
const rasterise = (obj, view) => rasteriseAt(obj, view, W, H);
const mismatches = (a, b, r) => mismatchesAt(a, b, r, W, H);

/** `glb` (a path) loaded in the three.js player page of a fresh browser, fitted to `view`;
 *  `check(page, info, errors)` runs on it (errors: the page's errors so far). */
async function inPlayer(glb, view, check) {
  const { server, base } = await startServer();
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: FLAGS });
  try {
    const page = await browser.newPage({ viewport: { width: 500, height: 400 } });
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    await page.route('**/__export/model.glb', (route) => route.fulfill({ body: readFileSync(glb), contentType: 'model/gltf-binary' }));
    await page.goto(`${base}/tests/e2e/gltf-player.html`);
    await page.waitForFunction(() => window.playerReady, null, { timeout: 60_000 });
    const info = await page.evaluate((v) => window.player.load('/__export/model.glb', v), view);
    await check(page, info, errors);
  } finally {
    await browser.close();
    server.close();
  }
}

test('three.js plays the exported loop where the bake has it', { timeout: 240_000 }, async () => {
  const dir = tempDir();
  const glb = join(dir, 'anim.glb');
  const stats = mm(['export', WALK, '--out', glb]);
  mm(['export', WALK, '--out', `${join(dir, 'frames')}/`]);
  const quarter = stats.frames / 4;
  assert.equal(quarter, 15, '60 frames: a quarter of the cycle is a frame');
  const first = readObj(readFileSync(join(dir, 'frames', 'frame-0000.obj'), 'utf8'));
  const atQuarter = readObj(readFileSync(join(dir, 'frames', `frame-${String(quarter).padStart(4, '0')}.obj`), 'utf8'));
  // The window: the first frame's box with a margin, at the canvas's aspect.
  const xs = first.v.map((p) => p[0]);
  const ys = first.v.map((p) => p[1]);
  const cx = (Math.min(...xs) + Math.max(...xs)) / 2;
  const cy = (Math.min(...ys) + Math.max(...ys)) / 2;
  const half = Math.max(Math.max(...xs) - Math.min(...xs), ((Math.max(...ys) - Math.min(...ys)) * W) / H) * 0.6;
  const view = { left: cx - half, right: cx + half, top: cy + (half * H) / W, bottom: cy - (half * H) / W };

  await inPlayer(glb, view, async (page, info, errors) => {
    assert.deepEqual(errors, []);
    assert.ok(Math.abs(info.duration - stats.cycle_s) < 1 / 30, `clip lasts ${info.duration} s`);
    assert.ok(info.meshes.length >= 12, `${info.meshes.length} meshes`);
    assert.ok(info.meshes.some((m) => m.targets === stats.targets), 'morph targets loaded');
    assert.ok(info.tracks > 0);

    const t = (quarter * stats.duration_s) / stats.frames;
    const render0 = fromString(await page.evaluate(() => window.player.maskAt(0)));
    const renderQ = fromString(await page.evaluate((time) => window.player.maskAt(time), t));
    const renderEnd = fromString(await page.evaluate((time) => window.player.maskAt(time), stats.duration_s - 1e-4));
    const baked0 = rasterise(first, view);
    const bakedQ = rasterise(atQuarter, view);
    assert.ok(count(render0) > 5000, `the model covers ${count(render0)} px`);
    // The frames differ…
    const changed = render0.reduce((s, x, i) => s + (x !== renderQ[i] ? 1 : 0), 0);
    assert.ok(changed > 200, `only ${changed} px changed between 0 and ¼ cycle`);
    // …and each is where the bake has it, within 2 px; the ¼-cycle render is not where the
    // first frame is (the check can tell them apart).
    assert.equal(mismatches(render0, baked0, TOLERANCE_PX), 0, 'frame 0 against the bake');
    assert.equal(mismatches(renderQ, bakedQ, TOLERANCE_PX), 0, '¼ cycle against the bake');
    assert.ok(mismatches(render0, bakedQ, TOLERANCE_PX) > 50, 'frame 0 is not the ¼-cycle pose');
    // Just before the loop wraps it is back at the first frame (no jump when it loops).
    assert.equal(mismatches(renderEnd, baked0, TOLERANCE_PX), 0, 'the end meets the start');
    assert.deepEqual(errors, []);
  });
});

test('three.js shows the tracing image on the textured export where the rest pose lies over it', { timeout: 240_000 }, async () => {
  // A project with a two-colour tracing image: left half of the canvas red, right half blue.
  const dir = tempDir();
  const png = readFileSync(join(ROOT, 'tests/fixtures/two-colour.png'));
  const project = join(dir, 'walk.mmproj');
  writeFileSync(project, JSON.stringify({
    format: 'monster-mash-project', version: 1, title: 'walk', settings: { texture: true },
    sketch: JSON.parse(readFileSync(WALK, 'utf8')),
    tracing_image: { mime: 'image/png', data: png.toString('base64') },
  }));
  const glb = join(dir, 'textured.glb');
  mm(['export', project, '--out', glb, '--texture']);
  mm(['export', project, '--out', `${join(dir, 'frames')}/`, '--texture']);
  // Frame 0's vertices (export space) with their uvs and normals: the front-facing ones well
  // inside either half say which colour their pixel must show.
  const text = readFileSync(join(dir, 'frames', 'frame-0000.obj'), 'utf8');
  const rows = (tag) => text.split('\n').filter((l) => l.startsWith(`${tag} `)).map((l) => l.trim().split(/\s+/).slice(1).map(Number));
  const v = rows('v');
  const vt = rows('vt');
  const vn = rows('vn');
  assert.equal(vt.length, v.length);
  const xs = v.map((p) => p[0]);
  const ys = v.map((p) => p[1]);
  const cx = (Math.min(...xs) + Math.max(...xs)) / 2;
  const cy = (Math.min(...ys) + Math.max(...ys)) / 2;
  const half = Math.max(Math.max(...xs) - Math.min(...xs), ((Math.max(...ys) - Math.min(...ys)) * W) / H) * 0.6;
  const view = { left: cx - half, right: cx + half, top: cy + (half * H) / W, bottom: cy - (half * H) / W };
  const pixel = ([x, y]) => [Math.floor(((x - view.left) / (view.right - view.left)) * W), Math.floor(((view.top - y) / (view.top - view.bottom)) * H)];
  const pick = (side) => v.map((p, i) => ({ p, i }))
    .filter(({ i }) => vn[i][2] > 0.9 && (side === 'red' ? vt[i][0] < 0.42 : vt[i][0] > 0.58))
    .filter((_, k) => k % 3 === 0).slice(0, 25).map(({ p }) => pixel(p));
  const reds = pick('red');
  const blues = pick('blue');
  assert.ok(reds.length >= 10 && blues.length >= 10, `${reds.length} red and ${blues.length} blue points`);

  await inPlayer(glb, view, async (page, info, errors) => {
    const colours = await page.evaluate((px) => window.player.colorsAt(0, px), [...reds, ...blues]);
    const isRed = ([r, g, b]) => r > 150 && g < 80 && b < 80;
    const isBlue = ([r, g, b]) => b > 150 && r < 80 && g < 80;
    const redOk = colours.slice(0, reds.length).filter(isRed).length;
    const blueOk = colours.slice(reds.length).filter(isBlue).length;
    // A point near a silhouette may show what lies in front of it; nearly all show their half.
    assert.ok(redOk >= 0.8 * reds.length, `${redOk}/${reds.length} red: ${JSON.stringify(colours.slice(0, reds.length))}`);
    assert.ok(blueOk >= 0.8 * blues.length, `${blueOk}/${blues.length} blue: ${JSON.stringify(colours.slice(reds.length))}`);
    assert.deepEqual(errors, []);
  });
});
