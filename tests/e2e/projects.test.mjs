// Projects, share links and the viewer, end to end: a link opens already playing in a fresh
// browser and never touches the recipient's own work; broken links change nothing; a killed
// browser loses nothing; the tracing image goes through save, open and reload; the reference
// app's .zip opens.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { execSync } from 'node:child_process';
import { chromium } from 'playwright-core';
import { startServer, openApp, drawMouse, sketchJson, waitSettled, FLAGS } from './browser.mjs';

const WALK = readFileSync(new URL('../fixtures/quadruped-walk.json', import.meta.url));
const REFERENCE_ZIP = readFileSync(new URL('../fixtures/reference-projects/quadruped.zip', import.meta.url));

let server, base;
before(async () => { ({ server, base } = await startServer()); });
after(() => server.close());

const circle = (cx, cy, r, n = 48) => Array.from({ length: n + 1 }, (_, i) => [cx + r * Math.cos((2 * Math.PI * i) / n), cy + r * Math.sin((2 * Math.PI * i) / n)]);
const stored = (page) => page.evaluate(() => window.__mm.stored());
const ready = (page) => page.waitForFunction(() => window.__mm && window.__mm.backend, null, { timeout: 60_000 });
const message = (page) => page.textContent('#message');

async function openFile(page, name, buffer, mimeType = 'application/json') {
  await page.setInputFiles('#openfile', { name, mimeType, buffer });
}

test('a share link opens playing in a fresh browser, as a viewer that keeps the recipient\'s work', { timeout: 400_000 }, async () => {
  const sender = await openApp(base);
  const recipient = await openApp(base);
  try {
    const { page } = sender;
    await openFile(page, 'walk.json', WALK);
    await page.waitForFunction(() => window.__mm.parts.length === 6);
    await page.fill('#title', 'Walker <script>');
    await page.press('#title', 'Enter');
    assert.equal(await page.evaluate(() => window.__mm.title), 'Walker <script>');
    // The Share button shows the link (and puts it on the clipboard where allowed).
    await page.click('#sharelink');
    await page.waitForSelector('#share:not([hidden])');
    const shown = await page.inputValue('#share-url');
    const url = await page.evaluate(() => window.__mm.shareUrl());
    assert.equal(shown, url);
    const fragment = new URL(url).hash.slice(1);
    assert.ok(fragment.length <= 4096, `fragment ${fragment.length} chars`);
    const sent = await page.evaluate(() => ({ parts: window.__mm.parts, pins: window.__mm.pins }));
    // The sender's part is done: its browser leaves the two cores to the recipient's.
    assert.deepEqual(sender.errors, []);
    await sender.browser.close();

    // The recipient has work of their own, autosaved.
    const r = recipient.page;
    await drawMouse(r, circle(400, 400, 90));
    await r.waitForFunction(() => window.__mm.parts.length === 1);
    await stored(r);
    const own = await sketchJson(r);

    await r.goto(`${base}/?test#${fragment}`);
    await ready(r);
    await r.waitForFunction(() => window.__mm.viewer && window.__mm.mode === 'animate' && window.__mm.motion.playing, null, { timeout: 60_000 });
    const got = await r.evaluate(() => ({ parts: window.__mm.parts, pins: window.__mm.pins, title: window.__mm.title }));
    assert.deepEqual(got.parts, sent.parts);
    assert.equal(got.title, 'Walker <script>');
    assert.equal(await r.title(), 'Walker <script> — Monster Mash');
    assert.equal(got.pins.length, sent.pins.length);
    for (const [a, b] of got.pins.map((p, i) => [p, sent.pins[i]])) {
      assert.ok(Math.hypot(a.at[0] - b.at[0], a.at[1] - b.at[1]) <= 0.5, `${a.name}: ${a.at} vs ${b.at}`);
      assert.equal(a.animated, b.animated);
      assert.equal(a.samples > 0, b.samples > 0);
    }
    // Already playing: the animated pin's surface moves.
    await waitSettled(r);
    const head = sent.pins.find((p) => p.animated);
    const at = () => r.evaluate(([x, y]) => window.__mm.surfacePointNow('head', 'front', x, y), head.at);
    // Polled rather than sampled once: on a loaded machine the first solved frames after the
    // pins are bound can take a while, which is not what this checks.
    const p0 = await at();
    let p1 = p0;
    for (let i = 0; i < 40 && p0 && p1 && Math.hypot(p1[0] - p0[0], p1[1] - p0[1]) <= 2; i++) {
      await r.waitForTimeout(250);
      p1 = await at();
    }
    assert.ok(p0 && p1 && Math.hypot(p1[0] - p0[0], p1[1] - p0[1]) > 2, `plays: ${p0} → ${p1}`);
    // The viewer shows the viewer bar and hides the editing tools; the title cannot be edited.
    assert.ok(await r.isVisible('#editcopy'));
    assert.ok(!(await r.isVisible('#record')));
    assert.ok(await r.evaluate(() => document.getElementById('title').readOnly));
    // Edits are refused with a hint, nothing is stored.
    await r.keyboard.press('Delete');
    assert.equal((await r.evaluate(() => window.__mm.parts)).length, 6);
    await stored(r);
    assert.equal((await r.evaluate(() => window.__mm.storedProjects())).length, 1);

    // Without the link, the recipient's own work is there as they left it.
    await r.goto(`${base}/?test`);
    await ready(r);
    assert.equal(await sketchJson(r), own);
    assert.equal(await r.evaluate(() => window.__mm.viewer), false);

    // "Edit a copy" makes the shared animation a project of their own, beside their work.
    await r.goto(`${base}/?test#${fragment}`);
    await ready(r);
    await r.waitForFunction(() => window.__mm.viewer);
    await r.click('#editcopy');
    await r.waitForFunction(() => !window.__mm.viewer);
    await stored(r);
    const list = await r.evaluate(() => window.__mm.storedProjects());
    assert.equal(list.length, 2);
    assert.equal(list[0].title, 'Walker <script>');
    assert.equal(await r.evaluate(() => location.hash), '', 'the link leaves the address once it is a copy');
    // The open screen lists both, titles as text, each with a thumbnail; the other is deletable.
    await r.keyboard.press('Control+Shift+O');
    await r.waitForSelector('#projects:not([hidden])');
    const titles = await r.$$eval('#projects .title', (els) => els.map((e) => e.textContent));
    assert.deepEqual(titles, ['Walker <script>', 'Untitled']);
    assert.equal(await r.$$eval('#projects script', (els) => els.length), 0);
    assert.equal(await r.$$eval('#projects img[src^="blob:"]', (els) => els.length), 2);
    await r.click('#projects li:nth-child(2) .open-project');
    await r.waitForFunction(() => window.__mm.parts.length === 1);
    assert.equal(await sketchJson(r), own);
    assert.deepEqual(recipient.errors, []);
  } finally {
    if (sender.browser.isConnected()) await sender.browser.close();
    await recipient.browser.close();
  }
});

