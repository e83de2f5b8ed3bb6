// The page: input, modes, document and history, workers, frame composition. Geometry, solving
// and drawing live in wasm (the core and the wgpu renderer); this file translates events. The
// file format, 2D outline geometry, view matrices and overlay are pure modules beside it.
import init, { Scene, Timeline, installPanicHook } from '../dist/pkg/monster_mash.js';
import { KEYS, shortcutSheet } from './keys.js';
import { exampleSketch } from './example.js';
import { Motion } from './motion.js';
import { Metronome } from './metronome.js';
import { TimelineBar } from './timeline-bar.js';
import { sketchJson, parseSketch } from './sketch-file.js';
import { pointInPolygon, strokeLength, reorderLayers, computeStretches } from './geometry2d.js';
import { clipFromSketch2d, matrices } from './view.js';
import { overlayVertices } from './overlay.js';

const params = new URLSearchParams(location.search);
const TEST = params.has('test');
const FORCE_WEBGL = params.get('backend') === 'webgl2';
const PANIC = params.get('panic');
const STORAGE_KEY = 'monster-mash/sketch-v1';
const AREA = { w: 1000, h: 800 };

let canvas = document.getElementById('view');
const $ = (id) => document.getElementById(id);

// ---------------------------------------------------------------- state
const state = {
  mode: 'draw',
  doc: { parts: [], pins: [] },  // parts back to front: {name, points, inflation, pressures?}; pins: {name, at, to, side, motion?}
  selected: new Set(),           // part indices (draw) or pin indices (animate)
  behind: false,
  backPins: false,
  rotateTool: false,
  view: { scale: 1, ox: 0, oy: 0, yaw: 0, pitch: 0 },
  stroke: null,                  // {points, pressures, pointerType, behind}
  redraw: null,                  // index of the part being redrawn, or null
  built: null,                   // {generation, sketchJson, mesh}
  generation: 0,
  xy: null, z: null, dirtyPositions: false,
  bindings: [],                  // per pin: {face, verts, corners, point} on the current model
  drags: new Map(),              // pointerId → {pin, temporary}
  pulls: [],                     // inflate-mode temporary pins
  lastError: null,
  stats: { xyFps: 0, zFps: 0, xyMs: 0, maxViolation: 0, zStaleness: 0 },
  image: false,                  // an image to trace over is loaded
  band: null,                    // rubber-band pin selection {id, from, to, add}
  lastTap: null,                 // {t, x, y} of the last tap in draw mode (double-tap duplicates)
};
const history = { undo: [], redo: [] };
let scene = null;
let motion = null; // the pin-motion driver (web/motion.js), once wasm is loaded
let metronome = null;
let timelineBar = null;

// ---------------------------------------------------------------- messages
let messageTimer = 0;
function showMessage(text, ms = 6000) {
  const el = $('message');
  el.textContent = text;
  el.hidden = false;
  clearTimeout(messageTimer);
  messageTimer = setTimeout(() => { el.hidden = true; }, ms);
}
function fail(text) {
  state.lastError = text;
  showMessage(text);
}
function setStatus(text) { $('status').textContent = text; }

// ---------------------------------------------------------------- document & history
function snapshot() { return JSON.stringify(state.doc); }
let autosaveFailed = false;
function autosave() {
  try {
    localStorage.setItem(STORAGE_KEY, sketchJson(state.doc, AREA));
    autosaveFailed = false;
  } catch (err) {
    // Storage full or denied: say so once, so the user saves to a file before losing anything.
    if (!autosaveFailed) showMessage(`Autosave failed (${err?.name ?? 'storage unavailable'}): save your work with Ctrl+S.`, 10000);
    autosaveFailed = true;
  }
}
/** Keeps the undo stack to 500 steps and about 64 MB of snapshots (long takes make big
 *  documents), dropping the oldest. */
function trimHistory() {
  let chars = history.undo.reduce((n, s) => n + s.length, 0);
  while (history.undo.length > 500 || (history.undo.length > 1 && chars > 32e6)) chars -= history.undo.shift().length;
}
/** Ends one pin drag. Kept: a take is stored, a whole-trajectory drag baked in, and the drag
 *  becomes one undo step (none if the press changed nothing). Not kept: the take is dropped,
 *  the pins go back to where the drag started, and there is nothing to undo. */
function finishDrag(d, keep) {
  if (keep) {
    if (d.recording) {
      const err = motion.end(state.doc.pins);
      if (err) showMessage(`Nothing recorded: ${err}.`, 4000);
    } else if (motion.shift.size) {
      motion.commitShift(state.doc.pins);
    }
    if (snapshot() !== d.before) {
      history.undo.push(d.before);
      trimHistory();
      history.redo.length = 0;
    }
  } else {
    if (d.recording) {
      motion.cancel();
    }
    motion.shift.clear();
    state.doc.pins.forEach((p, i) => { if (d.from[i]) p.to = [...d.from[i]]; });
  }
  d.recording = false;
  syncMotionButtons();
}
/** Ends every pin drag in progress — for anything that changes the document or the mode
 *  mid-drag, so a drag never goes on moving pins an edit may have renumbered. */
function finishDrags(keep, onlyTakes = false) {
  for (const [id, d] of state.drags) {
    if (onlyTakes && !d.recording) continue;
    finishDrag(d, keep);
    state.drags.delete(id);
  }
}
/** Applies an edit as one undoable step. `appendsPins`: the edit only adds pins (a finger
 *  placing one while others drag), so other drags go on; a take still ends, as the timeline is
 *  rebuilt. */
function edit(fn, { appendsPins = false } = {}) {
  // An edit in the middle of a take ends the take first (kept), so nothing is lost and the
  // drag does not go on moving pins the edit may have renumbered.
  if (state.drags.size) finishDrags(true, appendsPins);
  history.undo.push(snapshot());
  trimHistory();
  history.redo.length = 0;
  fn(state.doc);
  afterEdit();
}
function afterEdit() {
  stretchCache.clear();
  const bad = motion?.load(state.doc.pins);
  if (bad) fail(`The recorded motions could not be used: ${bad}`);
  state.selected = new Set([...state.selected].filter((i) => i < (state.mode === 'animate' ? state.doc.pins.length : state.doc.parts.length)));
  autosave();
  if (state.mode !== 'draw') rebuildIfNeeded();
  else prebuildSoon();
  requestDraw();
}
/** While drawing, the workers build the model shortly after the last edit (off the main
 *  thread), so Inflate and Animate open at once on it. */
