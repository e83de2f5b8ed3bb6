// The interchange format ("monster-mash-sketch", version 1): the document written out for files,
// autosave and the workers, and read back with messages a user can act on.

/** The document as an interchange-format file for a drawing area of `area` ({w, h}). */
export function sketchJson(doc, area) {
  return JSON.stringify({
    format: 'monster-mash-sketch', version: 1, canvas: { width: area.w, height: area.h },
    // `pressures` and `motion` are this app's additions to the interchange format (readers
    // that do not know them ignore them).
    parts: doc.parts.map((p) => ({ name: p.name, points: p.points, ...(p.inflation !== 1 ? { inflation: p.inflation } : {}), ...(p.pressures ? { pressures: p.pressures } : {}) })),
    pins: doc.pins.map((p) => ({ name: p.name, at: p.at, to: p.to, ...(p.side === 'back' ? { side: 'back' } : {}), ...(p.motion ? { motion: p.motion } : {}) })),
  });
}

/** Parses an interchange-format file; throws with a user-facing message. `checkMotions(pins)`
 *  returns why the pins' recorded motions cannot be used, or null (the core decides, so the
 *  page passes it in). */
export function parseSketch(text, checkMotions) {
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
  const bad = checkMotions(pins);
  if (bad) throw new Error(`Its recorded motions are damaged (${bad}).`);
  return { parts, pins };
}
