// The page: captures events (coalesced samples, palm rejection) and hands them to the editor
// (Rust, `src/editor`), which decides everything; carries out what it asks (post to the
// workers, show a message, store the document, draw); runs the workers, the DOM, audio and the
// renderer. No document, geometry or input rule lives here.
import { Metronome, useMetronomeModule } from './metronome.js';
import { TimelineBar } from './timeline-bar.js';
import { Gallery, gallerySeen } from './gallery.js';
import { openStore, attachWork, restoreAtStart, autosave, share, showImage, showBackground, showProjects, linkUrl, decodedImage, decodedBackground, whenStored, storedProjects } from './work.js';
import { ExportDialog } from './export.js';
import { attachPartPanel, syncPartPanel } from './part-panel.js';

const params = new URLSearchParams(location.search);
const TEST = params.has('test');
const FORCE_WEBGL = params.get('backend') === 'webgl2';
const PANIC = params.get('panic');
const NO_GRAPHICS = TEST && params.get('graphics') === 'fail'; // tests: as if set-up failed
// Tests: the WebGPU renderer's start fails after it took the canvas's webgpu context.
const FAIL_WEBGPU = TEST && params.get('webgpu') === 'fail';
// A first visit shows the example and the gallery; tests (`?test`) start empty unless they ask
// for a visitor's start (`&firstvisit`).
const AS_VISITOR = !TEST || params.has('firstvisit');
const $ = (id) => document.getElementById(id);
const now = () => performance.now();

let canvas = $('view');
let editor = null;
let scene = null;
let metronome = null;
let timelineBar = null;
let exportDialog = null;
let lastError = null;
let pageWasm = null; // the page module's exports (its memory is in the test hook's memory figures)
let mm = null; // the page module chosen (pageModule): its JS bindings
let pageModule = null; // 'page' (WebGPU only) or 'page-gl' (WebGL2 only): which dist/pkg/… it is
let fellBack = null; // why WebGPU did not start, when the page fell back to WebGL2 after trying it
const stats = { xyFps: 0, zFps: 0, xyMs: 0, maxViolation: 0, zStaleness: 0, xyWasmBytes: 0, zWasmBytes: 0, xyResults: 0, zResults: 0, framesDrawn: 0 };
const shown = []; // times of frames drawn in the last second
let xyToAck = false; // an xy result came in since the last frame: tell worker xy it was drawn

// ---------------------------------------------------------------- the editor's effects
/** Holds the model while the Export dialog is open: a playing loop pauses and the solver workers
 *  stop converging the pose shown (worker xy steps again when released). On a machine whose CPU is
 *  the limit, the playing model's two solver workers and its drawing take the cores the bake
 *  needs (measured: up to 1.7× the GLB bake's time). Returns the function that lets go (playing
 *  again if it was, and nothing else paused or resumed it meanwhile). */
function holdPlayback() {
  if (!editor) return null;
  const wasPlaying = JSON.parse(editor.toolbarJson()).playing;
  if (wasPlaying) run(editor.command('play', now()));
  workers.xy?.postMessage({ type: 'hold', on: true });
  return () => {
    workers.xy?.postMessage({ type: 'hold', on: false });
    if (wasPlaying && editor && !JSON.parse(editor.toolbarJson()).playing) run(editor.command('play', now()));
  };
}

