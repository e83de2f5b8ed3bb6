//! The master clock, recording and playback of every pin's motion.
//!
//! Pins are named by their index in the caller's pin list; the caller hands the tracks back in
//! (`set_tracks`) whenever that list changes, so this never holds a stale pin.

use super::track::{Track, TrackError};
use super::SAMPLE_RATE_HZ;
use glam::DVec2;

/// How a new recording relates to the motions already there (reference §3.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RecordMode {
    /// The default: once a master exists, another pin's motion is written into a track of the
    /// master's length at the master's current phase, so it stays in step with it; recording
    /// longer than a cycle overwrites cyclically.
    #[default]
    Overwrite,
    /// Like overwrite, but from the second time round a slot is blended with what this
    /// recording wrote there before (¾ new, ¼ old), smoothing kinks and pops (paper §4).
    Average,
    /// The recording keeps its own length and is played stretched to the master cycle.
    TimeScaled,
}

#[derive(Debug, Clone, PartialEq)]
pub enum RecordError {
    /// Less than [`MIN_RECORDING_S`] was recorded: treated as a click; the old motions stay.
    TooShort,
    NothingToRecord,
    BadPin(usize),
}

impl std::fmt::Display for RecordError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RecordError::TooShort => write!(
                f,
                "the recording was shorter than {:.0} ms, so nothing was recorded",
                MIN_RECORDING_S * 1000.0
            ),
            RecordError::NothingToRecord => write!(f, "no pin is selected to record"),
            RecordError::BadPin(i) => write!(f, "there is no pin {i}"),
        }
    }
}

impl std::error::Error for RecordError {}

/// The clock runs over this many master cycles before it wraps, so a motion slowed to ⅛× (one
/// loop per 8 cycles) plays through and every speed meets the wrap at a whole loop.
pub const SPAN_CYCLES: f64 = 8.0;

/// Shorter recordings are clicks, not motions.
pub const MIN_RECORDING_S: f64 = 0.1;
/// Seam smoothing after a recording (reference: 5 passes over ±5 samples).
const SMOOTH_RADIUS: usize = 5;
const SMOOTH_PASSES: usize = 5;

#[derive(Debug, Clone)]
enum Writing {
    /// Free length: samples appended, one per period.
    Append { samples: Vec<Vec<DVec2>> },
    /// Into master-length tracks, starting at `start_slot`; `blend` averages later laps in.
    Phase { start_slot: usize, blend: bool },
}

#[derive(Debug, Clone)]
struct Recording {
    pins: Vec<usize>,
    /// The tracks before the recording began, restored if it is too short or cancelled.
    previous: Vec<Option<Track>>,
    writing: Writing,
    /// The cycle the clock runs at meanwhile (re-recording the master keeps the old one).
    cycle_s: Option<f64>,
    elapsed_s: f64,
    /// Samples taken so far (sample k is at `first_s` + k / rate seconds).
    taken: usize,
    /// When the first sample falls: 0 for free-length takes; for phase-aligned ones the time to
    /// the next slot boundary of the master cycle, so each sample is written to the slot whose
    /// time it was taken at (not up to a sample early).
    first_s: f64,
    last_at: Vec<DVec2>,
    order: u64,
}

#[derive(Debug, Clone, Default)]
pub struct Timeline {
    tracks: Vec<Option<Track>>,
    /// Master clock (s), kept within one cycle.
    time_s: f64,
    playing: bool,
    recording: Option<Recording>,
    /// The loop's length when nothing is recorded but some pin has keys (s).
    keyed_cycle_s: Option<f64>,
}

impl Timeline {
    /// A timeline for `pins` pins, none animated, playing (as the reference starts).
    pub fn new(pins: usize) -> Self {
        Timeline {
            tracks: vec![None; pins],
            playing: true,
            ..Default::default()
        }
    }

    /// Replaces every pin's motion (after the caller's pin list changed: an edit, undo, a file).
    /// All are checked before any is taken. A recording in progress is dropped.
    pub fn set_tracks(&mut self, tracks: Vec<Option<Track>>) -> Result<(), TrackError> {
        for t in tracks.iter().flatten() {
            t.validate()?;
        }
        let mut tracks = tracks;
        for t in tracks.iter_mut().flatten() {
            t.offset = t.offset.rem_euclid(t.len() as i64);
        }
        self.tracks = tracks;
        self.recording = None;
        self.wrap_clock();
        Ok(())
    }

