// Times the page's exports in headless Chromium (the quadruped's recorded walk, 1200 × 900
// viewport): each format through the Export dialog, its total time, the export worker's share
// (setup: model, settle, bind; bake: and the solver frames) and the file size; and while the GLB
// bakes, the frames the page draws per second and its main-thread gaps (with --play, the model playing).
// `node scripts/bench-export.mjs [webgl2] [--glb] [--play]` (`--glb`: four GLB exports in a row,
// through the one export worker the dialog keeps; `--play`: with the dialog's Keep the model
// playing ticked, so the model plays on beside the bake); numbers go to docs/PERFORMANCE.md.
import { readFileSync } from 'node:fs';
import { openApp, startServer, waitSettled } from '../tests/e2e/browser.mjs';
import { WALK } from '../tests/formats/mm.mjs';

const query = process.argv.includes('webgl2') ? '&backend=webgl2' : '';
const { server, base } = await startServer();
const { browser, page } = await openApp(base, query);
try {
  await page.setInputFiles('#openfile', { name: 'quadruped-walk.json', mimeType: 'application/json', buffer: readFileSync(WALK) });
  await page.waitForFunction(() => window.__mm.pins.some((p) => p.animated), null, { timeout: 60_000 });
  await waitSettled(page);
  await page.keyboard.press('3');
  await page.evaluate(() => {
    window.showDirectoryPicker = async () => ({ getFileHandle: async () => ({ createWritable: async () => ({ write: async () => {}, close: async () => {} }) }) });
  });
  const runs = process.argv.includes('--glb') ? Array.from({ length: 4 }, () => ['glb', {}]) : [
    ['glb', {}], ['obj-pose', { time: '0.5' }], ['obj-sequence', {}], ['png', { scale: '1' }], ['png', { scale: '2' }],
    ['gif', { fps: '15', scale: '0.5' }], ['webm', { fps: '30', loops: '2', scale: '1' }],
  ];
  for (const [format, opts] of runs) {
    await page.keyboard.press('Control+e');
    await page.waitForSelector('#export-dialog[open]');
    await page.selectOption('#export-dialog select[name=format]', format);
    if (format !== 'png' && format !== 'obj-pose') await page.fill('#export-dialog input[name=fps]', opts.fps ?? '30');
    if (opts.loops) await page.fill('#export-dialog input[name=loops]', opts.loops);
    if (opts.time) await page.fill('#export-dialog input[name=time]', opts.time);
    if (opts.scale) await page.selectOption('#export-dialog select[name=scale]', opts.scale);
    await page.setChecked('#export-dialog input[name=play]', process.argv.includes('--play'));
    const size = await page.textContent('#export-dialog output[name=size]');
    page.on('download', () => {});
    const before = await page.evaluate(() => ({ ...window.__mm.activity, t: performance.now() }));
    await page.click('#export-dialog button[value=export]');
    const samples = [];
    while (await page.evaluate(() => window.__mm.lastExport?.pending)) {
      samples.push(await page.evaluate(() => window.__mm.frameStats));
      await new Promise((r) => setTimeout(r, 250));
    }
    const r = await page.evaluate(() => window.__mm.lastExport);
    const after = await page.evaluate(() => ({ ...window.__mm.activity, t: performance.now() }));
    const during = (k) => after[k] - before[k];
    const fps = samples.map((s) => s.framesShown);
    const gaps = samples.map((s) => s.mainGapP99Ms);
    console.log(JSON.stringify({
      format, size: ['png', 'gif', 'webm'].includes(format) ? size : undefined, ...r,
      framesShownPerS: fps.length ? [Math.min(...fps), Math.max(...fps)] : null,
      // Totals over the export (the per-second window above is only renewed by a drawn frame).
      during: { s: +((after.t - before.t) / 1000).toFixed(2), framesDrawn: during('framesDrawn'), xyResults: during('xyResults'), zResults: during('zResults') },
      mainGapP99Ms: gaps.length ? Math.round(Math.max(...gaps)) : null,
    }));
    await page.click('#export-dialog button[value=close]');
  }
} finally {
  await browser.close();
  server.close();
}
