// Shared set-up for the end-to-end tests: the static server, Debian's Chromium with the flags
// that make both WebGPU and WebGL2 render headless (SwiftShader), and small page helpers.
import { chromium } from 'playwright-core';
import { readFileSync } from 'node:fs';
import { serve } from '../../scripts/serve.mjs';

export const FLAGS = [
  '--no-sandbox', '--enable-unsafe-webgpu', '--enable-features=Vulkan', '--use-vulkan=swiftshader',
  '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic',
  '--autoplay-policy=no-user-gesture-required',
];

export const QUADRUPED = JSON.parse(readFileSync(new URL('../fixtures/quadruped.json', import.meta.url), 'utf8'));

export async function startServer() {
  const server = await serve(0);
  return { server, base: `http://127.0.0.1:${server.address().port}` };
}

/** A fresh browser (fresh profile) and page; collects page errors. */
export async function openApp(base, query = '', viewport = { width: 1200, height: 900 }) {
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: FLAGS });
  const context = await browser.newContext({ viewport });
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(`${base}/?test${query}`);
  await page.waitForFunction(() => window.__mm && window.__mm.backend, null, { timeout: 60_000 });
  return { browser, context, page, errors };
}

/** Draws a stroke given in sketch px with the mouse. */
export async function drawMouse(page, points) {
  const c = await page.evaluate((pts) => pts.map(([x, y]) => window.__mm.clientFromSketch(x, y)), points);
  await page.mouse.move(c[0].x, c[0].y);
  await page.mouse.down();
  for (const p of c.slice(1)) await page.mouse.move(p.x, p.y);
  await page.mouse.up();
}

/** Draws a stroke with trusted pen events (pressure) through CDP. */
export async function drawPen(page, points) {
  const cdp = await page.context().newCDPSession(page);
  const c = await page.evaluate((pts) => pts.map(([x, y]) => window.__mm.clientFromSketch(x, y)), points);
  const send = (type, p, force) => cdp.send('Input.dispatchMouseEvent', {
    type, x: p.x, y: p.y, button: 'left', buttons: type === 'mouseReleased' ? 0 : 1, clickCount: 1, pointerType: 'pen', force,
  });
  await send('mousePressed', c[0], 0.4);
  for (const p of c.slice(1)) await send('mouseMoved', p, 0.6);
  await send('mouseReleased', c[c.length - 1], 0);
  await cdp.detach();
}

/** Page (client) coordinates of a sketch point. */
export const clientAt = (page, x, y) => page.evaluate(([a, b]) => window.__mm.clientFromSketch(a, b), [x, y]);

/** A mouse click at a sketch point. */
export async function clickAt(page, x, y) {
  const c = await clientAt(page, x, y);
  await page.mouse.click(c.x, c.y);
}

export const sketchJson = (page) => page.evaluate(() => window.__mm.sketchJson());

/** Waits until the model is built with at least `min` vertices and its depth settled. */
export async function waitSettled(page, min = 1000) {
  await page.waitForFunction((m) => window.__mm.vertexCount >= m && window.__mm.settled, min, { timeout: 120_000 });
}

/** Waits for the mode-change view transition to end, plus two frames to draw it. */
export async function waitView(page) {
  await page.waitForFunction(() => !window.__mm.viewAnimating, null, { timeout: 30_000 });
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
}

/**
 * `count + 1` shots of `points` (as `colorsAt` gives them) while a loop plays: one now, then
 * one each time the loop has gone on a further `step` of its length. Spaced by the app's loop
 * phase, not by wall time: a screenshot under SwiftShader takes a varying few hundred ms, which
 * spaced shots "a fifth of a loop apart" anywhere from a fifth to nearly a half.
 */
export async function shotsAcrossLoop(page, points, count, step = 0.2) {
  const start = await page.evaluate(() => window.__mm.motion.phase);
  const shots = [await colorsAt(page, points)];
  for (let k = 1; k <= count; k++) {
    const target = (start + step * k) % 1;
    await page.waitForFunction((t) => (window.__mm.motion.phase - t + 1) % 1 < 0.05, target, { timeout: 60_000 });
    shots.push(await colorsAt(page, points));
  }
  return shots;
}

/** RGB at canvas (sketch) points from a screenshot. */
export async function colorsAt(page, points) {
  const shot = await page.screenshot();
  const clients = await page.evaluate((pts) => pts.map(([x, y]) => window.__mm.clientFromSketch(x, y)), points);
  return page.evaluate(async ({ b64, clients }) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = new OffscreenCanvas(img.width, img.height);
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    return clients.map((p) => Array.from(g.getImageData(Math.round(p.x), Math.round(p.y), 1, 1).data.slice(0, 3)));
  }, { b64: shot.toString('base64'), clients });
}
