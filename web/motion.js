// Recording and playing pin motions: a thin driver of the core's Timeline (src/animation).
// Motions live on the document's pins (`pin.motion = {samples, offset, order, speed_log2?}`,
// canvas px at 60 samples per second) so undo, autosave and files carry them; the Timeline is rebuilt from
// them after every edit.

export class Motion {
  constructor(timeline) {
    this.tl = timeline;
    this.armed = false;        // E: the next pin drag records
    this.mode = 'overwrite';   // or 'average' / 'time-scaled' (T cycles)
    this.showPins = true;      // H
    this.shift = new Map();    // pin index → [dx, dy]: a trajectory being dragged whole
    this.last = null;          // performance.now() of the previous tick
    this.clipboard = null;     // a motion as JSON (Ctrl+C / Ctrl+V)
    this.dirty = false;        // played positions changed while paused (seek, rewind, edits)
    this.revision = 0;         // bumped whenever a motion changes; keys the trajectory cache
    this.cache = new Map();    // pin index → {revision, points, gap}
  }

  /** Takes the pins' motions into the timeline; a message if one is corrupt (nothing taken). */
  load(pins) {
    try {
      this.tl.setTracks(JSON.stringify(pins.map((p) => p.motion ?? null)));
      this.dirty = true;
      this.revision++;
      return null;
    } catch (err) {
      return String(err);
    }
  }

  /** Writes the timeline's motions back onto the pins. */
  store(pins) {
    this.revision++;
    const tracks = JSON.parse(this.tl.tracksJson());
    pins.forEach((p, i) => { if (tracks[i]) p.motion = tracks[i]; else delete p.motion; });
  }

  get recording() { return this.tl.recording; }
  get playing() { return this.tl.playing; }
  set playing(on) { this.tl.playing = on; }

  /** Starts recording the given pins from where they are. `beatMs`: from now to the nearest
   *  free-running metronome beat (NaN without one), so a first loop starts on the beat. */
  begin(indices, pins, beatMs = NaN) {
    this.beatMs = beatMs;
    const at = new Float64Array(indices.flatMap((i) => pins[i].to));
    this.tl.beginRecording(new Uint32Array(indices), at, this.mode);
    this.revision++;
    this.recorded = indices;
    this.last = performance.now();
  }

  /** Drops the take in progress; the motions are as before it. */
  cancel() {
    this.tl.cancelRecording();
    this.recorded = null;
    this.armed = false;
    this.revision++;
  }

  /** Ends the recording; the error message if nothing was kept. */
  end(pins) {
    this.armed = false;
    this.revision++;
    try {
      this.tl.endRecording(this.beatMs ?? NaN);
      this.store(pins);
      return null;
    } catch (err) {
      return String(err);
    } finally {
      this.recorded = null;
    }
  }

  /** One frame: the clock moves on by wall time (recording samples the dragged pins) and every
   *  other animated pin goes to its played position. Returns whether any pin moved (playing,
   *  recording, or a seek/edit while paused) — the page then sends the targets and draws on. */
  tick(pins, now = performance.now()) {
    const dt = this.last === null ? 0 : Math.max(0, now - this.last);
    this.last = now;
    if (this.tl.recording) {
      this.tl.record(dt, new Float64Array(this.recorded.flatMap((i) => pins[i].to)));
    } else {
      this.tl.advance(dt);
    }
    const pos = this.tl.positions();
    let any = false;
    pins.forEach((p, i) => {
      if (!Number.isFinite(pos[2 * i])) return;
      const s = this.shift.get(i) ?? [0, 0];
      p.to = [pos[2 * i] + s[0], pos[2 * i + 1] + s[1]];
      any = true;
    });
    const moved = any && (this.tl.playing || this.tl.recording || this.dirty);
    this.dirty = false;
    return moved;
  }

  /** The pin's trajectory as points (shifted while dragged) and the sample not joined to the
   *  next (-1: closed). */
  trajectory(i) {
    // Fetched from the core only when the motion changed (a take being recorded changes every
    // frame); a whole-trajectory drag is applied on top.
    let c = this.cache.get(i);
    if (!c || c.revision !== this.revision || this.recorded?.includes(i)) {
      const t = this.tl.trajectory(i);
      const points = [];
      for (let k = 1; k + 1 < t.length; k += 2) points.push([t[k], t[k + 1]]);
      c = { revision: this.revision, points, gap: t.length ? t[0] : -1 };
      this.cache.set(i, c);
    }
    if (!c.points.length) return null;
    const s = this.shift.get(i);
    return { points: s ? c.points.map(([x, y]) => [x + s[0], y + s[1]]) : c.points, gap: c.gap };
  }

  /** Bakes the whole-trajectory drags into the motions. */
  commitShift(pins) {
    for (const [i, [dx, dy]] of this.shift) this.tl.translate(new Uint32Array([i]), dx, dy);
    this.shift.clear();
    this.store(pins);
  }

  get master() { return this.tl.master; }
  get cycleMs() { return this.tl.cycleMs; }
  get phase() { return this.tl.phase; }

  offset(indices, pins, samples) { this.tl.offset(new Uint32Array(indices), samples); this.store(pins); }
  /** Shifts each pin's motion by `fraction` of its own loop. */
  offsetFraction(indices, pins, fraction) {
    for (const i of indices) this.tl.offset(new Uint32Array([i]), Math.round(pins[i].motion.samples.length * fraction));
    this.store(pins);
  }
  speed(indices, pins, steps) { this.tl.changeSpeed(new Uint32Array(indices), steps); this.store(pins); }
  rotateScale(indices, pins, angle, scale) { this.tl.rotateScale(new Uint32Array(indices), angle, scale); this.store(pins); }
  rewind() { this.tl.rewind(); this.dirty = true; }
  seek(phase) { this.tl.seek(phase); this.dirty = true; }
  get timeMs() { return this.tl.timeMs; }
  /** The master clock now (ms): the last frame's, carried on by the time since while playing. */
  clockNow(now = performance.now()) {
    const moving = this.tl.recording || this.tl.playing;
    return this.tl.timeMs + (moving && this.last !== null ? now - this.last : 0);
  }
  remove(indices, pins) { const any = this.tl.remove(new Uint32Array(indices)); this.store(pins); return any; }
  copy(i) { this.clipboard = this.tl.trackJson(i) ?? null; return this.clipboard !== null; }
  paste(indices, pins) {
    if (!this.clipboard) return false;
    this.tl.paste(new Uint32Array(indices), new Float64Array(indices.flatMap((i) => pins[i].to)), this.clipboard);
    this.store(pins);
    return true;
  }
}
