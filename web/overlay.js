// The overlay the renderer draws over the model: strokes, closing stretches, pins, trajectories
// and the rubber band, as triangles of (x, y, r, g, b, a) in clip space, widths in screen px.
import { clipFromSketch2d } from './view.js';

function pushLine(out, screen, a, b, widthPx, color) {
  const { w, h } = screen.size;
  const pa = clipFromSketch2d(screen.view, screen.size, a[0], a[1]), pb = clipFromSketch2d(screen.view, screen.size, b[0], b[1]);
  const dx = (pb[0] - pa[0]) * w, dy = (pb[1] - pa[1]) * h;
  const len = Math.hypot(dx, dy) || 1;
  const nx = (-dy / len) * widthPx / w, ny = (dx / len) * widthPx / h;
  const v = [[pa[0] + nx, pa[1] + ny], [pa[0] - nx, pa[1] - ny], [pb[0] + nx, pb[1] + ny], [pb[0] - nx, pb[1] - ny]];
  for (const i of [0, 1, 2, 2, 1, 3]) out.push(v[i][0], v[i][1], ...color);
}
function pushDisc(out, screen, c, radiusPx, color) {
  const { w, h } = screen.size;
  const p = clipFromSketch2d(screen.view, screen.size, c[0], c[1]);
  const n = 16;
  for (let i = 0; i < n; i++) {
    const a0 = (i / n) * 2 * Math.PI, a1 = ((i + 1) / n) * 2 * Math.PI;
    out.push(p[0], p[1], ...color,
      p[0] + Math.cos(a0) * radiusPx * 2 / w, p[1] + Math.sin(a0) * radiusPx * 2 / h, ...color,
      p[0] + Math.cos(a1) * radiusPx * 2 / w, p[1] + Math.sin(a1) * radiusPx * 2 / h, ...color);
  }
}

/** Stroke width (px) of segment k: 1.5 px, or with pen pressure from about 1 to 2.6 px (0.5,
 *  a mouse's nominal pressure, draws the usual 1.5 px). */
function strokeWidth(pressures, k) {
  if (!pressures) return 1.5;
  const p = ((pressures[k] ?? 0.5) + (pressures[k + 1] ?? 0.5)) / 2;
  return 1.5 * (0.6 + 0.8 * p);
}

/** The overlay for one frame. `view` and `size` as in view.js; `doc`, `selected`, `stroke` and
 *  `band` from the page's state; `closingStretches(i)` gives part i's closing stretches
 *  (geometry2d.js); `motion` is the pin-motion driver (animate mode). */
export function overlayVertices({ mode, area, view, size, doc, selected, stroke, band, motion, closingStretches }) {
  const screen = { view, size };
  const out = [];
  if (mode === 'draw') {
    const border = [[0, 0], [area.w, 0], [area.w, area.h], [0, area.h]];
    for (let i = 0; i < 4; i++) pushLine(out, screen, border[i], border[(i + 1) % 4], 0.5, [0.7, 0.7, 0.75, 1]);
    doc.parts.forEach((p, i) => {
      const sel = selected.has(i);
      const color = sel ? [0.1, 0.3, 0.95, 1] : [0.12, 0.12, 0.14, 1];
      const pts = p.points;
      for (let k = 0; k + 1 < pts.length; k++) pushLine(out, screen, pts[k], pts[k + 1], strokeWidth(p.pressures, k), color);
      if (pts.length > 2) {
        // Merging stretches of the closing segment in green; the rest is ordinary contour.
        for (const st of closingStretches(i)) {
          pushLine(out, screen, st.from, st.to, st.merging ? 1.6 : 1.2, st.merging ? (sel ? [0.05, 0.7, 0.2, 1] : [0.2, 0.65, 0.3, 0.8]) : color);
        }
      }
    });
    if (stroke) {
      const pressures = stroke.pointerType === 'pen' ? stroke.pressures : null;
      for (let k = 0; k + 1 < stroke.points.length; k++) pushLine(out, screen, stroke.points[k], stroke.points[k + 1], strokeWidth(pressures, k), stroke.behind ? [0.55, 0.55, 0.6, 1] : [0.12, 0.12, 0.14, 1]);
    }
  } else if (mode === 'animate') {
    if (motion.showPins) {
      // Trajectories under the pins: 3 px when selected, the master's green, a dot at the
      // first sample; the segment at a recording's write head is left out.
      const master = motion.master;
      doc.pins.forEach((p, i) => {
        const tr = p.motion || motion.recording ? motion.trajectory(i) : null;
        if (!tr || tr.points.length < 2) return;
        const color = i === master ? [0.1, 0.6, 0.25, 0.95] : [0.15, 0.15, 0.2, 0.9];
        const width = selected.has(i) ? 3 : 1.2;
        const n = tr.points.length;
        const closed = tr.gap < 0;
        // Segments shorter than ~1.5 screen px are merged, so a minutes-long take costs a few
        // hundred triangles a frame, not tens of thousands.
        const minStep = 1.5 / view.scale;
        let from = tr.points[0];
        for (let k = 0; k < (closed ? n : n - 1); k++) {
          const next = tr.points[(k + 1) % n];
          if (k === tr.gap) { from = next; continue; }
          const last = k === (closed ? n - 1 : n - 2) || k + 1 === tr.gap;
          if (!last && Math.hypot(next[0] - from[0], next[1] - from[1]) < minStep) continue;
          pushLine(out, screen, from, next, width, color);
          from = next;
        }
        pushDisc(out, screen, tr.points[0], 3.5, [0.05, 0.05, 0.05, 1]);
      });
      doc.pins.forEach((p, i) => {
        const sel = selected.has(i);
        pushDisc(out, screen, p.to, sel ? 9 : 8, [0.05, 0.05, 0.05, 1]);
        pushDisc(out, screen, p.to, 6, p.side === 'back' ? [0.95, 0.55, 0.2, 1] : [0.9, 0.15, 0.15, 1]);
      });
    }
    if (band) {
      const { from, to } = band;
      const c = [[from[0], from[1]], [to[0], from[1]], [to[0], to[1]], [from[0], to[1]]];
      for (let k = 0; k < 4; k++) pushLine(out, screen, c[k], c[(k + 1) % 4], 0.75, [0.05, 0.05, 0.05, 0.9]);
    }
  }
  return new Float32Array(out);
}