let prebuildTimer = 0;
function prebuildSoon() {
  clearTimeout(prebuildTimer);
  prebuildTimer = setTimeout(() => { if (state.mode === 'draw' && xyWorker) rebuildIfNeeded(); }, 250);
}
function undo() {
  if (!history.undo.length) return;
  // Undo in the middle of a take discards the take (that is what is being undone).
  if (state.drags.size) finishDrags(false);
  history.redo.push(snapshot());
  state.doc = JSON.parse(history.undo.pop());
  afterEdit();
}
function redo() {
  if (!history.redo.length) return;
  if (state.drags.size) finishDrags(true);
  history.undo.push(snapshot());
  state.doc = JSON.parse(history.redo.pop());
  afterEdit();
}
function uniqueName(base) {
  const names = new Set(state.doc.parts.map((p) => p.name));
  let i = state.doc.parts.length;
  while (names.has(`${base}-${i}`)) i++;
  return `${base}-${i}`;
}
/** Why the pins' recorded motions cannot be used, or null: the core checks them on a scratch
 *  timeline (for parseSketch). */
function checkMotions(pins) {
  const check = new Motion(new Timeline());
  const bad = check.load(pins);
  check.tl.free();
  return bad;
}

// ---------------------------------------------------------------- view transforms
function cssSize() { return { w: canvas.clientWidth || innerWidth, h: canvas.clientHeight || innerHeight }; }
function fitView() {
  const { w, h } = cssSize();
  const top = 56;
  const s = Math.min((w - 24) / AREA.w, (h - top - 16) / AREA.h);
  state.view.scale = s;
  state.view.ox = (w - AREA.w * s) / 2;
  state.view.oy = top + (h - top - 16 - AREA.h * s) / 2;
  requestDraw();
}
function clientFromSketch(x, y) {
  const r = canvas.getBoundingClientRect();
  return { x: r.left + state.view.ox + x * state.view.scale, y: r.top + state.view.oy + y * state.view.scale };
}
function sketchFromClient(cx, cy) {
  const r = canvas.getBoundingClientRect();
  return { x: (cx - r.left - state.view.ox) / state.view.scale, y: (cy - r.top - state.view.oy) / state.view.scale };
}
function modelCentre() {
  const b = state.built?.mesh?.positions;
  if (!b) return [AREA.w / 2, AREA.h / 2];
  let x = 0, y = 0; const n = b.length / 3;
  for (let i = 0; i < n; i++) { x += b[3 * i]; y += b[3 * i + 1]; }
  return [x / n, y / n];
}
/** The view's matrices for this frame (view.js). */
function currentMatrices() { return matrices(state.view, cssSize(), modelCentre()); }

// ---------------------------------------------------------------- workers
let xyWorker = null, zWorker = null;
function startWorkers() {
  xyWorker?.terminate(); zWorker?.terminate();
  xyWorker = new Worker(new URL('./worker-xy.js', import.meta.url), { type: 'module' });
  zWorker = new Worker(new URL('./worker-z.js', import.meta.url), { type: 'module' });
  const channel = new MessageChannel();
  xyWorker.postMessage({ type: 'port', port: channel.port1 }, [channel.port1]);
  zWorker.postMessage({ type: 'port', port: channel.port2 }, [channel.port2]);
  for (const [name, w] of [['xy', xyWorker], ['z', zWorker]]) {
    w.onmessage = (e) => onWorkerMessage(name, e.data);
    w.onerror = (e) => workerCrashed(name, e.message || 'the worker failed to load');
    w.onmessageerror = () => workerCrashed(name, 'a message could not be read');
  }
  state.built = null;
}
function workerCrashed(name, message) {
  state.lastError = `${name} worker: ${message}`;
  $('recovery-text').textContent = `The ${name === 'xy' ? 'pose' : 'depth'} solver stopped: ${message}`;
  $('recovery').hidden = false;
  autosave();
}
function onWorkerMessage(name, m) {
  if (m.type === 'panic') return workerCrashed(name, m.message);
  if (m.type === 'error') {
    if (m.generation !== undefined && m.generation !== state.generation) return;
    setStatus('');
    // A build ahead of time while drawing says nothing until the user asks for the model.
    if (state.mode === 'draw') { state.buildNotice = { error: `Could not build the model: ${m.message}` }; return; }
    fail(`Could not build the model: ${m.message}`);
    return;
  }
  if (m.generation !== state.generation) return;
  if (m.type === 'built') {
    state.built = { generation: m.generation, mesh: m.mesh };
    state.xy = null; state.z = null;
    scene.setModel(m.mesh.positions, m.mesh.indices, m.mesh.facePart);
    state.bindings = [];
    if (m.mesh.warnings.length) {
      if (state.mode === 'draw') state.buildNotice = { warning: m.mesh.warnings.join('\n') };
      else showMessage(m.mesh.warnings.join('\n'));
    }
    setStatus(`${m.mesh.positions.length / 3} vertices`);
  } else if (m.type === 'xy') {
    state.xy = m.xy;
    state.stats.xyFps = m.stats.fps;
    state.stats.xyMs = m.stats.msMedian;
    state.dirtyPositions = true;
  } else if (m.type === 'z') {
    state.z = m.z;
    state.stats.zFps = m.stats.fps;
    state.stats.maxViolation = m.report.maxViolation ?? 0;
    // Worker clocks have their own origins: compare absolute times.
    state.stats.zStaleness = performance.timeOrigin + performance.now() - m.xyTime;
    state.dirtyPositions = true;
    if (!state.bindings.length && state.doc.pins.length) bindPins();
  }
  requestDraw();
}
let builtJson = null;
function rebuildIfNeeded() {
  const json = sketchJson({ parts: state.doc.parts, pins: [] }, AREA);
  if (json === builtJson) { sendPins(); return; }
  builtJson = json;
  state.generation++;
  state.bindings = [];
  state.buildNotice = null;
  if (!state.doc.parts.length) { scene.clearModel(); state.built = null; return; }
  if (state.mode !== 'draw') setStatus('Inflating…');
  xyWorker.postMessage({ type: 'build', generation: state.generation, sketch: json });
  zWorker.postMessage({ type: 'build', generation: state.generation, sketch: json });
}