    pub fn tracks(&self) -> &[Option<Track>] {
        &self.tracks
    }

    pub fn track(&self, pin: usize) -> Option<&Track> {
        self.tracks.get(pin).and_then(|t| t.as_ref())
    }

    /// The pin whose motion sets the cycle: the first recorded of those that remain (a master
    /// being re-recorded stays master).
    pub fn master(&self) -> Option<usize> {
        (0..self.tracks.len())
            .filter_map(|i| self.order_of(i).map(|o| (o, i)))
            .min()
            .map(|(_, i)| i)
    }

    fn order_of(&self, pin: usize) -> Option<u64> {
        if let Some(t) = &self.tracks[pin] {
            return Some(t.order);
        }
        let r = self.recording.as_ref()?;
        if r.pins.contains(&pin) {
            r.previous[pin].as_ref().map(|t| t.order)
        } else {
            None
        }
    }

    /// The master cycle (s), if anything is animated.
    pub fn cycle_s(&self) -> Option<f64> {
        if let Some(r) = &self.recording {
            if r.cycle_s.is_some() {
                return r.cycle_s;
            }
        }
        self.master()
            .and_then(|m| self.track(m))
            .map(|t| t.duration_s())
            .or(self.keyed_cycle_s)
    }

    /// Sets the loop's length for when no motion is recorded (s; keys alone play on it).
    pub fn set_keyed_cycle(&mut self, cycle_s: Option<f64>) {
        self.keyed_cycle_s = cycle_s.filter(|c| c.is_finite() && *c > 0.0);
        self.wrap_clock();
    }

    /// Where the clock is in the master cycle (0..1); 0 when nothing is animated.
    pub fn phase(&self) -> f64 {
        match self.cycle_s() {
            Some(c) if c > 0.0 => (self.time_s / c).rem_euclid(1.0),
            _ => 0.0,
        }
    }

    /// The clock in master cycles (it runs over several so slowed motions play through).
    pub fn cycles(&self) -> f64 {
        match self.cycle_s() {
            Some(c) if c > 0.0 => self.time_s / c,
            _ => 0.0,
        }
    }

    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    pub fn is_playing(&self) -> bool {
        self.playing
    }

    pub fn set_playing(&mut self, playing: bool) {
        self.playing = playing;
    }

    pub fn is_recording(&self) -> bool {
        self.recording.is_some()
    }

    /// The pins being recorded (the user drives them; playback leaves them alone).
    pub fn recording_pins(&self) -> &[usize] {
        self.recording.as_ref().map_or(&[], |r| &r.pins)
    }

    /// Moves the clock on by `dt_s` of wall time while playing (recording moves it on in
    /// [`Timeline::record`]). A negative or non-finite step is ignored.
    pub fn advance(&mut self, dt_s: f64) {
        if self.playing && self.recording.is_none() && dt_s.is_finite() && dt_s > 0.0 {
            self.time_s += dt_s;
            self.wrap_clock();
        }
    }

    /// Back to the start of the master cycle (every motion at its first sample, offsets aside).
    pub fn rewind(&mut self) {
        self.time_s = 0.0;
    }

    /// Puts the clock at `phase` (0..1) of the current master cycle, keeping which of the
    /// clock's cycles it is in (scrubbing; slowed motions stay where they were in their loop).
    /// Ignored without a master or while recording.
    pub fn seek(&mut self, phase: f64) {
        let Some(c) = self.cycle_s().filter(|c| *c > 0.0) else {
            return;
        };
        if self.recording.is_some() || !phase.is_finite() {
            return;
        }
        let lap = (self.time_s / c).floor();
        self.time_s = (lap + phase.clamp(0.0, 1.0 - 1e-9)) * c;
        self.wrap_clock();
    }

    fn wrap_clock(&mut self) {
        self.time_s = match self.cycle_s() {
            Some(c) if c > 0.0 => self.time_s.rem_euclid(c * SPAN_CYCLES),
            _ => 0.0,
        };
    }

