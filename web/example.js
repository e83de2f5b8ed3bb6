// The character a newcomer sees on first load: a body, a head and four legs (two drawn behind).
function ellipse(cx, cy, rx, ry, n = 90) {
  return Array.from({ length: n }, (_, i) => {
    const a = (i / n) * 2 * Math.PI;
    return [Math.round((cx + rx * Math.cos(a)) * 10) / 10, Math.round((cy + ry * Math.sin(a)) * 10) / 10];
  });
}
function leg(x, top, w, len) {
  const pts = [];
  for (let y = top; y <= top + len; y += 4) pts.push([x, y]);
  for (let i = 1; i < 10; i++) { const a = Math.PI - (Math.PI * i) / 10; pts.push([x + w / 2 + (w / 2) * Math.cos(a), top + len + (w / 2) * Math.sin(a)]); }
  for (let y = top + len; y >= top; y -= 4) pts.push([x + w, y]);
  return pts;
}
// An open stroke round a circle, leaving a gap of ±`gapDeg` facing the body: its closing
// segment lies over the body, so the head is stitched to it.
function arc(cx, cy, r, gapDeg, n = 80) {
  const a0 = (gapDeg * Math.PI) / 180, a1 = 2 * Math.PI - a0;
  return Array.from({ length: n + 1 }, (_, i) => {
    const a = a0 + ((a1 - a0) * i) / n;
    return [Math.round((cx + r * Math.cos(a)) * 10) / 10, Math.round((cy + r * Math.sin(a)) * 10) / 10];
  });
}
export function exampleSketch() {
  return {
    parts: [
      { name: 'farBackLeg', points: leg(545, 395, 40, 150), inflation: 1 },
      { name: 'farFrontLeg', points: leg(375, 395, 40, 150), inflation: 1 },
      { name: 'body', points: ellipse(500, 350, 190, 95), inflation: 1 },
      { name: 'backLeg', points: leg(585, 400, 40, 160), inflation: 1 },
      { name: 'frontLeg', points: leg(410, 400, 40, 160), inflation: 1 },
      { name: 'head', points: arc(340, 285, 62, 25), inflation: 1 },
    ],
    pins: [],
  };
}
