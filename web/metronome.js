// The click track (paper §4): Web Audio clicks scheduled a little ahead on the audio clock, at
// the times the core's metronome gives (src/animation/metronome.rs) on the clock the editor
// keeps — free at the tempo before any motion exists, fitted to the master loop after. A timer,
// not the frame loop, drives it, so it keeps time while nothing moves on screen.
// The page module main.js chose (its two builds share this API): set before the first click.
let metronomeNextBeat = null;
/** Gives the metronome the page module's bindings (`metronomeNextBeat`). */
export function useMetronomeModule(mod) {
  metronomeNextBeat = mod.metronomeNextBeat;
}

const LOOKAHEAD_MS = 120;
const TICK_MS = 25;
// A fall of the audio clock's offset from the page clock larger than this (s) is a real one
// (the context was suspended, or the two clocks drifted that far apart): the offset starts
// afresh from it.
const OFFSET_RESET_S = 0.1;

export class Metronome {
  /** `clock(nowMs)` gives `[clockMs, cycleMs or NaN, bpm]` while it should click, else
   *  undefined (the editor decides); `started()` tells the editor the audio runs from now. */
  constructor(clock, started) {
    this.clock = clock;
    this.started = started;
    this.on = false;
    this.ctx = null;
    this.timer = 0;
    this.lastAt = -Infinity;   // audio time (s) of the last click scheduled
    this.offset = NaN;         // audio clock − page clock (s), see audioNow
    this.clicks = [];          // the last few: {at (ms, audio clock), index, of, periodMs}
  }

  /** Starts or stops the audio; throws with a reason when the browser cannot play it. */
  set(on) {
    if (on === this.on) return;
    this.on = on;
    clearInterval(this.timer);
    if (!on) return;
    try {
      this.ctx ??= new AudioContext();
      this.ctx.resume?.();
    } catch (err) {
      this.on = false;
      throw new Error(`this browser cannot play audio (${err.message ?? err})`);
    }
    this.started();
    this.lastAt = -Infinity;
    this.offset = NaN;
    this.timer = setInterval(() => this.schedule(), TICK_MS);
    this.schedule();
  }

  /** The audio clock (s) at page time `nowMs`. `ctx.currentTime` moves in steps — render
   *  quanta, and tens of ms where the output is a fake device (a headless browser) or the
   *  machine is busy — and is never ahead of the audio clock, so the largest offset from the
   *  page clock seen is the truest: a click's time then follows the page clock, not the steps
   *  (read straight off `currentTime`, a late step moved a free-running click 33–109 ms early). */
  audioNow(nowMs) {
    const off = this.ctx.currentTime - nowMs / 1000;
    if (!(off <= this.offset) || off < this.offset - OFFSET_RESET_S) this.offset = off;
    return nowMs / 1000 + this.offset;
  }

  schedule() {
    if (!this.on || !this.ctx) return;
    const nowMs = performance.now();
    const audioNow = this.audioNow(nowMs);
    const c = this.clock(nowMs);
    if (!c) { this.lastAt = -Infinity; return; }
    const [clockMs, cycleMs, bpm] = c;
    const [inMs, index, of, periodMs] = metronomeNextBeat(clockMs, cycleMs, bpm);
    // Scheduled early by the output latency so the click is heard on the beat (Bluetooth
    // output can add 100–200 ms).
    const latency = this.ctx.outputLatency || this.ctx.baseLatency || 0;
    if (inMs > LOOKAHEAD_MS + latency * 1000) return;
    let at = Math.max(this.ctx.currentTime, audioNow + inMs / 1000 - latency);
    const period = periodMs / 1000;
    // One click per beat: the next beat is the one a period after the last scheduled.
    if (at < this.lastAt + period * 0.5) return;
    // Locked to the last click while the clock runs smoothly (the page's clock moves in frame
    // steps and the audio clock in render quanta; neither jitter should reach the ear); a jump
    // (rewind, a new loop) re-times it.
    if (Math.abs(at - (this.lastAt + period)) < 0.03) at = this.lastAt + period;
    this.lastAt = at;
    this.click(at, index === 0);
    this.clicks.push({ at: at * 1000, index, of, periodMs });
    if (this.clicks.length > 16) this.clicks.shift();
  }

  click(at, accent) {
    const osc = this.ctx.createOscillator();
    const gain = this.ctx.createGain();
    osc.frequency.value = accent ? 1320 : 880;
    gain.gain.setValueAtTime(0.0001, at);
    gain.gain.exponentialRampToValueAtTime(accent ? 0.5 : 0.3, at + 0.002);
    gain.gain.exponentialRampToValueAtTime(0.0001, at + 0.05);
    osc.connect(gain).connect(this.ctx.destination);
    osc.start(at);
    osc.stop(at + 0.06);
  }
}