function run(json) {
  for (const e of JSON.parse(json)) {
    switch (e.type) {
      case 'build': workers.build(e.generation, e.sketch, e.fullRotations); break;
      case 'pins': workers.xy?.postMessage({ type: 'pins', generation: e.generation, pins: e.pins }); break;
      case 'partScales': workers.xy?.postMessage({ type: 'partScales', generation: e.generation, scales: e.scales }); break;
      case 'layerOrder': workers.z?.postMessage({ type: 'layerOrder', generation: e.generation, pairs: e.pairs }); break;
      case 'jiggle': workers.xy?.postMessage({ type: 'jiggle', generation: e.generation, active: e.active }); break;
      case 'resetPose': workers.xy?.postMessage({ type: 'reset' }); break;
      case 'redraw': requestDraw(); break;
      case 'message': showMessage(e.text, e.ms, e.tone); break;
      case 'status': $('status').textContent = e.text; break;
      case 'autosave': autosave(e.fresh); break;
      case 'tracingImage': showImage(); break;
      case 'backgroundImage': showBackground(); break;
      case 'share': share(e.fragment, e.notes); break;
      case 'showProjects': showProjects(); break;
      case 'toolbar': syncToolbar(); break;
      case 'openFileDialog': $('openfile').click(); break;
      case 'openImageDialog': $('imagefile').click(); break;
      case 'openBackgroundDialog': $('bgfile').click(); break;
      case 'download': download(e.name, e.text, e.mime); break;
      case 'exportDialog': exportDialog.open(); break;
      case 'toggleHelp': $('sheet').hidden = !$('sheet').hidden; break;
      case 'metronome':
        try { metronome.set(e.on); } catch (err) { run(editor.metronomeFailed(err.message, now())); }
        break;
      case 'wake': setTimeout(() => run(editor.wake(now())), e.ms); break;
      default: break; // clearModel: the renderer follows the editor's model
    }
  }
}

// ---------------------------------------------------------------- messages
let messageTimer = 0;
function showMessage(text, ms = 6000, tone = 'info') {
  if (tone === 'error') lastError = text;
  const el = $('message');
  el.textContent = text;
  el.dataset.tone = tone;
  el.hidden = false;
  clearTimeout(messageTimer);
  messageTimer = setTimeout(() => { el.hidden = true; }, ms);
}
function download(name, text, type) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([text], { type }));
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

// ---------------------------------------------------------------- toolbar and sheet
function syncToolbar() {
  const t = JSON.parse(editor.toolbarJson());
  const press = (id, on) => $(id).setAttribute('aria-pressed', String(on));
  document.querySelectorAll('[data-mode]').forEach((b) => b.classList.toggle('active', b.dataset.mode === t.mode));
  press('behind', t.behind); press('backpin', t.backPins); press('rotate', t.rotate);
  press('record', t.record); press('play', t.playing); press('metronome', t.metronome); press('pins', t.showPins);
  press('texture', t.texture && t.hasImage); press('shading', t.shading); press('template', t.showTemplate);
  press('rotations', t.fullRotations);
  $('texture').disabled = !t.hasImage;
  $('template').disabled = !t.hasImage;
  $('removebg').hidden = !t.hasBackground;
  $('play').textContent = t.playing ? 'Pause' : 'Play';
  $('recmode').textContent = { overwrite: 'Overwrite', average: 'Average', 'time-scaled': 'Scaled' }[t.recordMode];
  $('recmode').title = `${t.recordModeHint} (T changes)`;
  if (document.activeElement !== $('bpm')) $('bpm').value = t.bpm;
  $('undo').disabled = !t.canUndo;
  $('redo').disabled = !t.canRedo;
  $('motion-tools').hidden = t.mode !== 'animate';
  document.body.classList.toggle('viewer', t.viewer);
  $('viewer-bar').hidden = !t.viewer;
  $('title').readOnly = t.viewer;
  if (document.activeElement !== $('title')) $('title').value = t.title;
  document.title = t.title ? `${t.title} — Monster Mash` : 'Monster Mash';
  syncPartPanel(t);
}
function buildSheet() {
  const table = $('sheet').querySelector('table');
  for (const s of JSON.parse(mm.WebEditor.shortcutsJson())) {
    const row = table.insertRow();
    const keys = row.insertCell();
    s.keys.forEach((k, i) => {
      if (i) keys.append(' ');
      const kbd = document.createElement('kbd');
      kbd.textContent = k;
      keys.append(kbd);
    });
    if (s.also) keys.append(` ${s.also}`);
    row.insertCell().textContent = s.what;
  }
}

