// The part panel: thickness, stiffness, breathing and jiggle of the selected parts. The editor decides what it
// shows (the toolbar state's `part`) and makes one undo step of each slider gesture; the page
// only shows it and hands the slider's values over (`input` while dragging, `change` at the end).

const $ = (id) => document.getElementById(id);

/** Stiffness slider position (log10, −1 … 1) from a stiffness (0.1 … 10), and back. */
const stiffnessFromSlider = (x) => Math.round(10 ** x * 1000) / 1000;
const sliderFromStiffness = (k) => Math.log10(k);

export function attachPartPanel(editor, run, now) {
  const send = (property, value, end) => { const e = editor(); if (e) run(e.partProperty(property, value, end, now())); };
  const thickness = $('part-thickness');
  const stiffness = $('part-stiffness');
  thickness.addEventListener('input', () => send('thickness', Number(thickness.value), false));
  thickness.addEventListener('change', () => send('thickness', Number(thickness.value), true));
  stiffness.addEventListener('input', () => send('stiffness', stiffnessFromSlider(Number(stiffness.value)), false));
  stiffness.addEventListener('change', () => send('stiffness', stiffnessFromSlider(Number(stiffness.value)), true));
  const breathing = $('part-breathing');
  const beats = $('part-breath-beats');
  breathing.addEventListener('input', () => send('breathingAmplitude', Number(breathing.value), false));
  breathing.addEventListener('change', () => send('breathingAmplitude', Number(breathing.value), true));
  // A typed number is one step; Enter or Esc hands the keyboard back to the shortcuts.
  beats.addEventListener('change', () => send('breathingBeats', Number(beats.value), true));
  beats.addEventListener('keydown', (e) => { if (e.key === 'Enter' || e.key === 'Escape') beats.blur(); });
  // Jiggle: on/off is one step; each slider gesture is one (and turns it on).
  const jiggle = $('part-jiggle');
  // A click is one step, and hands the keyboard back to the shortcuts (3 for Animate, …).
  jiggle.addEventListener('change', () => { send('jiggle', jiggle.checked ? 1 : 0, true); jiggle.blur(); });
  for (const [id, property] of [['part-jiggle-stiffness', 'jiggleStiffness'], ['part-jiggle-damping', 'jiggleDamping']]) {
    const slider = $(id);
    slider.addEventListener('input', () => send(property, Number(slider.value), false));
    slider.addEventListener('change', () => send(property, Number(slider.value), true));
  }
}

/** The jiggle spring's natural frequency (Hz) at a stiffness (0–1): 1 Hz · 12^s, as sketch/jiggle.rs. */
const jiggleHz = (s) => 12 ** s;

/** Shows the toolbar state's part panel (`t.part`), or hides it. */
export function syncPartPanel(t) {
  const panel = $('part-panel');
  const p = t.part;
  panel.hidden = !p;
  if (!p) return;
  $('part-name').textContent = p.count > 1 ? `${p.name} and ${p.count - 1} more` : p.name;
  $('part-color').style.background = p.color;
  const thickness = $('part-thickness');
  const stiffness = $('part-stiffness');
  [thickness.min, thickness.max] = p.thicknessRange.map(String);
  [stiffness.min, stiffness.max] = p.stiffnessRange.map((k) => String(sliderFromStiffness(k)));
  // A slider being dragged keeps its own position (the editor may have brought it in range).
  if (document.activeElement !== thickness) thickness.value = String(p.thickness);
  if (document.activeElement !== stiffness) stiffness.value = String(sliderFromStiffness(p.stiffness));
  const breathing = $('part-breathing');
  const beats = $('part-breath-beats');
  [breathing.min, breathing.max] = p.breathingAmplitudeRange.map(String);
  [beats.min, beats.max] = p.breathingBeatsRange.map(String);
  if (document.activeElement !== breathing) breathing.value = String(p.breathingAmplitude);
  if (document.activeElement !== beats) beats.value = String(p.breathingBeats);
  $('part-breathing-value').textContent = p.breathingAmplitude > 0 ? `±${Math.round(p.breathingAmplitude * 100)} %` : 'off';
  const jiggle = $('part-jiggle');
  const springiness = $('part-jiggle-stiffness');
  const damping = $('part-jiggle-damping');
  jiggle.checked = p.jiggle;
  [springiness.min, springiness.max] = p.jiggleStiffnessRange.map(String);
  [damping.min, damping.max] = p.jiggleDampingRange.map(String);
  if (document.activeElement !== springiness) springiness.value = String(p.jiggleStiffness);
  if (document.activeElement !== damping) damping.value = String(p.jiggleDamping);
  $('part-jiggle-stiffness-value').textContent = `${jiggleHz(p.jiggleStiffness).toFixed(1)} Hz`;
  $('part-jiggle-damping-value').textContent = p.jiggleDamping.toFixed(2);
  $('part-thickness-value').textContent = p.thickness.toFixed(2);
  $('part-stiffness-value').textContent = p.stiffness < 1 ? p.stiffness.toFixed(2) : p.stiffness.toFixed(1);
}