// ---------------------------------------------------------------- pins
function currentPositions() { return scene.positions(); }
/** Binds every pin to the surface under its `at` point on the current (settled) model. */
function bindPins() {
  const bindings = state.doc.pins.map((p) => bindAt(p.at, p.side === 'back'));
  const lost = bindings.filter((b) => !b).length;
  if (lost) {
    // Their part is gone: the pins go with it (undoing the deletion brings both back).
    state.doc.pins = state.doc.pins.filter((_, i) => bindings[i]);
    motion.load(state.doc.pins); // their motions go too; the rest keep their pins' indices
    state.selected.clear();
    autosave();
    showMessage(`${lost} pin${lost > 1 ? 's were' : ' was'} removed with ${lost > 1 ? 'their parts' : 'its part'}.`, 4000);
  }
  state.bindings = bindings.filter((b) => b);
  sendPins();
}
function bindAt(at, back) {
  const hit = scene.pick(at[0], at[1], back);
  if (!hit) return null;
  const face = hit[0];
  const verts = Array.from(scene.faceVertices(face));
  const pos = currentPositions();
  const corners = verts.map((v) => [pos[3 * v], pos[3 * v + 1]]);
  return { face, verts, corners, point: [...at] };
}
function sendPins() {
  if (!xyWorker || !state.built) return;
  const flat = [];
  const add = (b, to) => { if (!b) return; b.verts.forEach((v, k) => flat.push(v, b.corners[k][0] + to[0] - b.point[0], b.corners[k][1] + to[1] - b.point[1])); };
  if (state.mode === 'animate') state.doc.pins.forEach((p, i) => add(state.bindings[i], p.to));
  if (state.mode === 'inflate') state.pulls.forEach((p) => add(p.binding, p.to));
  xyWorker.postMessage({ type: 'pins', generation: state.generation, pins: flat });
}
function pinUnder(sx, sy) {
  let best = -1, bestD = 20 / state.view.scale;
  state.doc.pins.forEach((p, i) => { const d = Math.hypot(p.to[0] - sx, p.to[1] - sy); if (d < bestD) { bestD = d; best = i; } });
  return best;
}

// ---------------------------------------------------------------- modes
function setMode(mode) {
  if (state.mode === mode) return;
  if (state.drags.size) { finishDrags(true); autosave(); }
  state.mode = mode;
  state.selected.clear();
  state.pulls = [];
  state.stroke = null;
  state.band = null;
  if (motion) { motion.last = null; if (mode !== 'animate') motion.armed = false; syncMotionButtons(); }
  $('motion-tools').hidden = mode !== 'animate';
  document.querySelectorAll('[data-mode]').forEach((b) => b.classList.toggle('active', b.dataset.mode === mode));
  const target = mode === 'inflate' ? { yaw: (30 * Math.PI) / 180, pitch: (15 * Math.PI) / 180 } : { yaw: 0, pitch: 0 };
  animateView(target);
  if (mode !== 'draw') {
    if (!state.doc.parts.length) { fail('Draw something first: the canvas is empty.'); state.mode = 'draw'; return setModeButtons(); }
    clearTimeout(prebuildTimer);
    rebuildIfNeeded();
    if (state.built?.generation !== state.generation) setStatus('Inflating…');
    sendPins();
    // What a build ahead of time found is told now that the model is asked for.
    const notice = state.buildNotice;
    state.buildNotice = null;
    if (notice?.error) fail(notice.error);
    else if (notice?.warning) showMessage(notice.warning);
  }
  requestDraw();
}
function setModeButtons() { document.querySelectorAll('[data-mode]').forEach((b) => b.classList.toggle('active', b.dataset.mode === state.mode)); }
let viewAnimation = 0;
function animateView(target) {
  const from = { yaw: state.view.yaw, pitch: state.view.pitch };
  const t0 = performance.now();
  const id = ++viewAnimation;
  state.viewAnimating = true;
  const step = () => {
    if (id !== viewAnimation) return;
    const t = Math.min(1, (performance.now() - t0) / 500);
    state.view.yaw = from.yaw + (target.yaw - from.yaw) * t;
    state.view.pitch = from.pitch + (target.pitch - from.pitch) * t;
    requestDraw();
    if (t < 1) requestAnimationFrame(step); else state.viewAnimating = false;
  };
  step();
}