    /// Every pin's played position at the clock's phase: `None` for pins without motion and for
    /// pins being recorded.
    pub fn positions(&self) -> Vec<Option<DVec2>> {
        let cycles = self.cycles();
        let recorded = self.recording_pins();
        self.tracks
            .iter()
            .enumerate()
            .map(|(i, t)| {
                t.as_ref()
                    .filter(|_| !recorded.contains(&i))
                    .map(|t| t.at_cycles(cycles))
            })
            .collect()
    }

    /// Starts recording `pins`, which are at `at` now (canvas px). Their old motions are put
    /// aside (back if the recording turns out a click).
    pub fn begin_recording(
        &mut self,
        pins: &[usize],
        at: &[DVec2],
        mode: RecordMode,
    ) -> Result<(), RecordError> {
        if pins.is_empty() || pins.len() != at.len() {
            return Err(RecordError::NothingToRecord);
        }
        if let Some(&bad) = pins.iter().find(|&&p| p >= self.tracks.len()) {
            return Err(RecordError::BadPin(bad));
        }
        self.recording = None;
        let previous = self.tracks.clone();
        let master = self.master();
        let master_len = master.and_then(|m| self.track(m)).map(|t| t.len());
        let cycle_s = self.cycle_s();
        let order = self.next_order();
        let rerecords_master = master.is_some_and(|m| pins.contains(&m));
        let mut first_s = 0.0;
        let writing = match master_len {
            Some(len) if mode != RecordMode::TimeScaled && !rerecords_master => {
                let slot = self.phase() * len as f64;
                let fraction = slot - slot.floor();
                let mut start_slot = slot.floor() as usize % len;
                if fraction > 1e-9 {
                    first_s = (1.0 - fraction) / SAMPLE_RATE_HZ;
                    start_slot = (start_slot + 1) % len;
                }
                for (&p, &a) in pins.iter().zip(at) {
                    self.tracks[p] = Some(Track::new(vec![a; len], order));
                }
                Writing::Phase {
                    start_slot,
                    blend: mode == RecordMode::Average,
                }
            }
            _ => {
                for &p in pins {
                    self.tracks[p] = None;
                }
                Writing::Append {
                    samples: vec![Vec::new(); pins.len()],
                }
            }
        };
        self.recording = Some(Recording {
            pins: pins.to_vec(),
            previous,
            writing,
            cycle_s,
            elapsed_s: 0.0,
            taken: 0,
            first_s,
            last_at: at.to_vec(),
            order,
        });
        // The first sample is where the pins are now (free-length takes).
        self.take_samples(0.0, at);
        Ok(())
    }

    /// Records `dt_s` more of wall time, at whose end the recorded pins are at `at` (canvas
    /// px, in the order given to `begin_recording`). Samples fall at fixed times and are
    /// interpolated between calls, so a slow frame leaves no hole and a fast one no duplicate.
    pub fn record(&mut self, dt_s: f64, at: &[DVec2]) {
        let Some(r) = &self.recording else { return };
        if at.len() != r.pins.len() || !dt_s.is_finite() || dt_s < 0.0 {
            return;
        }
        if at.iter().any(|p| !p.is_finite()) {
            return;
        }
        self.time_s += dt_s;
        self.take_samples(dt_s, at);
        if let Some(c) = self.cycle_s().filter(|c| *c > 0.0) {
            self.time_s = self.time_s.rem_euclid(c * SPAN_CYCLES);
        }
    }

    fn take_samples(&mut self, dt_s: f64, at: &[DVec2]) {
        let Some(r) = self.recording.as_mut() else {
            return;
        };
        let from_s = r.elapsed_s;
        r.elapsed_s += dt_s;
        loop {
            let t = r.first_s + r.taken as f64 / SAMPLE_RATE_HZ;
            if t > r.elapsed_s + 1e-9 {
                break;
            }
            let w = if dt_s > 0.0 {
                ((t - from_s) / dt_s).clamp(0.0, 1.0)
            } else {
                1.0
            };
            for (k, (&p, &a)) in r.pins.iter().zip(at).enumerate() {
                let pos = r.last_at[k].lerp(a, w);
                match &mut r.writing {
                    Writing::Append { samples } => {
                        if samples[k].len() < super::track::MAX_SAMPLES {
                            samples[k].push(pos);
                        }
                    }
                    Writing::Phase { start_slot, blend } => {
                        if let Some(track) = self.tracks[p].as_mut() {
                            let len = track.len();
                            let slot = (*start_slot + r.taken) % len;
                            let pos = if *blend && r.taken >= len {
                                0.75 * pos + 0.25 * track.sample(slot)
                            } else {
                                pos
                            };
                            track.samples[slot] = [pos.x, pos.y];
                        }
                    }
                }
            }
            r.taken += 1;
        }
        r.last_at = at.to_vec();
    }