// ---------------------------------------------------------------- workers
const workers = {
  xy: null, z: null,
  start() {
    this.xy?.terminate(); this.z?.terminate();
    this.xy = new Worker(new URL('./worker-xy.js', import.meta.url), { type: 'module' });
    this.z = new Worker(new URL('./worker-z.js', import.meta.url), { type: 'module' });
    const channel = new MessageChannel();
    this.xy.postMessage({ type: 'port', port: channel.port1 }, [channel.port1]);
    this.z.postMessage({ type: 'port', port: channel.port2 }, [channel.port2]);
    for (const [name, w] of [['xy', this.xy], ['z', this.z]]) {
      w.onmessage = (e) => onWorker(name, e.data);
      w.onerror = (e) => crashed(name, e.message || 'the worker failed to load');
      w.onmessageerror = () => crashed(name, 'a message could not be read');
    }
  },
  // Worker xy builds and hands the model to worker z.
  build(generation, sketch, fullRotations) { this.xy?.postMessage({ type: 'build', generation, sketch, fullRotations }); },
};
function crashed(name, message) {
  lastError = `${name} worker: ${message}`;
  $('recovery-text').textContent = `The ${name === 'xy' ? 'pose' : name === 'z' ? 'depth' : 'page'} solver stopped: ${message}`;
  $('recovery').hidden = false;
  try { if (editor) autosave(); } catch (_) { /* the page's module itself may be gone */ }
}
function onWorker(name, m) {
  const t = now();
  switch (m.type) {
    case 'panic': crashed(name, m.message); break;
    case 'buildError': run(editor.buildFailed(m.generation, m.message, t)); break;
    case 'solverError': run(editor.solverFailed(name, m.message, t)); break;
    case 'built': {
      const b = m.mesh;
      run(editor.modelBuilt(m.generation, b.positions, b.indices, b.facePart, b.faceSide, b.parts, b.warnings, t));
      break;
    }
    case 'lost': run(editor.pinsLost(m.generation, Float64Array.from(m.ids), t)); break;
    case 'xy':
      stats.xyFps = m.stats.fps; stats.xyMs = m.stats.msMedian; stats.xyWasmBytes = m.stats.wasmBytes;
      xyToAck = true;
      stats.xyResults++;
      run(editor.xy(m.generation, m.xy, t));
      break;
    case 'z':
      stats.zFps = m.stats.fps; stats.maxViolation = m.report.maxViolation ?? 0; stats.zWasmBytes = m.stats.wasmBytes;
      // Worker clocks have their own origins: compare absolute times.
      stats.zStaleness = performance.timeOrigin + t - m.xyTime;
      stats.zResults++;
      run(editor.z(m.generation, m.z, t));
      break;
    default: break;
  }
}