// ---------------------------------------------------------------- pointer input
const pens = new Set();
function partsUnder(x, y) {
  const out = [];
  state.doc.parts.forEach((p, i) => { if (p.points.length > 2 && pointInPolygon(x, y, p.points)) out.push(i); });
  return out;
}
let panning = null;
const touches = new Map();
let twoFinger = null;
function centroid() {
  let x = 0, y = 0;
  for (const t of touches.values()) { x += t.x; y += t.y; }
  return { x: x / touches.size, y: y / touches.size };
}
function attachCanvasListeners() {
canvas.addEventListener('contextmenu', (e) => e.preventDefault());
canvas.addEventListener('pointerdown', (e) => {
  if (e.pointerType === 'pen') pens.add(e.pointerId);
  if (e.pointerType === 'touch' && pens.size) return; // palm rejection while a pen is in use
  canvas.setPointerCapture(e.pointerId);
  const s = sketchFromClient(e.clientX, e.clientY);
  if (e.pointerType === 'touch') touches.set(e.pointerId, { x: e.clientX, y: e.clientY });
  if (state.mode === 'inflate' && e.pointerType === 'touch' && touches.size === 2) {
    // Two fingers turn the view: drop the pull the first finger started.
    state.pulls = state.pulls.filter((p) => !touches.has(p.id));
    sendPins();
    twoFinger = { view: { ...state.view }, start: centroid() };
    return;
  }
  if (e.button === 1 || state.rotateTool || (e.button === 0 && e.getModifierState('Space'))) {
    panning = { id: e.pointerId, x: e.clientX, y: e.clientY, rotate: state.mode !== 'draw' && !e.shiftKey, view: { ...state.view } };
    return;
  }
  if (state.mode === 'draw') {
    const behind = state.behind || e.altKey || e.button === 2;
    state.stroke = { id: e.pointerId, points: [[s.x, s.y]], pressures: [e.pressure || 0.5], pointerType: e.pointerType, behind, t0: performance.now(), shift: e.shiftKey, ctrl: e.ctrlKey || e.metaKey, farthest: e.button === 2 };
  } else if (state.mode === 'animate') {
    let i = pinUnder(s.x, s.y);
    if (i < 0) {
      const back = state.backPins || e.altKey || e.button === 2;
      const b = bindAt([s.x, s.y], back);
      if (!b) {
        // Off the model: a rubber band selects the pins inside it (Shift adds).
        if (!e.shiftKey) state.selected.clear();
        state.band = { id: e.pointerId, from: [s.x, s.y], to: [s.x, s.y], add: e.shiftKey };
        requestDraw();
        return;
      }
      edit((d) => {
        const names = new Set(d.pins.map((p) => p.name));
        let k = d.pins.length;
        while (names.has(`pin-${k}`)) k++;
        d.pins.push({ name: `pin-${k}`, at: [s.x, s.y], to: [s.x, s.y], side: back ? 'back' : 'front' });
      }, { appendsPins: true });
      i = state.doc.pins.length - 1;
      state.bindings[i] = b;
    }
    // The state before the drag, for undo; dropped again if the press changed nothing.
    const before = snapshot();
    if (!e.shiftKey && !state.selected.has(i)) state.selected.clear();
    state.selected.add(i);
    state.drags.set(e.pointerId, { pin: i, start: [s.x, s.y], from: state.doc.pins.map((p) => [...p.to]), record: motion.armed && state.drags.size === 0, before });
    sendPins();
  } else if (state.mode === 'inflate') {
    const b = bindInView(s.x, s.y, e.button === 2);
    if (b) { state.pulls.push({ id: e.pointerId, binding: b, to: [...b.point], start: [s.x, s.y] }); sendPins(); }
  }
  requestDraw();
});
/** Binds to the surface the user sees under a point of the turned view (inflate pulls): the
 *  pick runs on the rotated model, so a part's depth decides what is hit, and the bound point
 *  is the model-space point of that surface. */
function bindInView(x, y, back) {
  const { rot } = currentMatrices();
  const hit = scene.pickInView(x, y, back, new Float32Array(rot));
  if (!hit) return null;
  const face = hit[0];
  const verts = Array.from(scene.faceVertices(face));
  const pos = currentPositions();
  const corners = verts.map((v) => [pos[3 * v], pos[3 * v + 1]]);
  const point = [0, 1].map((c) => corners.reduce((sum, q, k) => sum + hit[1 + k] * q[c], 0));
  return { face, verts, corners, point };
}
canvas.addEventListener('pointermove', (e) => {
  if (touches.has(e.pointerId)) touches.set(e.pointerId, { x: e.clientX, y: e.clientY });
  if (twoFinger && touches.has(e.pointerId)) {
    const c = centroid();
    state.view.yaw = twoFinger.view.yaw + ((c.x - twoFinger.start.x) * 0.5 * Math.PI) / 180;
    state.view.pitch = twoFinger.view.pitch - ((c.y - twoFinger.start.y) * 0.5 * Math.PI) / 180;
    return requestDraw();
  }
  if (panning && panning.id === e.pointerId) {
    const dx = e.clientX - panning.x, dy = e.clientY - panning.y;
    if (panning.rotate) {
      state.view.yaw = panning.view.yaw + (dx * 0.5 * Math.PI) / 180;
      state.view.pitch = panning.view.pitch - (dy * 0.5 * Math.PI) / 180;
    } else {
      state.view.ox = panning.view.ox + dx; state.view.oy = panning.view.oy + dy;
    }
    return requestDraw();
  }
  const events = e.getCoalescedEvents ? e.getCoalescedEvents() : [e];
  if (state.stroke && state.stroke.id === e.pointerId) {
    for (const c of events.length ? events : [e]) {
      const s = sketchFromClient(c.clientX, c.clientY);
      const last = state.stroke.points[state.stroke.points.length - 1];
      if (Math.hypot(s.x - last[0], s.y - last[1]) >= 0.75) { state.stroke.points.push([s.x, s.y]); state.stroke.pressures.push(c.pressure || 0.5); }
    }
    return requestDraw();
  }
  if (state.band && state.band.id === e.pointerId) {
    const s = sketchFromClient(e.clientX, e.clientY);
    state.band.to = [s.x, s.y];
    return requestDraw();
  }
  const d = state.drags.get(e.pointerId);
  if (d) {
    const s = sketchFromClient(e.clientX, e.clientY);
    const delta = [s.x - d.start[0], s.y - d.start[1]];
    const moving = (state.drags.size > 1 ? [d.pin] : [...state.selected]).filter((i) => state.doc.pins[i]);
    if (d.record && !d.recording && Math.hypot(delta[0], delta[1]) > 0) {
      // Armed (E): the first move starts recording the pins being dragged.
      try { motion.begin(moving, state.doc.pins, metronome.freeBeatOffsetMs()); d.recording = true; } catch (err) { d.record = false; fail(`Could not record: ${err}`); }
      syncMotionButtons();
    }
    for (const i of moving) {
      // An animated pin dragged without recording takes its whole trajectory along.
      if (state.doc.pins[i].motion && !d.recording) motion.shift.set(i, delta);
      else state.doc.pins[i].to = [d.from[i][0] + delta[0], d.from[i][1] + delta[1]];
    }
    sendPins();
    return requestDraw();
  }
  const pull = state.pulls.find((p) => p.id === e.pointerId);
  if (pull) {
    const s = sketchFromClient(e.clientX, e.clientY);
    const { rot } = currentMatrices();
    const dx = s.x - pull.start[0], dy = s.y - pull.start[1];
    pull.to = [pull.binding.point[0] + rot[0] * dx + rot[1] * dy, pull.binding.point[1] + rot[4] * dx + rot[5] * dy];
    sendPins();
  }
});
function endPointer(e, cancelled) {
  pens.delete(e.pointerId);
  touches.delete(e.pointerId);
  if (twoFinger) { if (touches.size < 2) twoFinger = null; return; }
  if (panning && panning.id === e.pointerId) { panning = null; return; }
  if (state.stroke && state.stroke.id === e.pointerId) {
    const s = state.stroke;
    state.stroke = null;
    if (!cancelled) finishStroke(s, e);
    return requestDraw();
  }
  if (state.band && state.band.id === e.pointerId) {
    const { from, to, add } = state.band;
    state.band = null;
    const [x0, x1] = [Math.min(from[0], to[0]), Math.max(from[0], to[0])];
    const [y0, y1] = [Math.min(from[1], to[1]), Math.max(from[1], to[1])];
    if (!add) state.selected.clear();
    state.doc.pins.forEach((p, i) => { if (p.to[0] >= x0 && p.to[0] <= x1 && p.to[1] >= y0 && p.to[1] <= y1) state.selected.add(i); });
    return requestDraw();
  }
  const drag = state.drags.get(e.pointerId);
  if (drag) {
    state.drags.delete(e.pointerId);
    // A cancelled pointer (the system took it: a palm, a gesture) drops the drag; a release
    // keeps it.
    if (cancelled && drag.recording) showMessage('The recording was interrupted and discarded.', 4000);
    finishDrag(drag, !cancelled);
    afterEdit();
  }
  const k = state.pulls.findIndex((p) => p.id === e.pointerId);
  if (k >= 0) { state.pulls.splice(k, 1); sendPins(); }
}
canvas.addEventListener('pointerup', (e) => endPointer(e, false));
canvas.addEventListener('pointercancel', (e) => endPointer(e, true));
canvas.addEventListener('wheel', (e) => {
  e.preventDefault();
  const f = Math.exp(-e.deltaY * 0.0015);
  const r = canvas.getBoundingClientRect();
  const cx = e.clientX - r.left, cy = e.clientY - r.top;
  state.view.ox = cx - (cx - state.view.ox) * f; state.view.oy = cy - (cy - state.view.oy) * f; state.view.scale *= f;
  requestDraw();
}, { passive: false });
}
attachCanvasListeners();

