// Which page module the page loads: WebGPU gets dist/pkg/page (WebGPU only) and never fetches the
// WebGL2 build; `?backend=webgl2`, and a browser whose WebGPU gives no adapter, get
// dist/pkg/page-gl and never fetch the WebGPU-only build; a WebGPU renderer that fails to start
// after taking the canvas's webgpu context (`?webgpu=fail`) gives way to WebGL2 on a fresh canvas,
// says so, and draws.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { chromium } from 'playwright-core';
import { FLAGS, startServer, drawMouse, waitSettled, colorsAt } from './browser.mjs';

let server, base;
before(async () => ({ server, base } = await startServer()));
after(() => server.close());

const BACKGROUND = [240, 240, 242];
const isBackground = (c) => c.every((v, k) => Math.abs(v - BACKGROUND[k]) <= 6);
// An ellipse around (400, 380) canvas px: inflated, its middle is drawn in the part's colour.
const STROKE = Array.from({ length: 40 }, (_, k) => [400 + 120 * Math.cos((k / 39) * 2 * Math.PI), 380 + 90 * Math.sin((k / 39) * 2 * Math.PI)]);

/** Opens the app with `query` in a browser launched with `flags`; records the page modules'
 *  requests ('page' or 'page-gl', each file). */
async function open(query, flags = FLAGS) {
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: flags });
  const page = await browser.newPage({ viewport: { width: 1200, height: 900 } });
  const errors = [];
  const fetched = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('request', (r) => {
    const m = new URL(r.url()).pathname.match(/^\/dist\/pkg\/(page(?:-gl)?)\/(.+)$/);
    if (m) fetched.push(`${m[1]}/${m[2]}`);
  });
  await page.goto(`${base}/?test${query}`);
  await page.waitForFunction(() => window.__mm && window.__mm.backend, null, { timeout: 60_000 });
  return { browser, page, errors, fetched };
}

/** Draws the ellipse, inflates it and checks its middle is drawn (not the background) while a
 *  point well outside it is the background. */
async function drawsAModel(page) {
  await drawMouse(page, STROKE);
  await page.waitForFunction(() => window.__mm.parts.length === 1);
  await page.keyboard.press('3');
  await waitSettled(page, 100);
  await page.waitForTimeout(500);
  const [inside, outside] = await colorsAt(page, [[400, 380], [120, 120]]);
  assert.ok(!isBackground(inside), `the model is drawn: ${inside}`);
  assert.ok(isBackground(outside), `outside it the background: ${outside}`);
}

const cases = [
  { name: 'WebGPU loads the WebGPU-only module and not the WebGL2 one', query: '', backend: 'webgpu', module: 'page', not: 'page-gl' },
  { name: '?backend=webgl2 loads the WebGL2 module and not the WebGPU-only one', query: '&backend=webgl2', backend: 'webgl2', module: 'page-gl', not: 'page' },
  // Without --enable-unsafe-webgpu this Chromium has navigator.gpu but gives no adapter.
  { name: 'no WebGPU adapter: the WebGL2 module, and not the WebGPU-only one', query: '', flags: FLAGS.filter((f) => f !== '--enable-unsafe-webgpu'), backend: 'webgl2', module: 'page-gl', not: 'page' },
];
for (const c of cases) {
  test(c.name, { timeout: 180_000 }, async () => {
    const { browser, page, errors, fetched } = await open(c.query, c.flags);
    try {
      assert.equal(await page.evaluate(() => window.__mm.backend), c.backend);
      assert.equal(await page.evaluate(() => window.__mm.pageModule), c.module);
      await drawsAModel(page);
      assert.ok(fetched.includes(`${c.module}/mm_page_bg.wasm`), `fetched ${fetched}`);
      assert.deepEqual(fetched.filter((f) => f.startsWith(`${c.not}/`)), [], `never fetched ${c.not}/`);
      assert.equal(await page.evaluate(() => window.__mm.lastError), null);
      assert.deepEqual(errors, []);
    } finally {
      await browser.close();
    }
  });
}

test('a WebGPU renderer that fails to start gives way to the WebGL2 module on a fresh canvas, which draws', { timeout: 180_000 }, async () => {
  const { browser, page, errors, fetched } = await open('&webgpu=fail');
  try {
    assert.equal(await page.evaluate(() => window.__mm.backend), 'webgl2');
    assert.equal(await page.evaluate(() => window.__mm.pageModule), 'page-gl');
    // It tried the WebGPU module first, then loaded the WebGL2 one.
    assert.ok(fetched.includes('page/mm_page_bg.wasm') && fetched.includes('page-gl/mm_page_bg.wasm'), `fetched ${fetched}`);
    assert.match(await page.textContent('#message'), /WebGPU could not start .*: drawing with WebGL2/);
    // The canvas that gave out the webgpu context is gone: one canvas, and it is the view.
    assert.equal(await page.evaluate(() => document.querySelectorAll('canvas#view').length), 1);
    await drawsAModel(page);
    assert.equal(await page.evaluate(() => window.__mm.lastError), null);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});
