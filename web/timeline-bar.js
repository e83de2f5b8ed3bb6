// The loop bar in animate mode: where the master cycle is, its beats when the metronome is on,
// and scrubbing — press or drag on it to put every motion at that point of the loop (playback
// pauses while scrubbing and resumes after if it was playing).
import { metronomeNextBeat } from '../dist/pkg/monster_mash.js';

export class TimelineBar {
  constructor(el, motion, metronome, onChange) {
    this.el = el;
    this.motion = motion;
    this.metronome = metronome;
    this.onChange = onChange;
    this.head = el.querySelector('.head');
    this.beats = el.querySelector('.beats');
    this.label = el.querySelector('.label');
    this.beatKey = '';
    this.scrub = null;
    el.addEventListener('pointerdown', (e) => {
      el.setPointerCapture(e.pointerId);
      this.scrub = { id: e.pointerId, wasPlaying: motion.playing };
      motion.playing = false;
      this.seekTo(e);
    });
    el.addEventListener('pointermove', (e) => { if (this.scrub?.id === e.pointerId) this.seekTo(e); });
    const end = (e) => {
      if (this.scrub?.id !== e.pointerId) return;
      motion.playing = this.scrub.wasPlaying;
      motion.last = null;
      this.scrub = null;
      this.onChange();
    };
    el.addEventListener('pointerup', end);
    el.addEventListener('pointercancel', end);
    el.addEventListener('keydown', (e) => {
      // Arrow keys step a beat's worth (or a sixteenth without the metronome) when focused.
      if (e.key !== 'ArrowLeft' && e.key !== 'ArrowRight') return;
      e.preventDefault();
      e.stopPropagation();
      const step = 1 / this.beatCount() * (e.key === 'ArrowLeft' ? -1 : 1);
      motion.seek((motion.phase + step + 1) % 1);
      this.onChange();
    });
  }

  beatCount() {
    const cycle = this.motion.cycleMs;
    return this.metronome.on && Number.isFinite(cycle) ? metronomeNextBeat(0, cycle, this.metronome.bpm)[2] : 16;
  }

  seekTo(e) {
    const r = this.el.getBoundingClientRect();
    this.motion.seek(Math.min(1, Math.max(0, (e.clientX - r.left) / r.width)));
    this.onChange();
  }

  /** Shown in animate mode once a loop exists; called every frame. */
  update(mode) {
    const cycle = this.motion.cycleMs;
    const show = mode === 'animate' && Number.isFinite(cycle) && !this.motion.recording;
    if (this.el.hidden === show) this.el.hidden = !show;
    if (!show) return;
    const phase = this.motion.phase;
    this.head.style.left = `${(phase * 100).toFixed(2)}%`;
    this.el.setAttribute('aria-valuenow', Math.round(phase * 100));
    const beats = this.metronome.on ? this.beatCount() : 0;
    const key = `${beats}`;
    if (key !== this.beatKey) {
      this.beatKey = key;
      this.beats.innerHTML = Array.from({ length: beats }, (_, k) => `<i style="left:${((k / beats) * 100).toFixed(3)}%"${k === 0 ? ' class="one"' : ''}></i>`).join('');
    }
    this.label.textContent = `${(cycle / 1000).toFixed(2)} s loop${this.motion.playing ? '' : ' · paused'}`;
  }
}