function finishStroke(s, e) {
  const length = strokeLength(s.points);
  if (length < 8 || s.points.length < 4) {
    // A tap is a click: select the front-most (or back-most) part under it.
    const p = s.points[0];
    const now = performance.now();
    const prev = state.lastTap;
    state.lastTap = { t: now, x: p[0], y: p[1] };
    if (s.ctrl || (prev && now - prev.t < 400 && Math.hypot(p[0] - prev.x, p[1] - prev.y) < 8 / state.view.scale && !s.shift)) {
      state.lastTap = null;
      duplicateAt(p, s.farthest || s.behind);
      return;
    }
    const under = partsUnder(p[0], p[1]);
    const hit = under.length ? (s.farthest || s.behind ? under[0] : under[under.length - 1]) : -1;
    if (!s.shift) state.selected.clear();
    if (hit >= 0) { if (state.selected.has(hit) && s.shift) state.selected.delete(hit); else state.selected.add(hit); }
    return;
  }
  const points = s.points.map(([x, y]) => [Math.round(x * 100) / 100, Math.round(y * 100) / 100]);
  const pressures = s.pointerType === 'pen' ? s.pressures.map((p) => Math.round(p * 1000) / 1000) : undefined;
  if (state.redraw !== null && state.doc.parts[state.redraw]) {
    // Redraw: the selected part gets the new outline and keeps its place in depth.
    const i = state.redraw;
    edit((d) => { d.parts[i] = { ...d.parts[i], points, pressures }; });
    setRedraw(null);
    return;
  }
  edit((d) => {
    const part = { name: uniqueName('part'), points, inflation: 1, ...(pressures ? { pressures } : {}) };
    if (s.behind) {
      // Behind the back-most existing part the stroke touched.
      const touched = new Set();
      for (const [x, y] of points) for (const i of partsUnder(x, y)) touched.add(i);
      const at = touched.size ? Math.min(...touched) : d.parts.length;
      d.parts.splice(at, 0, part);
    } else {
      d.parts.push(part);
    }
  });
}

/** Double-click (or Ctrl+click) on a part: a copy of the front-most part under the point goes
 *  behind everything (for the far one of a symmetric pair); with the right button (or drawing
 *  behind) a copy of the back-most goes in front. If an identical copy exists it is removed
 *  instead, so a second double-click undoes the first (reference §1.2). */
function duplicateAt(p, toFront) {
  const under = partsUnder(p[0], p[1]);
  if (!under.length) return;
  const src = toFront ? under[0] : under[under.length - 1];
  const same = (a, b) => a.points.length === b.points.length && a.points.every((q, k) => q[0] === b.points[k][0] && q[1] === b.points[k][1]);
  const twin = state.doc.parts.findIndex((q, k) => k !== src && same(q, state.doc.parts[src]));
  state.selected.clear();
  if (twin >= 0) {
    const name = state.doc.parts[twin].name;
    edit((d) => { d.parts.splice(twin, 1); });
    showMessage(`Removed "${name}", the copy of "${state.doc.parts[src > twin ? src - 1 : src].name}".`, 3000);
    return;
  }
  edit((d) => {
    const copy = { ...d.parts[src], name: uniqueName(d.parts[src].name) };
    if (toFront) d.parts.push(copy); else d.parts.unshift(copy);
    state.selected.add(toFront ? d.parts.length - 1 : 0);
  });
}

function setRedraw(i) {
  state.redraw = i;
  setStatus(i === null ? '' : `Redraw "${state.doc.parts[i].name}": draw its whole outline again (Esc cancels)`);
}

