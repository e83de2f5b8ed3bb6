// The loop bar in animate mode: where the master cycle is, its beats when the metronome is on,
// and scrubbing — press or drag on it to put every motion at that point of the loop (the editor
// pauses playback while scrubbing and resumes after). DOM only: the editor keeps the clock.

export class TimelineBar {
  /** `run(json)` carries out the editor's effects; `redraw()` asks for a frame. */
  constructor(el, editor, run, redraw) {
    this.el = el;
    this.editor = editor;
    this.head = el.querySelector('.head');
    this.beats = el.querySelector('.beats');
    this.label = el.querySelector('.label');
    this.beatKey = '';
    this.scrubbing = null;
    const phaseAt = (e) => { const r = el.getBoundingClientRect(); return Math.min(1, Math.max(0, (e.clientX - r.left) / r.width)); };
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
    this.label.textContent = `${(m.cycleMs / 1000).toFixed(2)} s loop${m.playing ? '' : ' · paused'}`;
  }
}
