// The loop bar in animate mode: where the master cycle is, its beats when the metronome is on,
// and scrubbing — press or drag on it to put every motion at that point of the loop (the editor
// pauses playback while scrubbing and resumes after). The selected pins' keys sit on it as
// diamonds: drag one along the bar to move it in time, double-click it (or focus it and press
// Delete) to delete it. DOM only: the editor keeps the clock and the keys.

export class TimelineBar {
  /** `run(json)` carries out the editor's effects; `redraw()` asks for a frame. */
  constructor(el, editor, run, redraw) {
    this.el = el;
    this.editor = editor;
    this.head = el.querySelector('.head');
    this.beats = el.querySelector('.beats');
    this.label = el.querySelector('.label');
    this.beatKey = '';
    this.keys = el.querySelector('.keys');
    this.keyKey = '';
    this.keyDrag = null;
    this.scrubbing = null;
    const phaseAt = (e) => { const r = el.getBoundingClientRect(); return Math.min(1, Math.max(0, (e.clientX - r.left) / r.width)); };
    // A key: pressed, it is dragged in time (not scrubbed); the editor makes the drag one undo step.
    this.keys.addEventListener('pointerdown', (e) => {
      const k = e.target.closest('b');
      if (!k) return;
      e.stopPropagation();
      k.setPointerCapture(e.pointerId);
      this.keyDrag = { id: e.pointerId, pin: +k.dataset.pin, key: +k.dataset.key, moved: false };
    });
    this.keys.addEventListener('pointermove', (e) => {
      const d = this.keyDrag;
      if (!d || d.id !== e.pointerId) return;
      d.moved = true;
      run(editor.moveKey(d.pin, d.key, phaseAt(e), false, performance.now()));
    });
    const keyEnd = (e) => {
      const d = this.keyDrag;
      if (!d || d.id !== e.pointerId) return;
      this.keyDrag = null;
      if (d.moved) run(editor.moveKey(d.pin, d.key, phaseAt(e), true, performance.now()));
      redraw();
    };
    this.keys.addEventListener('pointerup', keyEnd);
    this.keys.addEventListener('pointercancel', keyEnd);
    this.keys.addEventListener('dblclick', (e) => {
      const k = e.target.closest('b');
      if (k) { e.stopPropagation(); run(editor.deleteKey(+k.dataset.pin, +k.dataset.key, performance.now())); redraw(); }
    });
    this.keys.addEventListener('keydown', (e) => {
      const k = e.target.closest('b');
      if (!k || (e.key !== 'Delete' && e.key !== 'Backspace')) return;
      e.preventDefault();
      e.stopPropagation();
      run(editor.deleteKey(+k.dataset.pin, +k.dataset.key, performance.now()));
      redraw();
    });
    el.addEventListener('pointerdown', (e) => {
      el.setPointerCapture(e.pointerId);
      this.scrubbing = e.pointerId;
      run(editor.scrub(phaseAt(e), false, performance.now()));
    });
    el.addEventListener('pointermove', (e) => { if (this.scrubbing === e.pointerId) run(editor.scrub(phaseAt(e), false, performance.now())); });
    const end = (e) => {
      if (this.scrubbing !== e.pointerId) return;
      this.scrubbing = null;
      run(editor.scrub(0, true, performance.now()));
      redraw();
    };
    el.addEventListener('pointerup', end);
    el.addEventListener('pointercancel', end);
    el.addEventListener('keydown', (e) => {
      // Arrow keys step a beat's worth (or a sixteenth without the metronome) when focused.
      if (e.key !== 'ArrowLeft' && e.key !== 'ArrowRight') return;
      e.preventDefault();
      e.stopPropagation();
      const m = JSON.parse(editor.motionJson());
      if (m.cycleMs === null) return;
      const step = (e.key === 'ArrowLeft' ? -1 : 1) / (m.beats || 16);
      run(editor.scrub((m.phase + step + 1) % 1, false, performance.now()));
      run(editor.scrub(0, true, performance.now()));
    });
  }

  /** Shown in animate mode once a loop exists; called every frame. */
  update() {
    const m = JSON.parse(this.editor.motionJson());
    const show = this.editor.mode === 'animate' && m.cycleMs !== null && !m.recording;
    if (this.el.hidden === show) this.el.hidden = !show;
    if (!show) return;
    this.head.style.left = `${(m.phase * 100).toFixed(2)}%`;
    this.el.setAttribute('aria-valuenow', Math.round(m.phase * 100));
    const beats = m.metronome ? m.beats : 0;
    if (`${beats}` !== this.beatKey) {
      this.beatKey = `${beats}`;
      this.beats.replaceChildren(...Array.from({ length: beats }, (_, k) => {
        const tick = document.createElement('i');
        tick.style.left = `${((k / beats) * 100).toFixed(3)}%`;
        if (k === 0) tick.className = 'one';
        return tick;
      }));
    }
    const keyKey = JSON.stringify(m.keys);
    if (keyKey !== this.keyKey) {
      this.keyKey = keyKey;
      // The diamonds are kept (moved) while their number holds, so a dragged one keeps its pointer.
      const kept = this.keys.children.length === m.keys.length ? [...this.keys.children] : null;
      const marks = m.keys.map((k, i) => {
        const b = kept ? kept[i] : document.createElement('b');
        b.style.left = `${(k.phase * 100).toFixed(3)}%`;
        b.dataset.pin = k.pin;
        b.dataset.key = k.key;
        b.tabIndex = 0;
        b.title = `Key at ${((k.phase * m.cycleMs) / 1000).toFixed(2)} s: drag to move it in time, double-click to delete`;
        return b;
      });
      if (!kept) this.keys.replaceChildren(...marks);
    }
    this.label.textContent = `${(m.cycleMs / 1000).toFixed(2)} s loop${m.playing ? '' : ' · paused'}`;
  }
}
