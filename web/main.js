// The page: input, modes, document and history, workers, frame composition. Geometry, solving
// and drawing live in wasm (the core and the wgpu renderer); this file translates events.
import init, { Scene, Timeline, installPanicHook } from '../dist/pkg/monster_mash.js';
import { KEYS, shortcutSheet } from './keys.js';
import { exampleSketch } from './example.js';
import { Motion } from './motion.js';
import { Metronome } from './metronome.js';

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
function sketchJson(doc = state.doc) {
  return JSON.stringify({
    format: 'monster-mash-sketch', version: 1, canvas: { width: AREA.w, height: AREA.h },
    // `pressures` and `motion` are this app's additions to the interchange format (readers
    // that do not know them ignore them).
    parts: doc.parts.map((p) => ({ name: p.name, points: p.points, ...(p.inflation !== 1 ? { inflation: p.inflation } : {}), ...(p.pressures ? { pressures: p.pressures } : {}) })),
    pins: doc.pins.map((p) => ({ name: p.name, at: p.at, to: p.to, ...(p.side === 'back' ? { side: 'back' } : {}), ...(p.motion ? { motion: p.motion } : {}) })),
  });
}
function autosave() {
  try { localStorage.setItem(STORAGE_KEY, sketchJson()); } catch (_) { /* storage full or denied */ }
}
/** Applies an edit as one undoable step. */
function edit(fn) {
  history.undo.push(snapshot());
  if (history.undo.length > 500) history.undo.shift();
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
  requestDraw();
}
function undo() {
  if (!history.undo.length) return;
  history.redo.push(snapshot());
  state.doc = JSON.parse(history.undo.pop());
  afterEdit();
}
function redo() {
  if (!history.redo.length) return;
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
/** Parses an interchange-format file; throws with a user-facing message. */
function parseSketch(text) {
  let v;
  try { v = JSON.parse(text); } catch (e) { throw new Error(`This file is not valid JSON (${e.message}).`); }
  if (!v || v.format !== 'monster-mash-sketch') throw new Error('This is not a Monster Mash sketch file.');
  if (v.version !== 1) throw new Error(`Sketch format version ${v.version} is not supported.`);
  if (!Array.isArray(v.parts)) throw new Error('The sketch has no list of parts.');
  const finite = (q) => Array.isArray(q) && q.length === 2 && q.every(Number.isFinite);
  const parts = v.parts.map((p, i) => {
    if (!p || !Array.isArray(p.points) || !p.points.every(finite)) throw new Error(`Part ${i} has invalid points.`);
    const pressures = Array.isArray(p.pressures) && p.pressures.length === p.points.length && p.pressures.every((x) => Number.isFinite(x) && x >= 0 && x <= 1) ? p.pressures : undefined;
    return { name: typeof p.name === 'string' ? p.name : `part-${i}`, points: p.points, inflation: Number.isFinite(p.inflation) ? p.inflation : 1, ...(pressures ? { pressures } : {}) };
  });
  const pins = (Array.isArray(v.pins) ? v.pins : []).filter((p) => p && finite(p.at)).map((p, i) => ({
    name: typeof p.name === 'string' ? p.name : `pin-${i}`, at: p.at, to: finite(p.to) ? p.to : p.at, side: p.side === 'back' ? 'back' : 'front',
    ...(p.motion ? { motion: p.motion } : {}),
  }));
  // Motions are checked by the core, all or nothing.
  const check = new Motion(new Timeline());
  const bad = check.load(pins);
  check.tl.free();
  if (bad) throw new Error(`Its recorded motions are damaged (${bad}).`);
  return { parts, pins };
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
function clipFromSketch2d(x, y) {
  const { w, h } = cssSize();
  return [((state.view.ox + x * state.view.scale) / w) * 2 - 1, 1 - ((state.view.oy + y * state.view.scale) / h) * 2];
}
// Column-major 4×4 helpers.
function mul(a, b) {
  const o = new Array(16).fill(0);
  for (let c = 0; c < 4; c++) for (let r = 0; r < 4; r++) for (let k = 0; k < 4; k++) o[c * 4 + r] += a[k * 4 + r] * b[c * 4 + k];
  return o;
}
function translate(x, y, z) { return [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, x, y, z, 1]; }
function rotation(yaw, pitch) {
  // Model space: x right, y down, z into the screen.
  const cy = Math.cos(yaw), sy = Math.sin(yaw), cp = Math.cos(pitch), sp = Math.sin(pitch);
  const ry = [cy, 0, -sy, 0, 0, 1, 0, 0, sy, 0, cy, 0, 0, 0, 0, 1];
  const rx = [1, 0, 0, 0, 0, cp, sp, 0, 0, -sp, cp, 0, 0, 0, 0, 1];
  return mul(rx, ry);
}
function modelCentre() {
  const b = state.built?.mesh?.positions;
  if (!b) return [AREA.w / 2, AREA.h / 2];
  let x = 0, y = 0; const n = b.length / 3;
  for (let i = 0; i < n; i++) { x += b[3 * i]; y += b[3 * i + 1]; }
  return [x / n, y / n];
}
/** clip_from_model: rotate about the model centre, then the 2D view fit, depth into [0, 1]. */
function matrices() {
  const { w, h } = cssSize();
  const [cx, cy] = modelCentre();
  const rot = mul(translate(cx, cy, 0), mul(rotation(state.view.yaw, state.view.pitch), translate(-cx, -cy, 0)));
  const s = state.view.scale;
  const ortho = [2 * s / w, 0, 0, 0, 0, -2 * s / h, 0, 0, 0, 0, 1 / 8000, 0, 2 * state.view.ox / w - 1, 1 - 2 * state.view.oy / h, 0.5, 1];
  const clip = mul(ortho, rot);
  const flip = [1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1];
  const view = mul(flip, rotation(state.view.yaw, state.view.pitch));
  return { clip, view, rot };
}

// ---------------------------------------------------------------- overlay (strokes, pins)
function pushLine(out, a, b, widthPx, color) {
  const { w, h } = cssSize();
  const pa = clipFromSketch2d(a[0], a[1]), pb = clipFromSketch2d(b[0], b[1]);
  const dx = (pb[0] - pa[0]) * w, dy = (pb[1] - pa[1]) * h;
  const len = Math.hypot(dx, dy) || 1;
  const nx = (-dy / len) * widthPx / w, ny = (dx / len) * widthPx / h;
  const v = [[pa[0] + nx, pa[1] + ny], [pa[0] - nx, pa[1] - ny], [pb[0] + nx, pb[1] + ny], [pb[0] - nx, pb[1] - ny]];
  for (const i of [0, 1, 2, 2, 1, 3]) out.push(v[i][0], v[i][1], ...color);
}
function pushDisc(out, c, radiusPx, color) {
  const { w, h } = cssSize();
  const p = clipFromSketch2d(c[0], c[1]);
  const n = 16;
  for (let i = 0; i < n; i++) {
    const a0 = (i / n) * 2 * Math.PI, a1 = ((i + 1) / n) * 2 * Math.PI;
    out.push(p[0], p[1], ...color,
      p[0] + Math.cos(a0) * radiusPx * 2 / w, p[1] + Math.sin(a0) * radiusPx * 2 / h, ...color,
      p[0] + Math.cos(a1) * radiusPx * 2 / w, p[1] + Math.sin(a1) * radiusPx * 2 / h, ...color);
  }
}
function overlayVertices() {
  const out = [];
  if (state.mode === 'draw') {
    const border = [[0, 0], [AREA.w, 0], [AREA.w, AREA.h], [0, AREA.h]];
    for (let i = 0; i < 4; i++) pushLine(out, border[i], border[(i + 1) % 4], 0.5, [0.7, 0.7, 0.75, 1]);
    state.doc.parts.forEach((p, i) => {
      const sel = state.selected.has(i);
      const color = sel ? [0.1, 0.3, 0.95, 1] : [0.12, 0.12, 0.14, 1];
      const pts = p.points;
      for (let k = 0; k + 1 < pts.length; k++) pushLine(out, pts[k], pts[k + 1], 1.5, color);
      if (pts.length > 2) {
        // Merging stretches of the closing segment in green; the rest is ordinary contour.
        for (const st of closingStretches(i)) {
          pushLine(out, st.from, st.to, st.merging ? 1.6 : 1.2, st.merging ? (sel ? [0.05, 0.7, 0.2, 1] : [0.2, 0.65, 0.3, 0.8]) : color);
        }
      }
    });
    const s = state.stroke;
    if (s) for (let k = 0; k + 1 < s.points.length; k++) pushLine(out, s.points[k], s.points[k + 1], 1.5, s.behind ? [0.55, 0.55, 0.6, 1] : [0.12, 0.12, 0.14, 1]);
  } else if (state.mode === 'animate') {
    if (motion.showPins) {
      // Trajectories under the pins: 3 px when selected, the master's green, a dot at the
      // first sample; the segment at a recording's write head is left out.
      const master = motion.master;
      state.doc.pins.forEach((p, i) => {
        const tr = p.motion || motion.recording ? motion.trajectory(i) : null;
        if (!tr || tr.points.length < 2) return;
        const color = i === master ? [0.1, 0.6, 0.25, 0.95] : [0.15, 0.15, 0.2, 0.9];
        const width = state.selected.has(i) ? 3 : 1.2;
        const n = tr.points.length;
        const closed = tr.gap < 0;
        for (let k = 0; k < (closed ? n : n - 1); k++) {
          if (k === tr.gap) continue;
          pushLine(out, tr.points[k], tr.points[(k + 1) % n], width, color);
        }
        pushDisc(out, tr.points[0], 3.5, [0.05, 0.05, 0.05, 1]);
      });
      state.doc.pins.forEach((p, i) => {
        const sel = state.selected.has(i);
        pushDisc(out, p.to, sel ? 9 : 8, [0.05, 0.05, 0.05, 1]);
        pushDisc(out, p.to, 6, p.side === 'back' ? [0.95, 0.55, 0.2, 1] : [0.9, 0.15, 0.15, 1]);
      });
    }
    const b = state.band;
    if (b) {
      const c = [[b.from[0], b.from[1]], [b.to[0], b.from[1]], [b.to[0], b.to[1]], [b.from[0], b.to[1]]];
      for (let k = 0; k < 4; k++) pushLine(out, c[k], c[(k + 1) % 4], 0.75, [0.05, 0.05, 0.05, 0.9]);
    }
  }
  return new Float32Array(out);
}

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
    fail(`Could not build the model: ${m.message}`);
    setStatus('');
    return;
  }
  if (m.generation !== state.generation) return;
  if (m.type === 'built') {
    state.built = { generation: m.generation, mesh: m.mesh };
    state.xy = null; state.z = null;
    scene.setModel(m.mesh.positions, m.mesh.indices, m.mesh.facePart);
    state.bindings = [];
    if (m.mesh.warnings.length) showMessage(m.mesh.warnings.join('\n'));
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
  const json = sketchJson({ parts: state.doc.parts, pins: [] });
  if (json === builtJson) { sendPins(); return; }
  builtJson = json;
  state.generation++;
  state.bindings = [];
  if (!state.doc.parts.length) { scene.clearModel(); state.built = null; return; }
  setStatus('Inflating…');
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
    rebuildIfNeeded();
    sendPins();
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
function pointInPolygon(x, y, pts) {
  let inside = false;
  for (let i = 0, j = pts.length - 1; i < pts.length; j = i++) {
    const [xi, yi] = pts[i], [xj, yj] = pts[j];
    if ((yi > y) !== (yj > y) && x < xi + ((y - yi) * (xj - xi)) / (yj - yi)) inside = !inside;
  }
  return inside;
}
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
      edit((d) => d.pins.push({ name: `pin-${d.pins.length}`, at: [s.x, s.y], to: [s.x, s.y], side: back ? 'back' : 'front' }));
      i = state.doc.pins.length - 1;
      state.bindings[i] = b;
    } else {
      history.undo.push(snapshot());
      history.redo.length = 0;
    }
    if (!e.shiftKey && !state.selected.has(i)) state.selected.clear();
    state.selected.add(i);
    state.drags.set(e.pointerId, { pin: i, start: [s.x, s.y], from: state.doc.pins.map((p) => [...p.to]), record: motion.armed && state.drags.size === 0 });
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
  const { rot } = matrices();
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
      try { motion.begin(moving, state.doc.pins); d.recording = true; } catch (err) { d.record = false; fail(`Could not record: ${err}`); }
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
    const { rot } = matrices();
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
    if (drag.recording) {
      const err = motion.end(state.doc.pins);
      if (err) showMessage(`Nothing recorded: ${err}.`, 4000);
      syncMotionButtons();
      afterEdit();
    } else if (motion.shift.size) {
      motion.commitShift(state.doc.pins);
      afterEdit();
    } else {
      autosave();
    }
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

function strokeLength(pts) { let l = 0; for (let i = 1; i < pts.length; i++) l += Math.hypot(pts[i][0] - pts[i - 1][0], pts[i][1] - pts[i - 1][1]); return l; }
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
      edit((d) => { d.pins = d.pins.filter(keep); });
      state.bindings = state.bindings.filter(keep);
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
  fit: () => fitView(),
  resetView: () => { state.view.yaw = 0; state.view.pitch = 0; fitView(); },
  open: () => $('openfile').click(),
  save: () => download('sketch.json', sketchJson(), 'application/json'),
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
/** Whether two outlines overlap in 2D (a vertex of one inside the other, after a box test). */
function overlaps(a, b) {
  const box = (p) => p.reduce((m, [x, y]) => [Math.min(m[0], x), Math.min(m[1], y), Math.max(m[2], x), Math.max(m[3], y)], [Infinity, Infinity, -Infinity, -Infinity]);
  const [ba, bb] = [box(a), box(b)];
  if (ba[0] > bb[2] || bb[0] > ba[2] || ba[1] > bb[3] || bb[1] > ba[3]) return false;
  return a.some(([x, y]) => pointInPolygon(x, y, b)) || b.some(([x, y]) => pointInPolygon(x, y, a));
}
/** Moves the selected layers (reference §3.2): ±1 passes the next layer each one overlaps; ±∞
 *  goes to the front or back. Selected layers keep their relative order. */
function moveLayers(step) {
  if (state.mode !== 'draw' || !state.selected.size) return;
  edit((d) => {
    const order = d.parts.map((p, i) => ({ p, sel: state.selected.has(i) }));
    const dir = Math.sign(step);
    const limit = Number.isFinite(step) ? Math.abs(step) : Infinity;
    const picks = order.map((o, i) => (o.sel ? i : -1)).filter((i) => i >= 0);
    if (dir > 0) picks.reverse();
    for (const start of picks) {
      let i = order.findIndex((o) => o.p === d.parts[start]);
      let passed = 0;
      while (passed < limit) {
        const j = i + dir;
        if (j < 0 || j >= order.length || order[j].sel) break;
        const counts = !Number.isFinite(step) || overlaps(order[i].p.points, order[j].p.points);
        [order[i], order[j]] = [order[j], order[i]];
        i = j;
        if (counts) passed++;
      }
    }
    d.parts = order.map((o) => o.p);
    state.selected = new Set(order.map((o, i) => (o.sel ? i : -1)).filter((i) => i >= 0));
  });
}
/** Splits a part's closing segment into stretches that merge (inside another part by more than
 *  a pixel) and stretches that are drawn contour, for the overlay. */
const stretchCache = new Map();
function closingStretches(i) {
  const key = `${i}:${state.doc.parts.length}`;
  if (stretchCache.has(key)) return stretchCache.get(key);
  const result = computeStretches(i);
  stretchCache.set(key, result);
  return result;
}
function computeStretches(i) {
  const pts = state.doc.parts[i].points;
  const a = pts[pts.length - 1], b = pts[0];
  const len = Math.hypot(b[0] - a[0], b[1] - a[1]);
  const n = Math.max(1, Math.round(len / 3));
  const others = state.doc.parts.filter((_, k) => k !== i && _.points.length > 2);
  const distToEdges = (x, y, poly) => {
    let best = Infinity;
    for (let k = 0, m = poly.length - 1; k < poly.length; m = k++) {
      const [x1, y1] = poly[m], [x2, y2] = poly[k];
      const dx = x2 - x1, dy = y2 - y1, l2 = dx * dx + dy * dy;
      const t = l2 ? Math.max(0, Math.min(1, ((x - x1) * dx + (y - y1) * dy) / l2)) : 0;
      best = Math.min(best, Math.hypot(x - x1 - t * dx, y - y1 - t * dy));
    }
    return best;
  };
  const out = [];
  for (let k = 0; k < n; k++) {
    const t0 = k / n, t1 = (k + 1) / n, tm = (t0 + t1) / 2;
    const p = [a[0] + (b[0] - a[0]) * tm, a[1] + (b[1] - a[1]) * tm];
    const merging = others.some((o) => pointInPolygon(p[0], p[1], o.points) && distToEdges(p[0], p[1], o.points) > 1);
    out.push({ from: [a[0] + (b[0] - a[0]) * t0, a[1] + (b[1] - a[1]) * t0], to: [a[0] + (b[0] - a[0]) * t1, a[1] + (b[1] - a[1]) * t1], merging });
  }
  return out;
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
    const doc = parseSketch(await f.text());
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
    const [x0, y0] = clipFromSketch2d(0, 0), [x1, y1] = clipFromSketch2d(AREA.w, AREA.h);
    scene.placeImage(x0, y0, x1, y1, state.mode === 'draw' ? 0.45 : 0);
  }
  let playing = false;
  if (state.mode === 'animate' && state.built && motion) {
    // Recorded motions drive their pins by wall time; the solver follows with depth live.
    playing = motion.tick(state.doc.pins);
    if (playing || motion.shift.size) sendPins();
  }
  const { clip, view } = matrices();
  scene.setOverlay(overlayVertices());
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
    try { state.doc = parseSketch(saved); } catch (_) { showMessage('The autosaved sketch could not be read; starting empty.'); }
  } else if (!TEST) {
    state.doc = exampleSketch();
  }
  afterLoad();
  setModeButtons();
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
      sketchJson: () => sketchJson(),
      loseDevice: () => { scene?.loseDevice(); requestDraw(); },
      clientFromSketch: (x, y) => clientFromSketch(x, y),
    }),
  });
}

start().catch((err) => fail(`The app could not start: ${err?.message ?? err}`));