// ---------------------------------------------------------------- input
const pens = new Set();
const local = (e) => { const r = canvas.getBoundingClientRect(); return [e.clientX - r.left, e.clientY - r.top]; };
function attachCanvasListeners() {
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('pointerdown', (e) => {
    if (!editor) return;
    if (e.pointerType === 'pen') pens.add(e.pointerId);
    if (e.pointerType === 'touch' && pens.size) return; // palm rejection while a pen is in use
    canvas.setPointerCapture(e.pointerId);
    const [x, y] = local(e);
    run(editor.pointerDown(e.pointerId, x, y, e.button, e.pointerType, e.pressure, e.shiftKey, e.ctrlKey || e.metaKey, e.altKey, now()));
  });
  canvas.addEventListener('pointermove', (e) => {
    if (!editor) return;
    const events = e.getCoalescedEvents?.() ?? [];
    const r = canvas.getBoundingClientRect();
    const flat = new Float64Array(3 * Math.max(1, events.length));
    (events.length ? events : [e]).forEach((c, i) => { flat[3 * i] = c.clientX - r.left; flat[3 * i + 1] = c.clientY - r.top; flat[3 * i + 2] = c.pressure; });
    run(editor.pointerMove(e.pointerId, flat, now()));
  });
  const end = (cancelled) => (e) => {
    pens.delete(e.pointerId);
    if (editor) run(cancelled ? editor.pointerCancel(e.pointerId, now()) : editor.pointerUp(e.pointerId, now()));
  };
  canvas.addEventListener('pointerup', end(false));
  canvas.addEventListener('pointercancel', end(true));
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    if (editor) { const [x, y] = local(e); run(editor.wheel(x, y, e.deltaY, now())); }
  }, { passive: false });
}
attachCanvasListeners();
window.addEventListener('keydown', (e) => {
  if (!editor || e.target instanceof HTMLInputElement) return;
  if (e.target.closest?.('[role=dialog]')) return;
  const ctrl = e.ctrlKey || e.metaKey;
  if (mm.WebEditor.isShortcut(e.key, e.shiftKey, ctrl, e.altKey)) e.preventDefault();
  run(editor.keyDown(e.key, e.shiftKey, ctrl, e.altKey, e.repeat, now()));
});
window.addEventListener('keyup', (e) => { if (editor && !(e.target instanceof HTMLInputElement)) run(editor.keyUp(e.key, now())); });
document.querySelectorAll('[data-command]').forEach((b) => b.addEventListener('click', () => { if (editor) run(editor.command(b.dataset.command, now())); }));
$('recovery-reload').addEventListener('click', () => location.reload());
$('recovery-save').addEventListener('click', () => editor && run(editor.command('save', now())));
attachPartPanel(() => editor, run, now);
$('bpm').addEventListener('change', (e) => editor && run(editor.tempo(Number(e.target.value), now())));
// Enter or Esc hands the keyboard back to the shortcuts.
$('bpm').addEventListener('keydown', (e) => { if (e.key === 'Enter' || e.key === 'Escape') e.target.blur(); });
$('openfile').addEventListener('change', async (e) => {
  const f = e.target.files[0];
  e.target.value = '';
  if (f) run(editor.open(f.name, new Uint8Array(await f.arrayBuffer()), now()));
});
// ---------------------------------------------------------------- frames
let drawRequested = false;
function requestDraw() {
  if (!drawRequested) { drawRequested = true; requestAnimationFrame(frame); }
}
function resize() {
  const dpr = window.devicePixelRatio || 1;
  const w = canvas.clientWidth || innerWidth, h = canvas.clientHeight || innerHeight;
  const bw = Math.max(1, Math.round(w * dpr)), bh = Math.max(1, Math.round(h * dpr));
  if (canvas.width !== bw || canvas.height !== bh) {
    canvas.width = bw; canvas.height = bh;
    scene?.resize(bw, bh);
    run(editor.resize(w, h, now()));
  }
}
function frame() {
  drawRequested = false;
  if (!scene || !editor) return;
  if (scene.deviceLost) { recoverFromDeviceLoss(); return; }
  resize();
  const t = now();
  run(editor.frame(t));
  timelineBar.update();
  try {
    scene.draw(editor);
  } catch (err) {
    showMessage(`Drawing failed: ${err}`, 6000, 'error');
  }
  shown.push(t);
  stats.framesDrawn++;
  while (shown.length && shown[0] < t - 1000) shown.shift();
  if (xyToAck) {
    // The solver is paced to what is shown: one more solution per frame drawn.
    xyToAck = false;
    const interval = shown.length > 1 ? (t - shown[0]) / (shown.length - 1) : 16;
    workers.xy?.postMessage({ type: 'frame', intervalMs: interval });
  }
  if (editor.wantsFrames()) requestDraw();
}
let recovering = false;
/** After a lost GPU device: a fresh <canvas> (one that handed out a webgpu context can never give
 *  a webgl2 one) and a new scene — WebGL2 where the module has it, else a new WebGPU device (the
 *  editor lives in the module, so the module stays); the model and image come back with it. */