    /// Ends the recording: the new motions are smoothed where their loop closes and kept. Too
    /// short a recording restores the motions there were before.
    pub fn end_recording(&mut self) -> Result<Vec<usize>, RecordError> {
        self.end_recording_on_beat(None)
    }

    /// As [`Timeline::end_recording`]; when the take starts a new master cycle and `beat_s` is
    /// given — the time from the take's start to the metronome beat nearest it (negative if the
    /// beat came first) — the loop is turned so that it starts on that beat, and the clock is
    /// set so that playback carries on from the release. The pose the user made on that beat
    /// is then where the loop — and the metronome's beat one, fitted to it — begins.
    pub fn end_recording_on_beat(
        &mut self,
        beat_s: Option<f64>,
    ) -> Result<Vec<usize>, RecordError> {
        let Some(r) = self.recording.take() else {
            return Err(RecordError::NothingToRecord);
        };
        if r.elapsed_s < MIN_RECORDING_S {
            self.tracks = r.previous;
            return Err(RecordError::TooShort);
        }
        match r.writing {
            Writing::Append { samples } => {
                // A first take, or the master re-recorded, starts a new cycle.
                let old_master = r
                    .previous
                    .iter()
                    .enumerate()
                    .filter_map(|(i, t)| t.as_ref().map(|t| (t.order, i)))
                    .min()
                    .map(|(_, i)| i);
                let new_cycle = old_master.is_none_or(|m| r.pins.contains(&m));
                let len = samples.first().map_or(0, |s| s.len());
                // Samples to turn by: the beat's offset, if it is within half the loop.
                let turn = match beat_s {
                    Some(b)
                        if new_cycle
                            && b.is_finite()
                            && len > 0
                            && b.abs() * SAMPLE_RATE_HZ < len as f64 / 2.0 =>
                    {
                        (b * SAMPLE_RATE_HZ).round() as i64
                    }
                    _ => 0,
                };
                for (k, &p) in r.pins.iter().enumerate() {
                    let order = r.previous[p].as_ref().map_or(r.order, |t| t.order);
                    let mut track = Track::new(samples[k].clone(), order);
                    track.smooth_around(0, SMOOTH_RADIUS, SMOOTH_PASSES);
                    let n = track.len() as i64;
                    track.samples.rotate_left(turn.rem_euclid(n) as usize);
                    track.quantize();
                    self.tracks[p] = Some(track);
                }
                if new_cycle {
                    // The release is where the take started (the loop closes there), which is
                    // sample 0 before the turn: playback carries on from it without a jump.
                    self.time_s = (-turn).rem_euclid(len.max(1) as i64) as f64 / SAMPLE_RATE_HZ;
                }
            }
            Writing::Phase { start_slot, .. } => {
                for &p in &r.pins {
                    if let Some(track) = self.tracks[p].as_mut() {
                        let len = track.len();
                        let end = (start_slot + r.taken.saturating_sub(1)) % len;
                        track.smooth_around(end, SMOOTH_RADIUS, SMOOTH_PASSES);
                        if r.taken < len {
                            track.smooth_around(start_slot, SMOOTH_RADIUS, SMOOTH_PASSES);
                        }
                        track.quantize();
                    }
                }
            }
        }
        self.wrap_clock();
        Ok(r.pins)
    }

    /// Abandons the recording; the motions are as before it.
    pub fn cancel_recording(&mut self) {
        if let Some(r) = self.recording.take() {
            self.tracks = r.previous;
        }
    }

