// Delivery: compressed files with the right types, the Content-Security-Policy (the app runs
// under it with no violation, and it does stop inline script), and offline use through the
// service worker (load once, lose the network and the server, reload, draw, get a model; a new
// build replaces the old cache).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { brotliDecompressSync, gunzipSync } from 'node:zlib';
import { chromium } from 'playwright-core';
import { CSP, serve } from '../../scripts/serve.mjs';
import { FLAGS, startServer, drawMouse, waitSettled } from './browser.mjs';

let server, base;
before(async () => ({ server, base } = await startServer()));
after(() => server.close());

const STROKE = Array.from({ length: 40 }, (_, k) => [400 + 110 * Math.cos((k / 39) * 2 * Math.PI), 380 + 80 * Math.sin((k / 39) * 2 * Math.PI)]);
const wasm = readFileSync(new URL('../../dist/pkg/page/mm_page_bg.wasm', import.meta.url));

test('the wasm is sent compressed as the request allows, as application/wasm', async () => {
  const url = `${base}/dist/pkg/page/mm_page_bg.wasm`;
  for (const [accept, encoding, decode] of [['br, gzip', 'br', brotliDecompressSync], ['gzip', 'gzip', gunzipSync], ['identity', undefined, (b) => b]]) {
    // node's fetch would decode for us: ask with http.get semantics through a raw request.
    const res = await fetch(url, { headers: { 'accept-encoding': accept } });
    assert.equal(res.headers.get('content-type'), 'application/wasm');
    assert.equal(res.headers.get('content-encoding') ?? undefined, encoding, accept);
    const raw = await new Promise((ok, fail) => {
      import('node:http').then(({ get }) => get(url, { headers: { 'accept-encoding': accept } }, (r) => {
        const parts = [];
        r.on('data', (d) => parts.push(d)).on('end', () => ok(Buffer.concat(parts))).on('error', fail);
      }).on('error', fail));
    });
    if (encoding) assert.ok(raw.length < wasm.length / 2, `${encoding}: ${raw.length} of ${wasm.length} bytes`);
    assert.ok(decode(raw).equals(wasm), `${accept}: the decoded body is the module`);
  }
  const page = await fetch(`${base}/`, { headers: { 'accept-encoding': 'gzip' } });
  assert.equal(page.headers.get('content-security-policy'), CSP);
  const html = await page.text();
  const meta = html.match(/http-equiv="Content-Security-Policy" content="([^"]+)"/);
  assert.ok(meta, 'index.html carries the policy as a meta tag');
  // The meta tag says what the header says, less frame-ancestors (which a meta tag cannot).
  assert.equal(meta[1], CSP.replace("; frame-ancestors 'none'", ''));
});

test('the app runs under its Content-Security-Policy with no violation, and inline script is refused', async () => {
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: FLAGS });
  try {
    const page = await browser.newPage({ viewport: { width: 1200, height: 900 } });
    const problems = [];
    page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
    page.on('pageerror', (e) => problems.push(`page: ${e.message}`));
    await page.addInitScript(() => {
      window.__violations = [];
      document.addEventListener('securitypolicyviolation', (e) => window.__violations.push(`${e.effectiveDirective} ${e.blockedURI}`));
    });
    await page.goto(`${base}/?test`);
    await page.waitForFunction(() => window.__mm && window.__mm.backend, null, { timeout: 60_000 });
    await drawMouse(page, STROKE);
    await page.waitForFunction(() => window.__mm.parts.length === 1);
    await page.keyboard.press('3');
    await waitSettled(page, 100);
    assert.deepEqual(await page.evaluate(() => window.__violations), []);
    assert.deepEqual(problems, []);
    // The policy is in force: an inline script neither runs nor goes unreported.
    const ran = await page.evaluate(async () => {
      const s = document.createElement('script');
      s.textContent = 'window.__inlineRan = true';
      document.body.append(s);
      await new Promise((r) => setTimeout(r, 50));
      return window.__inlineRan === true;
    });
    assert.equal(ran, false);
    // Reported once per policy in force (the header's and the meta tag's), as script-src-elem.
    const reported = await page.evaluate(() => window.__violations.map((v) => v.split(' ')[0]));
    assert.ok(reported.length >= 1 && reported.every((d) => d === 'script-src-elem'), String(reported));
  } finally {
    await browser.close();
  }
});

test('after one visit the app loads, draws and builds with no network; a new build replaces the cache', async () => {
  // A server of its own, to stop it while the page is offline.
  const own = await startServer();
  const port = own.server.address().port;
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: FLAGS });
  try {
    const context = await browser.newContext({ viewport: { width: 1200, height: 900 } });
    const page = await context.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(`${own.base}/?test&sw`);
    await page.waitForFunction(() => window.__mm && window.__mm.backend, null, { timeout: 60_000 });
    await page.waitForFunction(() => navigator.serviceWorker.controller !== null, null, { timeout: 60_000 });
    const build = JSON.parse(readFileSync(new URL('../../dist/build.json', import.meta.url), 'utf8'));
    assert.deepEqual(await page.evaluate(() => caches.keys()), [`monster-mash-${build.version}`]);
    const cached = await page.evaluate(async (v) => (await (await caches.open(`monster-mash-${v}`)).keys()).length, build.version);
    assert.equal(cached, Object.keys(build.files).length);

    await context.setOffline(true);
    own.server.closeAllConnections();
    await new Promise((r) => own.server.close(r));
    // Really gone: a file the worker does not keep cannot be had.
    assert.equal(await page.evaluate(() => fetch('README.md').then(() => 'fetched', () => 'failed')), 'failed');
    await page.reload();
    await page.waitForFunction(() => window.__mm && window.__mm.backend, null, { timeout: 60_000 });
    await drawMouse(page, STROKE);
    await page.waitForFunction(() => window.__mm.parts.length === 1);
    await page.keyboard.press('3');
    await waitSettled(page, 100);
    assert.ok(await page.evaluate(() => window.__mm.vertexCount) > 100);
    // A share link opens with no network too, already playing in the viewer.
    const link = new URL(await page.evaluate(() => window.__mm.shareUrl()));
    await page.goto('about:blank');
    await page.goto(`${own.base}/?test&sw${link.hash}`);
    await page.waitForFunction(() => window.__mm && window.__mm.backend && window.__mm.viewer && window.__mm.motion.playing, null, { timeout: 60_000 });
    assert.equal((await page.evaluate(() => window.__mm.parts)).length, 1);
    assert.deepEqual(errors, []);

    // A new build (here: the same files under another version) installs beside the old one,
    // takes over, and the old build's cache is gone. Same port: the same origin.
    await context.setOffline(false);
    const next = `${build.version}-next`;
    const sw = readFileSync(new URL('../../sw.js', import.meta.url), 'utf8').replace(build.version, next);
    const again = await serve(port, '127.0.0.1', { '/sw.js': sw });
    try {
      await page.evaluate(() => navigator.serviceWorker.getRegistration().then((r) => r.update()));
      await page.waitForFunction((v) => caches.keys().then((k) => k.length === 1 && k[0] === `monster-mash-${v}`), next, { timeout: 60_000, polling: 100 });
    } finally {
      again.close();
    }
  } finally {
    await browser.close();
    own.server.close();
  }
});