async function recoverFromDeviceLoss() {
  if (recovering) return;
  recovering = true;
  run(editor.command('deselect', now())); // the old canvas will never see these pointers' release
  const old = scene;
  scene = null;
  freshCanvas();
  canvas.width = 1; canvas.height = 1;
  try {
    scene = await mm.Scene.create(canvas, pageModule === 'page-gl');
  } catch (err) {
    showMessage(`The graphics device was lost and could not be restored: ${err}`, 10000, 'error');
    return;
  }
  try { old?.free(); } catch (_) { /* already gone */ }
  const image = decodedImage();
  if (image) scene.setImage(image.w, image.h, image.rgba);
  const bg = decodedBackground();
  if (bg) scene.setBackground(bg.w, bg.h, bg.rgba);
  resize();
  showMessage(`The graphics device was reset; drawing continues with ${scene.backend === 'webgl2' ? 'WebGL2' : 'WebGPU'}.`);
  recovering = false;
  requestDraw();
}
// A device can be lost while nothing is being drawn (the model at rest): check now and then too.
setInterval(() => { if (scene && scene.deviceLost) recoverFromDeviceLoss(); }, 500);

// Main-thread responsiveness probe: queueing delay of a message every 4 ms (the Long Tasks API
// misses anything under 50 ms).
const gaps = [];
const probe = new MessageChannel();
let probeSent = 0;
probe.port1.onmessage = () => {
  const t = now();
  gaps.push([t, t - probeSent]);
  while (gaps.length && gaps[0][0] < t - 1000) gaps.shift();
  setTimeout(() => { probeSent = now(); probe.port2.postMessage(0); }, 4);
};
function gapP99() {
  const v = gaps.map((g) => g[1]).sort((a, b) => a - b);
  return v.length ? v[Math.min(v.length - 1, Math.floor(v.length * 0.99))] : 0;
}

// ---------------------------------------------------------------- start
window.addEventListener('error', (e) => { lastError = String(e.message); });
window.addEventListener('unhandledrejection', (e) => { lastError = String(e.reason?.message ?? e.reason); });
window.addEventListener('resize', () => requestDraw());

/** Replaces the canvas element with a fresh one (same attributes, the page's listeners). */
function freshCanvas() {
  const fresh = canvas.cloneNode(false);
  canvas.replaceWith(fresh);
  canvas = fresh;
  attachCanvasListeners();
}

/** Loads and starts one of the page's two modules (dist/pkg/page: WebGPU only, 38 % of the
 *  size; dist/pkg/page-gl: WebGL2 only). The editor lives in it, so it is chosen once, before the
 *  editor exists. */
async function loadPageModule(name) {
  mm = await import(`../dist/pkg/${name}/mm_page.js`);
  pageWasm = await mm.default();
  pageModule = name;
  useMetronomeModule(mm);
}

/** Whether WebGPU gives this page an adapter, asked before any canvas context is taken. */
async function webgpuAdapter() {
  if (!navigator.gpu) return false;
  try { return (await navigator.gpu.requestAdapter()) !== null; } catch (_) { return false; }
}

/** Chooses the page module and creates the scene on `canvas`: WebGPU where the browser gives an
 *  adapter (and `?backend=webgl2` does not ask otherwise), else WebGL2; if the WebGPU renderer
 *  fails to start all the same, a fresh canvas (one that handed out a webgpu context can never
 *  give a webgl2 one) and the WebGL2 module. Resolves to null, or an error when neither draws. */