    /// The pins' trajectory for display: the samples and, while a phase-aligned recording is
    /// writing, the slot after the write head, whose segment is not drawn (it joins new to old).
    pub fn trajectory(&self, pin: usize) -> Option<(Vec<DVec2>, Option<usize>)> {
        if let Some(r) = &self.recording {
            if let Some(k) = r.pins.iter().position(|&p| p == pin) {
                return match &r.writing {
                    Writing::Append { samples } => {
                        Some((samples[k].clone(), Some(samples[k].len().saturating_sub(1))))
                    }
                    Writing::Phase { start_slot, .. } => {
                        let t = self.track(pin)?;
                        let head = (start_slot + r.taken.saturating_sub(1)) % t.len();
                        Some((samples_of(t), Some(head)))
                    }
                };
            }
        }
        self.track(pin).map(|t| (samples_of(t), None))
    }

    /// Shifts the pins' motions by `samples` (their own sample periods).
    pub fn offset(&mut self, pins: &[usize], samples: i64) {
        for &p in pins {
            if let Some(Some(t)) = self.tracks.get_mut(p) {
                t.offset = (t.offset + samples).rem_euclid(t.len() as i64);
            }
        }
    }

    /// Doubles (`+1`) or halves (`-1`) the pins' playback speed, within ⅛× to 8×. The offset is
    /// moved with it so each pin carries on from where it is (within a sample) instead of jumping
    /// to where the new speed would have had it.
    pub fn change_speed(&mut self, pins: &[usize], steps: i32) {
        let range = super::track::SPEED_LOG2_RANGE;
        let cycles = match self.cycle_s() {
            Some(c) if c > 0.0 => self.time_s / c,
            _ => 0.0,
        };
        for &p in pins {
            if let Some(Some(t)) = self.tracks.get_mut(p) {
                let old = t.speed_log2;
                let new = (old + steps).clamp(*range.start(), *range.end());
                let n = t.len() as f64;
                let shift = (cycles * n * (2f64.powi(old) - 2f64.powi(new))).round() as i64;
                t.speed_log2 = new;
                t.offset = (t.offset + shift).rem_euclid(t.len() as i64);
            }
        }
    }

    /// The order a new motion gets: after every other (saturating; files are bounded).
    pub fn next_order(&self) -> u64 {
        self.tracks
            .iter()
            .flatten()
            .map(|t| t.order.saturating_add(1))
            .max()
            .unwrap_or(0)
    }

    /// Turns (radians, clockwise on screen) and scales the pins' trajectories about their
    /// centroids. A non-finite or non-positive scale is ignored.
    pub fn rotate_scale(&mut self, pins: &[usize], angle: f64, scale: f64) {
        if !(angle.is_finite() && scale.is_finite() && scale > 0.0) {
            return;
        }
        for &p in pins {
            if let Some(Some(t)) = self.tracks.get_mut(p) {
                t.rotate_scale(angle, scale);
            }
        }
    }

    /// Moves the pins' whole motions by `d` (canvas px).
    pub fn translate(&mut self, pins: &[usize], d: DVec2) {
        for &p in pins {
            if let Some(Some(t)) = self.tracks.get_mut(p) {
                t.translate(d);
            }
        }
    }

    /// Removes the pins' motions; whether any had one.
    pub fn remove(&mut self, pins: &[usize]) -> bool {
        let mut any = false;
        for &p in pins {
            if let Some(t) = self.tracks.get_mut(p) {
                any |= t.take().is_some();
            }
        }
        self.wrap_clock();
        any
    }

    /// Gives each pin a copy of `motion`, moved so that its first sample is where the pin is
    /// (`at`, canvas px). Pasted motions are newer than all others (never the master unless
    /// nothing else moves).
    pub fn paste(&mut self, pins: &[usize], at: &[DVec2], motion: &Track) {
        let mut order = self.next_order();
        for (&p, &a) in pins.iter().zip(at) {
            if p >= self.tracks.len() {
                continue;
            }
            let mut t = motion.clone();
            t.translate(a - t.sample(0));
            t.order = order;
            order += 1;
            self.tracks[p] = Some(t);
        }
        self.wrap_clock();
    }
}

fn samples_of(t: &Track) -> Vec<DVec2> {
    (0..t.len()).map(|i| t.sample(i)).collect()
}