test('broken and hostile links change nothing and say so', { timeout: 200_000 }, async () => {
  const { browser, page, errors } = await openApp(base);
  try {
    await drawMouse(page, circle(500, 400, 100));
    await page.waitForFunction(() => window.__mm.parts.length === 1);
    const before = await sketchJson(page);
    const good = new URL(await page.evaluate(() => window.__mm.shareUrl())).hash.slice(1);
    const bad = [
      'not-a-link',
      '%%%%',
      good.slice(0, Math.floor(good.length / 2)),
      `${good.slice(0, 12)}${'A'.repeat(40)}${good.slice(52)}`,
      'x'.repeat(20_000),
      '<img src=x onerror=alert(1)>',
    ];
    for (const [i, fragment] of bad.entries()) {
      await page.evaluate((f) => { location.hash = f; }, fragment);
      await page.waitForFunction(() => /This link could not be opened/.test(document.getElementById('message').textContent));
      await page.evaluate(() => { document.getElementById('message').textContent = ''; });
      assert.equal(await sketchJson(page), before, `link ${i}`);
      assert.equal(await page.evaluate(() => window.__mm.viewer), false);
    }
    assert.equal(await page.$$eval('img[src="x"]', (els) => els.length), 0);
    // A broken link at start-up: the user's own work opens instead.
    await page.goto(`${base}/?test#${good.slice(0, 20)}`);
    await ready(page);
    assert.equal(await sketchJson(page), before);
    assert.match(await message(page), /This link could not be opened/);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('a browser killed in the middle of a stroke loses nothing that was drawn', { timeout: 300_000 }, async () => {
  const dir = mkdtempSync(join(tmpdir(), 'mm-profile-'));
  const launch = () => chromium.launchPersistentContext(dir, { executablePath: '/usr/bin/chromium', args: FLAGS, viewport: { width: 1200, height: 900 } });
  try {
    let context = await launch();
    let page = context.pages()[0] ?? await context.newPage();
    await page.goto(`${base}/?test`);
    await ready(page);
    await drawMouse(page, circle(450, 400, 110));
    await drawMouse(page, circle(650, 350, 60));
    await page.waitForFunction(() => window.__mm.parts.length === 2);
    const drawn = await sketchJson(page);
    // A third stroke is under way when the whole browser is killed.
    const c = await page.evaluate(() => window.__mm.clientFromSketch(300, 600));
    await page.mouse.move(c.x, c.y);
    await page.mouse.down();
    for (let i = 1; i < 20; i++) await page.mouse.move(c.x + 5 * i, c.y + 3 * i);
    // The pattern's bracket keeps pkill from matching its own shell's command line.
    execSync(`pkill -9 -f -- '[-]-user-data-dir=${dir}'`); // fails if nothing was killed
    await context.close().catch(() => {});
    context = await launch();
    page = context.pages()[0] ?? await context.newPage();
    await page.goto(`${base}/?test`);
    await ready(page);
    assert.equal(await sketchJson(page), drawn);
    await context.close();
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

test('the tracing image goes through save, open and reload; the reference app\'s .zip opens', { timeout: 300_000 }, async () => {
  const { browser, page, errors } = await openApp(base);
  const other = await openApp(base);
  try {
    await drawMouse(page, circle(500, 400, 100));
    const png = await page.evaluate(async () => {
      const c = new OffscreenCanvas(40, 32);
      const g = c.getContext('2d');
      g.fillStyle = '#ff0000';
      g.fillRect(0, 0, 40, 32);
      return Array.from(new Uint8Array(await (await c.convertToBlob({ type: 'image/png' })).arrayBuffer()));
    });
    await page.setInputFiles('#imagefile', { name: 'red.png', mimeType: 'image/png', buffer: Buffer.from(png) });
    await page.waitForFunction(() => window.__mm.hasImage);
    // A file that is not an image is refused and changes nothing.
    const withImage = await page.evaluate(() => window.__mm.projectJson());
    await page.setInputFiles('#imagefile', { name: 'notes.png', mimeType: 'image/png', buffer: Buffer.from('hello') });
    await page.waitForFunction(() => /notes\.png/.test(document.getElementById('message').textContent));
    assert.equal(await page.evaluate(() => window.__mm.projectJson()), withImage);

    const [download] = await Promise.all([page.waitForEvent('download'), page.click('#save')]);
    assert.match(download.suggestedFilename(), /\.mmproj$/);
    const saved = readFileSync(await download.path());
    // Reload: the image is still there.
    await stored(page);
    await page.reload();
    await ready(page);
    await page.waitForFunction(() => window.__mm.hasImage);
    // Opened in another browser: the same project, image included.
    await openFile(other.page, 'mine.mmproj', saved);
    await other.page.waitForFunction(() => window.__mm.hasImage && window.__mm.parts.length === 1);
    assert.equal(await sketchJson(other.page), await sketchJson(page));
    // The authors' own .zip project opens with its six regions in layer order.
    await openFile(other.page, 'quadruped.zip', REFERENCE_ZIP, 'application/zip');
    await other.page.waitForFunction(() => window.__mm.parts.length === 6, null, { timeout: 60_000 });
    assert.deepEqual((await other.page.evaluate(() => window.__mm.parts)).map((p) => p.name), ['region-1', 'region-2', 'region-0', 'region-3', 'region-4', 'region-5']);
    await waitSettled(other.page);
    assert.deepEqual(errors, []);
    assert.deepEqual(other.errors, []);
  } finally {
    await browser.close();
    await other.browser.close();
  }
});

test('a full storage says so and offers a file save that keeps the work', { timeout: 200_000 }, async () => {
  const { browser, page, errors } = await openApp(base);
  try {
    await drawMouse(page, circle(500, 400, 100));
    await page.waitForFunction(() => window.__mm.parts.length === 1);
    await stored(page);
    // From here on the storage is full: every write is refused as a full disk refuses it.
    // (Chromium's own quota override through CDP does not reach IndexedDB writes headless.)
    await page.evaluate(() => {
      IDBObjectStore.prototype.put = function put() { throw new DOMException('The quota has been exceeded.', 'QuotaExceededError'); };
    });
    const png = await page.evaluate(async () => {
      const c = new OffscreenCanvas(64, 64);
      const g = c.getContext('2d');
      g.fillStyle = '#00aa00';
      g.fillRect(0, 0, 64, 64);
      return Array.from(new Uint8Array(await (await c.convertToBlob({ type: 'image/png' })).arrayBuffer()));
    });
    await page.setInputFiles('#imagefile', { name: 'noise.png', mimeType: 'image/png', buffer: Buffer.from(png) });
    await page.waitForSelector('#storage:not([hidden])', { timeout: 30_000 });
    assert.match(await page.textContent('#storage-text'), /storage is full/);
    const [download] = await Promise.all([page.waitForEvent('download'), page.click('#storage-save')]);
    const saved = readFileSync(await download.path(), 'utf8');
    assert.equal(saved, await page.evaluate(() => window.__mm.projectJson()));
    assert.ok(await page.evaluate(() => window.__mm.hasImage));
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});
