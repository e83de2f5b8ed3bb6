// Plane geometry on sketch outlines (arrays of [x, y] in canvas px): hit tests, the layer order
// and the closing-segment stretches the overlay draws. Pure functions of their arguments.

/** Even-odd test of (x, y) against a closed outline. */
export function pointInPolygon(x, y, pts) {
  let inside = false;
  for (let i = 0, j = pts.length - 1; i < pts.length; j = i++) {
    const [xi, yi] = pts[i], [xj, yj] = pts[j];
    if ((yi > y) !== (yj > y) && x < xi + ((y - yi) * (xj - xi)) / (yj - yi)) inside = !inside;
  }
  return inside;
}

/** Whether two outlines overlap in 2D (a vertex of one inside the other, after a box test). */
export function overlaps(a, b) {
  const box = (p) => p.reduce((m, [x, y]) => [Math.min(m[0], x), Math.min(m[1], y), Math.max(m[2], x), Math.max(m[3], y)], [Infinity, Infinity, -Infinity, -Infinity]);
  const [ba, bb] = [box(a), box(b)];
  if (ba[0] > bb[2] || bb[0] > ba[2] || ba[1] > bb[3] || bb[1] > ba[3]) return false;
  return a.some(([x, y]) => pointInPolygon(x, y, b)) || b.some(([x, y]) => pointInPolygon(x, y, a));
}

/** Length of an open polyline. */
export function strokeLength(pts) { let l = 0; for (let i = 1; i < pts.length; i++) l += Math.hypot(pts[i][0] - pts[i - 1][0], pts[i][1] - pts[i - 1][1]); return l; }

/** Moves the `selected` layers (indices into `parts`, back to front; reference §3.2): ±1 passes
 *  the next layer each one overlaps; ±∞ goes to the front or back. Selected layers keep their
 *  relative order. Returns the new order and the selected layers' new indices. */
export function reorderLayers(parts, selected, step) {
  const order = parts.map((p, i) => ({ p, sel: selected.has(i) }));
  const dir = Math.sign(step);
  const limit = Number.isFinite(step) ? Math.abs(step) : Infinity;
  const picks = order.map((o, i) => (o.sel ? i : -1)).filter((i) => i >= 0);
  if (dir > 0) picks.reverse();
  for (const start of picks) {
    let i = order.findIndex((o) => o.p === parts[start]);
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
  return {
    parts: order.map((o) => o.p),
    selected: new Set(order.map((o, i) => (o.sel ? i : -1)).filter((i) => i >= 0)),
  };
}

/** Splits part `i`'s closing segment into stretches that merge (inside another part by more
 *  than a pixel) and stretches that are drawn contour, for the overlay. */
export function computeStretches(parts, i) {
  const pts = parts[i].points;
  const a = pts[pts.length - 1], b = pts[0];
  const len = Math.hypot(b[0] - a[0], b[1] - a[1]);
  const n = Math.max(1, Math.round(len / 3));
  const others = parts.filter((p, k) => k !== i && p.points.length > 2);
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
