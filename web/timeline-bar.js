// The loop bar in animate mode: where the master cycle is, its beats when the metronome is on,
// and scrubbing — press or drag on it to put every motion at that point of the loop (the editor
// pauses playback while scrubbing and resumes after). The selected pins' keys sit on it as
// diamonds: drag one along the bar to move it in time, double-click it (or focus it and press
// Delete) to delete it. Layer keys (spans where a part passes in front of another) sit under
// them as bars: drag an end to move it, the middle to move the span, double-click (or Delete) to
// delete it. DOM only: the editor keeps the clock and the keys.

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
    this.layers = el.querySelector('.layers');
    this.layerKey = '';
    this.layerDrag = null;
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
    // A layer key's span: an end handle moves that end, the bar moves both (one undo step).
    this.layers.addEventListener('pointerdown', (e) => {
      const s = e.target.closest('s');
      if (!s) return;
      e.stopPropagation();
      s.setPointerCapture(e.pointerId);
      const which = e.target.classList.contains('from') ? 'from' : e.target.classList.contains('to') ? 'to' : 'both';
      this.layerDrag = { id: e.pointerId, index: +s.dataset.index, which, start: phaseAt(e), from: +s.dataset.from, to: +s.dataset.to, moved: false };
    });
    const layerMove = (e, end) => {
      const d = this.layerDrag;
      if (!d || d.id !== e.pointerId) return;
      const delta = phaseAt(e) - d.start;
      const from = d.which === 'to' ? undefined : (d.which === 'from' ? phaseAt(e) : d.from + delta);
      const to = d.which === 'from' ? undefined : (d.which === 'to' ? phaseAt(e) : d.to + delta);
      if (!end) d.moved = true;
      if (end) this.layerDrag = null;
      if (d.moved) run(editor.moveLayerKey(d.index, from, to, end, performance.now()));
      if (end) redraw();
    };
    this.layers.addEventListener('pointermove', (e) => layerMove(e, false));
    this.layers.addEventListener('pointerup', (e) => layerMove(e, true));
    this.layers.addEventListener('pointercancel', (e) => layerMove(e, true));
    const deleteLayer = (e) => {
      const s = e.target.closest('s');
      if (!s) return;
      e.preventDefault();
      e.stopPropagation();
      run(editor.deleteLayerKey(+s.dataset.index, performance.now()));
      redraw();
    };
    this.layers.addEventListener('dblclick', deleteLayer);
    this.layers.addEventListener('keydown', (e) => { if (e.key === 'Delete' || e.key === 'Backspace') deleteLayer(e); });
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
    const layerKey = JSON.stringify(m.layers);
    if (layerKey !== this.layerKey) {
      this.layerKey = layerKey;
      // A span that wraps round the loop's seam is drawn as two bars; the bars are rebuilt only
      // when their number changes, so a dragged one keeps its pointer.
      const pieces = m.layers.flatMap((k) => (k.to > k.from ? [[k, k.from, k.to, true, true]] : [[k, k.from, 1, true, false], [k, 0, k.to, false, true]]));
      const kept = this.layers.children.length === pieces.length ? [...this.layers.children] : null;
      const bars = pieces.map(([k, a, b, hasFrom, hasTo], i) => {
        const s = kept ? kept[i] : document.createElement('s');
        s.style.left = `${(a * 100).toFixed(3)}%`;
        s.style.width = `${((b - a) * 100).toFixed(3)}%`;
        s.dataset.index = k.index;
        s.dataset.from = k.from;
        s.dataset.to = k.to;
        s.tabIndex = 0;
        const secs = (p) => ((p * m.cycleMs) / 1000).toFixed(2);
        s.title = `${k.front} in front of ${k.behind}, ${secs(k.from)}–${secs(k.to)} s: drag the ends or the bar, double-click to delete`;
        s.replaceChildren(...[hasFrom && 'from', hasTo && 'to'].filter(Boolean).map((c) => { const h = document.createElement('i'); h.className = c; return h; }));
        return s;
      });
      if (!kept) this.layers.replaceChildren(...bars);
    }
    this.label.textContent = `${(m.cycleMs / 1000).toFixed(2)} s loop${m.playing ? '' : ' · paused'}`;
  }
}