async function startRenderer() {
  const webgpu = !FORCE_WEBGL && await webgpuAdapter();
  await loadPageModule(webgpu ? 'page' : 'page-gl');
  performance.mark('mm:module'); // startup phases, for the browser benchmark
  if (NO_GRAPHICS) return new Error('graphics disabled for this test');
  try {
    if (FAIL_WEBGPU && webgpu) {
      canvas.getContext('webgpu');
      throw new Error('WebGPU start failed (test)');
    }
    scene = await mm.Scene.create(canvas, !webgpu);
    return null;
  } catch (err) {
    if (!webgpu) return err;
    fellBack = String(err?.message ?? err);
    $('status').textContent = 'WebGPU could not start: loading the WebGL2 renderer…';
    freshCanvas();
  }
  try {
    await loadPageModule('page-gl');
    scene = await mm.Scene.create(canvas, true);
  } catch (err) {
    return err;
  }
  $('status').textContent = 'WebGPU could not start: drawing with WebGL2.';
  return null;
}

async function start() {
  const failed = await startRenderer();
  if (!failed) performance.mark('mm:renderer');
  mm.installPanicHook();
  window.__mmPanic = (m) => crashed('page', m);
  const { saved, legacy } = await openStore();
  editor = new mm.WebEditor(!saved && !legacy && AS_VISITOR);
  attachWork({ editor, run, showMessage, requestDraw, syncToolbar, scene: () => scene, projectsEl: $('projects') });
  const welcome = () => showMessage('Welcome! Draw over the example, or open Examples… for characters that already move.', 8000);
  const gallery = new Gallery($('gallery'), { editor: () => editor, run, now, opened: () => { syncToolbar(); requestDraw(); }, startDrawing: welcome });
  $('examples').addEventListener('click', () => gallery.show());
  $('projects').querySelector('.examples').addEventListener('click', () => { $('projects').querySelector('.close').click(); gallery.show(); });
  metronome = new Metronome((t) => editor.metronomeClock(t), () => run(editor.metronomeStarted(now())));
  timelineBar = new TimelineBar($('timeline'), editor, (json) => run(json), requestDraw);
  buildSheet();
  exportDialog = new ExportDialog({ editor: () => editor, scene: () => scene, canvas: () => canvas, image: decodedImage, requestDraw, download: (name, blob) => download(name, blob, blob.type), createScene: (c) => mm.Scene.create(c, scene?.backend === 'webgl2'), holdPlayback });
  if (TEST) installTestHook();
  performance.mark('mm:editor');
  if (failed) {
    showMessage(`This browser cannot draw the model: ${failed}`, 60000, 'error');
    return;
  }
  workers.start();
  canvas.width = 1;
  resize();
  restoreAtStart(saved, legacy);
  if (!saved && !legacy && AS_VISITOR && !location.hash) {
    // The start screen: the gallery, until it is dismissed once or there is work of one's own.
    if (gallerySeen()) welcome(); else gallery.show({ firstVisit: true });
  }
  syncToolbar();
  run(editor.wake(now())); // builds the model ahead of time
  probeSent = now(); probe.port2.postMessage(0);
  if (PANIC === 'xy' || PANIC === 'z') setTimeout(() => workers[PANIC].postMessage({ type: 'panic' }), 50);
  if (fellBack) showMessage(`WebGPU could not start (${fellBack}): drawing with WebGL2.`, 10000);
  requestDraw();
}