// ---------------------------------------------------------------- commands
const commands = {
  redraw: () => {
    if (state.mode !== 'draw') setMode('draw');
    if (state.selected.size !== 1) { showMessage('Select one part to redraw it.', 3000); return; }
    setRedraw([...state.selected][0]);
  },
  draw: () => setMode('draw'),
  inflate: () => setMode('inflate'),
  animate: () => setMode('animate'),
  undo, redo,
  delete: () => {
    if (state.mode === 'animate') {
      const keep = (p, i) => !state.selected.has(i);
      if (!state.selected.size) return;
      const ids = [...state.selected];
      if (ids.some((i) => state.doc.pins[i]?.motion)) {
        // As the reference: selected pins with motion lose the motion first, the pins stay.
        edit((d) => motion.remove(ids, d.pins));
        return;
      }
      // The bindings go with their pins inside the edit, so the solver never gets a frame of
      // pins bound to the wrong vertices.
      edit((d) => { d.pins = d.pins.filter(keep); state.bindings = state.bindings.filter(keep); });
      state.selected.clear();
      sendPins();
    } else if (state.selected.size) {
      edit((d) => { d.parts = d.parts.filter((p, i) => !state.selected.has(i)); });
      state.selected.clear();
    } else if (state.doc.parts.length) {
      edit((d) => { d.parts.pop(); });
    }
  },
  selectAll: () => {
    const n = state.mode === 'animate' ? state.doc.pins.length : state.doc.parts.length;
    state.selected = new Set([...Array(n).keys()]); requestDraw();
  },
  deselect: () => { state.selected.clear(); state.stroke = null; if (state.redraw !== null) setRedraw(null); requestDraw(); },
  duplicate: () => {
    if (state.mode !== 'draw' || !state.selected.size) return;
    edit((d) => { const copies = [...state.selected].sort((a, b) => a - b).map((i) => ({ ...d.parts[i], name: uniqueName(d.parts[i].name) })); d.parts.unshift(...copies); });
    state.selected.clear();
  },
  // In animate mode the same keys shift motions by an eighth of a loop and rewind.
  layerUp: () => (state.mode === 'animate' ? motionEdit((ids, pins) => motion.offsetFraction(ids, pins, 1 / 8)) : moveLayers(1)),
  layerDown: () => (state.mode === 'animate' ? motionEdit((ids, pins) => motion.offsetFraction(ids, pins, -1 / 8)) : moveLayers(-1)),
  layerFront: () => (state.mode === 'animate' ? rewind() : moveLayers(Infinity)),
  layerBack: () => moveLayers(-Infinity),
  behind: () => { state.behind = !state.behind; $('behind').setAttribute('aria-pressed', state.behind); },
  backPins: () => { state.backPins = !state.backPins; $('backpin').setAttribute('aria-pressed', state.backPins); },
  rotate: () => { state.rotateTool = !state.rotateTool; $('rotate').setAttribute('aria-pressed', state.rotateTool); },
  resetPose: () => {
    if (!state.doc.pins.length) { xyWorker?.postMessage({ type: 'reset' }); return; }
    edit((d) => { d.pins.forEach((p) => { p.to = [...p.at]; }); });
    sendPins();
  },
  newProject: () => {
    if (!state.doc.parts.length && !state.doc.pins.length) return;
    setMode('draw');
    edit((d) => { d.parts = []; d.pins = []; });
    state.selected.clear();
    showMessage('Started over. Ctrl+Z brings the previous work back.', 5000);
  },
  fit: () => fitView(),
  resetView: () => { state.view.yaw = 0; state.view.pitch = 0; fitView(); },
  open: () => $('openfile').click(),
  save: () => download('sketch.json', sketchJson(state.doc, AREA), 'application/json'),
  image: () => $('imagefile').click(),
  help: () => { const el = $('sheet'); el.hidden = !el.hidden; },
  record: () => {
    if (state.mode !== 'animate') { showMessage('Recording is in Animate mode (3).', 3000); return; }
    motion.armed = !motion.armed;
    syncMotionButtons();
  },
  play: () => { motion.playing = !motion.playing; motion.last = null; syncMotionButtons(); requestDraw(); },
  pinsVisible: () => { motion.showPins = !motion.showPins; syncMotionButtons(); requestDraw(); },
  recordMode: () => {
    const modes = ['overwrite', 'average', 'time-scaled'];
    motion.mode = modes[(modes.indexOf(motion.mode) + 1) % modes.length];
    syncMotionButtons();
    showMessage(RECORD_MODES[motion.mode], 3000);
  },
  offsetLater: () => offsetMotion(1),
  offsetEarlier: () => offsetMotion(-1),
  faster: () => motionEdit((ids, pins) => motion.speed(ids, pins, 1)),
  slower: () => motionEdit((ids, pins) => motion.speed(ids, pins, -1)),
  turnLeft: () => motionEdit((ids, pins) => motion.rotateScale(ids, pins, -Math.PI / 12, 1)),
  turnRight: () => motionEdit((ids, pins) => motion.rotateScale(ids, pins, Math.PI / 12, 1)),
  shrink: () => motionEdit((ids, pins) => motion.rotateScale(ids, pins, 0, 1 / 1.1)),
  grow: () => motionEdit((ids, pins) => motion.rotateScale(ids, pins, 0, 1.1)),
  metronome: () => {
    try {
      metronome.toggle();
    } catch (err) {
      fail(`The metronome cannot play: ${err.message}`);
    }
    syncMotionButtons();
  },
  copyMotion: () => {
    const i = [...state.selected].at(-1);
    if (state.mode !== 'animate' || i === undefined) return;
    if (motion.copy(i)) showMessage('Motion copied: select pins and press Ctrl+V to give them the same motion.', 3000);
    else showMessage('The selected pin has no motion to copy.', 3000);
  },
  pasteMotion: () => {
    const ids = [...state.selected];
    if (state.mode !== 'animate' || !ids.length) return;
    if (!motion.clipboard) { showMessage('Copy a pin\'s motion first (Ctrl+C).', 3000); return; }
    edit((d) => motion.paste(ids, d.pins));
  },
};
const RECORD_MODES = {
  overwrite: 'Recording overwrites: a new motion takes the master loop\'s length, in step with it.',
  average: 'Recording averages: going round again blends each loop into the last (¾ new).',
  'time-scaled': 'Recording keeps its own length and is played stretched to the master loop.',
};
/** An undoable edit of the selected pins' motions (`fn(ids, pins)`); a hint if none moves. */
function motionEdit(fn) {
  const ids = [...state.selected].filter((i) => state.doc.pins[i]?.motion);
  if (state.mode !== 'animate') return;
  if (!ids.length) { showMessage('Select a pin with a recorded motion first.', 3000); return; }
  edit((d) => fn(ids, d.pins));
}
function offsetMotion(samples) { motionEdit((ids, pins) => motion.offset(ids, pins, samples)); }
function rewind() { motion.rewind(); motion.last = null; requestDraw(); }
function syncMotionButtons() {
  $('record').setAttribute('aria-pressed', motion.armed || motion.recording);
  $('play').textContent = motion.playing ? 'Pause' : 'Play';
  $('play').setAttribute('aria-pressed', motion.playing);
  $('recmode').textContent = { overwrite: 'Overwrite', average: 'Average', 'time-scaled': 'Scaled' }[motion.mode];
  $('recmode').title = `${RECORD_MODES[motion.mode]} (T changes)`;
  $('metronome').setAttribute('aria-pressed', !!metronome?.on);
  $('pins').setAttribute('aria-pressed', motion.showPins);
}
/** Moves the selected layers one overlapping layer (±1) or to the front or back (±∞). */
function moveLayers(step) {
  if (state.mode !== 'draw' || !state.selected.size) return;
  edit((d) => {
    const moved = reorderLayers(d.parts, state.selected, step);
    d.parts = moved.parts;
    state.selected = moved.selected;
  });
}
/** A part's closing stretches (geometry2d.js), kept until the next edit: the overlay asks for
 *  them every frame. */
