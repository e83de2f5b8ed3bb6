// The view's transforms as pure functions of the view state ({scale, ox, oy, yaw, pitch}), the
// canvas size in CSS px ({w, h}) and the model centre.

/** Clip-space position of a sketch point in the 2D (unturned) view. */
export function clipFromSketch2d(view, size, x, y) {
  const { w, h } = size;
  return [((view.ox + x * view.scale) / w) * 2 - 1, 1 - ((view.oy + y * view.scale) / h) * 2];
}
// Column-major 4×4 helpers.
export function mul(a, b) {
  const o = new Array(16).fill(0);
  for (let c = 0; c < 4; c++) for (let r = 0; r < 4; r++) for (let k = 0; k < 4; k++) o[c * 4 + r] += a[k * 4 + r] * b[c * 4 + k];
  return o;
}
export function translate(x, y, z) { return [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, x, y, z, 1]; }
export function rotation(yaw, pitch) {
  // Model space: x right, y down, z into the screen.
  const cy = Math.cos(yaw), sy = Math.sin(yaw), cp = Math.cos(pitch), sp = Math.sin(pitch);
  const ry = [cy, 0, -sy, 0, 0, 1, 0, 0, sy, 0, cy, 0, 0, 0, 0, 1];
  const rx = [1, 0, 0, 0, 0, cp, sp, 0, 0, -sp, cp, 0, 0, 0, 0, 1];
  return mul(rx, ry);
}
/** clip_from_model: rotate about the model centre ([cx, cy]), then the 2D view fit, depth into
 *  [0, 1]; also the view rotation alone (`view`) and the turn about the centre (`rot`). */
export function matrices(view, size, centre) {
  const { w, h } = size;
  const [cx, cy] = centre;
  const rot = mul(translate(cx, cy, 0), mul(rotation(view.yaw, view.pitch), translate(-cx, -cy, 0)));
  const s = view.scale;
  const ortho = [2 * s / w, 0, 0, 0, 0, -2 * s / h, 0, 0, 0, 0, 1 / 8000, 0, 2 * view.ox / w - 1, 1 - 2 * view.oy / h, 0.5, 1];
  const clip = mul(ortho, rot);
  const flip = [1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1];
  return { clip, view: mul(flip, rotation(view.yaw, view.pitch)), rot };
}