function installTestHook() {
  const st = () => JSON.parse(editor.testStateJson());
  const clientFromCanvas = (x, y) => { const r = canvas.getBoundingClientRect(); const [sx, sy] = editor.screenFromCanvas(x, y); return { x: r.left + sx, y: r.top + sy }; };
  const canvasFromClient = (x, y) => { const r = canvas.getBoundingClientRect(); const [cx, cy] = editor.canvasFromScreen(x - r.left, y - r.top); return { x: cx, y: cy }; };
  Object.defineProperty(window, '__mm', {
    value: Object.freeze({
      get mode() { return editor.mode; },
      get parts() { return st().parts; },
      get pins() { return st().pins; },
      get selectedPins() { const s = st(); return s.mode === 'animate' ? s.selectedPins : []; },
      get selectedParts() { return st().selectedParts; },
      get motion() { const m = st().motion; return { ...m, cycleMs: m.cycleMs ?? NaN, master: m.master ?? -1 }; },
      get metronome() { const t = JSON.parse(editor.toolbarJson()); return { on: t.metronome, bpm: t.bpm, clicks: metronome.clicks.map((c) => ({ ...c })), audio: metronome.ctx?.state ?? null }; },
      surfacePointNow: (part, side, x, y) => editor.surfacePointNow(part, side, x, y) ?? null,
      get pulls() { return st().pulls; },
      /** Where each pin is shown (client px): on the turned model when the view is turned. */
      get pinsShown() { return st().pinsShown.map(([x, y]) => clientFromCanvas(x, y)); },
      get turn() { const s = st(); return { yaw: s.yaw, pitch: s.pitch }; },
      // Canvas px are called "sketch" px here for the tests written before the rename.
      clientFromSketch: clientFromCanvas, sketchFromClient: canvasFromClient, clientFromCanvas, canvasFromClient,
      get vertexCount() { return st().vertexCount; },
      get generation() { return st().generation; },
      get settled() { return st().settled; },
      /** Settled, and the model shown is from the newest build asked for (not one before a rebuild). */
      get settledNewest() { const s = st(); return s.settled && s.modelGeneration === s.generation; },
      get viewAnimating() { return st().viewAnimating; },
      get frameStats() {
        return { solverMsMedian: stats.xyMs, solverFps: stats.xyFps, zFps: stats.zFps, zStalenessMs: stats.zStaleness, maxViolationPx: stats.maxViolation, mainGapP99Ms: gapP99(), framesShown: shown.length };
      },
      /** Totals since the page opened: frames drawn, and results from each solver worker. */
      get activity() { return { framesDrawn: stats.framesDrawn, xyResults: stats.xyResults, zResults: stats.zResults }; },
      /** wasm memory of the page and of each solver worker (bytes; a module's memory only grows). */
      get wasmBytes() { return { page: pageWasm?.memory.buffer.byteLength ?? 0, xy: stats.xyWasmBytes, z: stats.zWasmBytes }; },
      get backend() { return scene ? scene.backend : null; },
      /** Which page module was loaded: 'page' (WebGPU only) or 'page-gl' (WebGL2 only). */
      get pageModule() { return pageModule; },
      get lastError() { return lastError ?? st().lastError; },
      get canUndo() { return st().canUndo; },
      get undoDepth() { return st().undoDepth; },
      sketchJson: () => editor.documentJson(),
      get lastExport() { return exportDialog.lastExport ?? null; },
      projectJson: () => new TextDecoder().decode(editor.projectBytes()),
      shareUrl: () => { const f = editor.shareFragment(); return f ? linkUrl(f) : null; },
      get viewer() { return editor.viewer; },
      get title() { return editor.projectTitle(); },
      get hasImage() { return decodedImage() !== null; },
      get hasBackground() { return decodedBackground() !== null; },
      toolbar: () => JSON.parse(editor.toolbarJson()),
      /** Resolves when every autosave so far is stored. */
      stored: whenStored,
      storedProjects,
      loseDevice: () => { scene?.loseDevice(); requestDraw(); },
    }),
  });
}

start().catch((err) => showMessage(`The app could not start: ${err?.message ?? err}`, 60000, 'error')).finally(offline);

// Offline: the service worker (sw.js, written by scripts/build-web.sh) keeps the app in a cache,
// registered once the page runs so it never delays the first stroke; tests opt in with `?sw`.
function offline() {
  if (!('serviceWorker' in navigator) || (TEST && !params.has('sw'))) return;
  const hadOne = !!navigator.serviceWorker.controller;
  navigator.serviceWorker.addEventListener('controllerchange', () => { if (hadOne) showMessage('A new version of Monster Mash is ready: reload the page to use it.', 15000); });
  navigator.serviceWorker.register('sw.js').catch(() => { /* no sw.js (not built): online only */ });
}