const stretchCache = new Map();
function closingStretches(i) {
  const key = `${i}:${state.doc.parts.length}`;
  if (stretchCache.has(key)) return stretchCache.get(key);
  const result = computeStretches(state.doc.parts, i);
  stretchCache.set(key, result);
  return result;
}
function download(name, text, type) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([text], { type }));
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}
$('openfile').addEventListener('change', async (e) => {
  const f = e.target.files[0];
  e.target.value = '';
  if (!f) return;
  try {
    const doc = parseSketch(await f.text(), checkMotions);
    edit((d) => { d.parts = doc.parts; d.pins = doc.pins; });
    state.selected.clear();
    showMessage(`Opened ${f.name}: ${doc.parts.length} parts.`, 3000);
  } catch (err) {
    fail(`Could not open ${f.name}: ${err.message} Your current sketch is unchanged.`);
  }
});
$('imagefile').addEventListener('change', async (e) => {
  const f = e.target.files[0];
  e.target.value = '';
  if (!f) return;
  try {
    // Decoded and fitted to the drawing area (aspect kept, centred), then drawn by the renderer
    // under the strokes.
    const bitmap = await createImageBitmap(f);
    const s = Math.min(AREA.w / bitmap.width, AREA.h / bitmap.height);
    const c = new OffscreenCanvas(AREA.w, AREA.h);
    const g = c.getContext('2d');
    g.drawImage(bitmap, (AREA.w - bitmap.width * s) / 2, (AREA.h - bitmap.height * s) / 2, bitmap.width * s, bitmap.height * s);
    scene.setImage(AREA.w, AREA.h, new Uint8Array(g.getImageData(0, 0, AREA.w, AREA.h).data.buffer));
    state.image = true;
    requestDraw();
  } catch (err) {
    fail(`Could not read ${f.name} as an image.`);
  }
});
document.querySelectorAll('[data-mode]').forEach((b) => b.addEventListener('click', () => setMode(b.dataset.mode)));
for (const [id, cmd] of [['record', 'record'], ['play', 'play'], ['recmode', 'recordMode'], ['metronome', 'metronome'], ['pins', 'pinsVisible'], ['behind', 'behind'], ['backpin', 'backPins'], ['rotate', 'rotate'], ['undo', 'undo'], ['redo', 'redo'], ['delete', 'delete'], ['resetpose', 'resetPose'], ['fit', 'fit'], ['open', 'open'], ['save', 'save'], ['image', 'image'], ['help', 'help']]) {
  $(id).addEventListener('click', () => commands[cmd]());
}
$('recovery-reload').addEventListener('click', () => location.reload());
$('recovery-save').addEventListener('click', () => commands.save());
window.addEventListener('keydown', (e) => {
  if (e.target instanceof HTMLInputElement) return;
  if (e.key === 'Escape' && state.stroke) { state.stroke = null; requestDraw(); e.preventDefault(); return; }
  const k = KEYS.find((k) => k.match(e));
  if (k) { e.preventDefault(); commands[k.command](); }
});
$('sheet').innerHTML = shortcutSheet();

// ---------------------------------------------------------------- frames
let drawRequested = false;
function requestDraw() {
  if (!drawRequested) { drawRequested = true; requestAnimationFrame(frame); }
}
function resize() {
  const dpr = window.devicePixelRatio || 1;
  const { w, h } = cssSize();
  const bw = Math.max(1, Math.round(w * dpr)), bh = Math.max(1, Math.round(h * dpr));
  if (canvas.width !== bw || canvas.height !== bh) { canvas.width = bw; canvas.height = bh; scene?.resize(bw, bh); }
}
let recovering = false;
/** After a lost GPU device: a fresh <canvas> (one that handed out a webgpu context can never give
 *  a webgl2 one), a WebGL2 scene, and the model and image set again. */
async function recoverFromDeviceLoss() {
  if (recovering) return;
  recovering = true;
  // The old canvas will never see these pointers' release.
  if (state.drags.size) { finishDrags(true); autosave(); }
  const old = scene;
  scene = null;
  const fresh = canvas.cloneNode(false);
  canvas.replaceWith(fresh);
  canvas = fresh;
  attachCanvasListeners();
  canvas.width = 1; canvas.height = 1;
  resize();
  try {
    scene = await Scene.create(canvas, true);
  } catch (err) {
    fail(`The graphics device was lost and could not be restored: ${err}`);
    return;
  }
  try { old?.free(); } catch (_) { /* already gone */ }
  if (state.built) {
    const m = state.built.mesh;
    scene.setModel(m.positions, m.indices, m.facePart);
    state.dirtyPositions = true;
  }
  state.image = false;
  showMessage('The graphics device was reset; drawing continues with WebGL2. Re-import the tracing image if you need it.');
  recovering = false;
  requestDraw();
}

// A device can be lost while nothing is being drawn (the model at rest): check now and then too.
setInterval(() => { if (scene && scene.deviceLost) recoverFromDeviceLoss(); }, 500);

function frame() {
  drawRequested = false;
  if (!scene) return;
  if (scene.deviceLost) { recoverFromDeviceLoss(); return; }
  resize();
  if (state.dirtyPositions && state.built) {
    const n = state.built.mesh.positions.length / 3;
    const xy = state.xy ?? restXy();
    const z = state.z ?? restZ();
    if (xy.length === 2 * n && z.length === n) scene.updatePositions(xy, z);
    state.dirtyPositions = false;
  }
  if (state.image) {
    const [x0, y0] = clipFromSketch2d(state.view, cssSize(), 0, 0), [x1, y1] = clipFromSketch2d(state.view, cssSize(), AREA.w, AREA.h);
    scene.placeImage(x0, y0, x1, y1, state.mode === 'draw' ? 0.45 : 0);
  }
  let playing = false;
  if (state.mode === 'animate' && state.built && motion) {
    // Recorded motions drive their pins by wall time; the solver follows with depth live.
    playing = motion.tick(state.doc.pins);
    if (playing || motion.shift.size) sendPins();
  }
  timelineBar?.update(state.mode);
  const { clip, view } = currentMatrices();
  scene.setOverlay(overlayVertices({
    mode: state.mode, area: AREA, view: state.view, size: cssSize(), doc: state.doc, selected: state.selected,
    stroke: state.stroke, band: state.band, motion, closingStretches,
  }));
  const alpha = state.mode === 'draw' ? 0 : 1;
  try {
    scene.render(new Float32Array(clip), new Float32Array(view), alpha);
  } catch (err) {
    fail(`Drawing failed: ${err}`);
  }
  if (state.drags.size || state.pulls.length || state.stroke || playing) requestDraw();
}
function restXy() { const p = state.built.mesh.positions; const out = new Float32Array((p.length / 3) * 2); for (let i = 0; i < p.length / 3; i++) { out[2 * i] = p[3 * i]; out[2 * i + 1] = p[3 * i + 1]; } return out; }
function restZ() { const p = state.built.mesh.positions; const out = new Float32Array(p.length / 3); for (let i = 0; i < out.length; i++) out[i] = p[3 * i + 2]; return out; }

