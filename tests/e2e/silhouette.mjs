// Silhouettes for comparing renders with geometry: triangles rasterised at pixel centres, and
// pixels of one mask with no pixel of the other nearby. (The same method as
// gltf-three.test.mjs, which predates this helper.)

/** Rasterises the triangles of `obj` ({v, f}, export space) at pixel centres of a `w × h` image
 *  through the orthographic window `view` ({left, right, top, bottom}, metres). */
export function rasterise(obj, view, w, h) {
  const mask = new Uint8Array(w * h);
  const sx = (x) => ((x - view.left) / (view.right - view.left)) * w;
  const sy = (y) => ((view.top - y) / (view.top - view.bottom)) * h;
  const p = obj.v.map(([x, y]) => [sx(x), sy(y)]);
  for (const [a, b, c] of obj.f) {
    const [A, B, C] = [p[a], p[b], p[c]];
    const d = (B[0] - A[0]) * (C[1] - A[1]) - (B[1] - A[1]) * (C[0] - A[0]);
    if (Math.abs(d) < 1e-12) continue;
    const x0 = Math.max(0, Math.floor(Math.min(A[0], B[0], C[0])));
    const x1 = Math.min(w - 1, Math.ceil(Math.max(A[0], B[0], C[0])));
    const y0 = Math.max(0, Math.floor(Math.min(A[1], B[1], C[1])));
    const y1 = Math.min(h - 1, Math.ceil(Math.max(A[1], B[1], C[1])));
    for (let y = y0; y <= y1; y++) {
      for (let x = x0; x <= x1; x++) {
        const px = x + 0.5;
        const py = y + 0.5;
        const u = ((B[0] - px) * (C[1] - py) - (B[1] - py) * (C[0] - px)) / d;
        const v = ((C[0] - px) * (A[1] - py) - (C[1] - py) * (A[0] - px)) / d;
        if (u >= 0 && v >= 0 && u + v <= 1) mask[y * w + x] = 1;
      }
    }
  }
  return mask;
}

/** Pixels set in one mask with none set in the other within `r` px (a square window), both ways. */
export function mismatches(a, b, r, w, h) {
  let n = 0;
  const near = (m, x, y) => {
    for (let dy = -r; dy <= r; dy++) {
      for (let dx = -r; dx <= r; dx++) {
        const xx = x + dx;
        const yy = y + dy;
        if (xx >= 0 && yy >= 0 && xx < w && yy < h && m[yy * w + xx]) return true;
      }
    }
    return false;
  };
  for (let y = 0; y < h; y++) {
    for (let x = 0; x < w; x++) {
      const i = y * w + x;
      if (a[i] && !b[i] && !near(b, x, y)) n++;
      if (b[i] && !a[i] && !near(a, x, y)) n++;
    }
  }
  return n;
}

/** The orthographic window around `obj`'s box with a margin, at the image's aspect. */
export function windowAround(obj, w, h) {
  const xs = obj.v.map((p) => p[0]);
  const ys = obj.v.map((p) => p[1]);
  const cx = (Math.min(...xs) + Math.max(...xs)) / 2;
  const cy = (Math.min(...ys) + Math.max(...ys)) / 2;
  const half = Math.max(Math.max(...xs) - Math.min(...xs), ((Math.max(...ys) - Math.min(...ys)) * w) / h) * 0.6;
  return { left: cx - half, right: cx + half, top: cy + (half * h) / w, bottom: cy - (half * h) / w };
}

export const maskFromString = (s) => Uint8Array.from(s, (c) => (c === '1' ? 1 : 0));
export const count = (m) => m.reduce((s, x) => s + x, 0);