// Main-thread responsiveness probe: queueing delay of a message every 4 ms (the Long Tasks API
// misses anything under 50 ms).
const gaps = [];
const probe = new MessageChannel();
let probeSent = 0;
probe.port1.onmessage = () => {
  const now = performance.now();
  gaps.push([now, now - probeSent]);
  while (gaps.length && gaps[0][0] < now - 1000) gaps.shift();
  setTimeout(() => { probeSent = performance.now(); probe.port2.postMessage(0); }, 4);
};
function gapP99() {
  const v = gaps.map((g) => g[1]).sort((a, b) => a - b);
  return v.length ? v[Math.min(v.length - 1, Math.floor(v.length * 0.99))] : 0;
}

// ---------------------------------------------------------------- start
window.addEventListener('error', (e) => { state.lastError = String(e.message); });
window.addEventListener('unhandledrejection', (e) => { state.lastError = String(e.reason?.message ?? e.reason); });
window.addEventListener('resize', () => { resize(); requestDraw(); });

async function start() {
  await init();
  installPanicHook();
  motion = new Motion(new Timeline());
  metronome = new Metronome(() => ({
    // Clicks in animate mode while a loop plays or is recorded, and before the first loop
    // exists (to record it in time).
    active: state.mode === 'animate' && (motion.recording || (Number.isFinite(motion.cycleMs) ? motion.playing : true)),
    clockMs: motion.clockNow(),
    cycleMs: motion.cycleMs,
  }));
  timelineBar = new TimelineBar($('timeline'), motion, metronome, () => { state.dirtyPositions = true; requestDraw(); });
  $('bpm').addEventListener('change', (e) => { e.target.value = metronome.setBpm(Number(e.target.value)); });
  // Enter or Esc hands the keyboard back to the shortcuts.
  $('bpm').addEventListener('keydown', (e) => { if (e.key === 'Enter' || e.key === 'Escape') e.target.blur(); });
  window.__mmPanic = (m) => workerCrashed('page', m);
  resize();
  try {
    scene = await Scene.create(canvas, FORCE_WEBGL);
  } catch (err) {
    fail(`This browser cannot draw the model: ${err}`);
    return;
  }
  startWorkers();
  fitView();
  const saved = (() => { try { return localStorage.getItem(STORAGE_KEY); } catch (_) { return null; } })();
  if (saved) {
    try { state.doc = parseSketch(saved, checkMotions); } catch (_) { showMessage('The autosaved sketch could not be read; starting empty.'); }
  } else if (!TEST) {
    state.doc = exampleSketch();
  }
  afterLoad();
  setModeButtons();
  prebuildSoon();
  probeSent = performance.now(); probe.port2.postMessage(0);
  if (PANIC === 'xy' || PANIC === 'z') {
    setTimeout(() => (PANIC === 'xy' ? xyWorker : zWorker).postMessage({ type: 'panic' }), 50);
  }
  requestDraw();
  if (TEST) installTestHook();
}

function afterLoad() {
  const bad = motion.load(state.doc.pins);
  if (bad) { state.doc.pins.forEach((p) => delete p.motion); motion.load(state.doc.pins); showMessage(`The recorded motions could not be restored: ${bad}`); }
  syncMotionButtons();
  $('motion-tools').hidden = state.mode !== 'animate';
}

/** Where the surface point of `part`'s `side` that rested nearest (x, y) is now (sketch px,
 *  front view): tests sample pixels on the posed model instead of assuming where it went. */
function surfacePointNow(partName, side, x, y) {
  const m = state.built?.mesh;
  if (!m) return null;
  const part = m.parts.indexOf(partName);
  const back = side === 'back' ? 1 : 0;
  const pos = currentPositions();
  let best = -1, bestD = Infinity;
  for (let f = 0; f < m.facePart.length; f++) {
    if (m.facePart[f] !== part || m.faceSide[f] !== back) continue;
    for (let k = 0; k < 3; k++) {
      const v = m.indices[3 * f + k];
      const d = Math.hypot(m.positions[3 * v] - x, m.positions[3 * v + 1] - y);
      if (d < bestD) { bestD = d; best = v; }
    }
  }
  return best < 0 ? null : [pos[3 * best], pos[3 * best + 1]];
}

function installTestHook() {
  Object.defineProperty(window, '__mm', {
    value: Object.freeze({
      get mode() { return state.mode; },
      get parts() { return state.doc.parts.map((p, i) => ({ name: p.name, depth: i })); },
      get pins() { return state.doc.pins.map((p) => ({ name: p.name, at: [...p.at], to: [...p.to], side: p.side, animated: !!p.motion, samples: p.motion?.samples.length ?? 0 })); },
      get selectedPins() { return state.mode === 'animate' ? [...state.selected].sort((a, b) => a - b) : []; },
      get motion() { return { armed: motion.armed, recording: motion.recording, playing: motion.playing, cycleMs: motion.cycleMs, phase: motion.phase, master: motion.master, showPins: motion.showPins, mode: motion.mode, timeMs: motion.timeMs }; },
      get metronome() { return { on: metronome.on, bpm: metronome.bpm, clicks: metronome.clicks.map((c) => ({ ...c })), audio: metronome.ctx?.state ?? null }; },
      surfacePointNow: (part, side, x, y) => surfacePointNow(part, side, x, y),
      get pulls() { const m = state.built?.mesh; return state.pulls.map((p) => (m ? m.parts[m.facePart[p.binding.face]] : null)); },
      sketchFromClient: (x, y) => sketchFromClient(x, y),
      get vertexCount() { return state.built ? state.built.mesh.positions.length / 3 : 0; },
      get settled() { return !!(state.built && state.z); },
      get viewAnimating() { return !!state.viewAnimating; },
      get frameStats() {
        return { solverMsMedian: state.stats.xyMs, solverFps: state.stats.xyFps, zFps: state.stats.zFps, zStalenessMs: state.stats.zStaleness, maxViolationPx: state.stats.maxViolation, mainGapP99Ms: gapP99() };
      },
      get backend() { return scene ? scene.backend : null; },
      get lastError() { return state.lastError; },
      get canUndo() { return history.undo.length > 0; },
      get undoDepth() { return history.undo.length; },
      sketchJson: () => sketchJson(state.doc, AREA),
      loseDevice: () => { scene?.loseDevice(); requestDraw(); },
      clientFromSketch: (x, y) => clientFromSketch(x, y),
    }),
  });
}

start().catch((err) => fail(`The app could not start: ${err?.message ?? err}`));
