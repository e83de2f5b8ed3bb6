//! Recording and playing the pins' motions: the editor's driver of the core's [`Timeline`].
//! Motions live on the document's pins (`PinSpec::motion`), so undo, autosave and files carry
//! them; the timeline is handed them again after every change of the pin list. Pins are named
//! by their index in that list (a take in progress ends before any edit renumbers them).

use crate::animation::played;
use crate::animation::{
    Key, Played, RecordError, RecordMode, Timeline, Track, TrackError, SAMPLE_RATE_HZ,
};
use crate::sketch::PinSpec;
use glam::DVec2;
use std::cell::RefCell;
use std::collections::HashMap;

#[derive(Debug, Clone)]
pub struct Motion {
    pub timeline: Timeline,
    /// The next pin drag records (`E`).
    pub armed: bool,
    /// Pin index → offset of a trajectory being dragged whole (canvas px).
    pub shift: HashMap<usize, DVec2>,
    /// The host time of the previous tick (ms).
    last_ms: Option<f64>,
    /// A copied motion (`Ctrl+C`).
    pub clipboard: Option<Track>,
    /// Played positions changed while paused (a seek, a rewind, an edit): the pins move once.
    dirty: bool,
    /// Bumped whenever a motion changes (trajectories are cached on it).
    pub revision: u64,
    /// The pins of the take in progress.
    pub recorded: Vec<usize>,
    /// From the take's start to the nearest free-running metronome beat (s).
    beat_s: Option<f64>,
    /// The sketch's loop for keys alone (s), as last loaded.
    loop_s: Option<f64>,
    /// Keyed and riding pins' paths as last sampled (the overlay draws them every frame).
    trajectories: RefCell<TrajectoryCache>,
}

/// The paths of pins with keys or a parent, sampled over one loop: sampling one walks its keys
/// and its parents at every 60 Hz step, so a frame that only plays (or only redraws) takes the
/// path sampled before. Each entry keeps what its path was sampled from and is sampled again
/// when any of it differs.
#[derive(Debug, Clone, Default)]
struct TrajectoryCache {
    /// Pin index → (what it was sampled from, the path; `None` where the pin plays nothing).
    entries: HashMap<usize, (TrajectoryInputs, Option<Vec<DVec2>>)>,
    /// Paths sampled so far (tests count them).
    samplings: u64,
}

/// What a keyed or riding pin's played path depends on. Recorded motions change only through
/// [`Motion`]'s methods, which bump `revision`; keys and parents live on the document's pins
/// and are compared as they are (an edit of them that forgot to [`Motion::touch`] still shows).
#[derive(Debug, Clone, PartialEq)]
struct TrajectoryInputs {
    revision: u64,
    cycle_s: Option<f64>,
    recording: Vec<usize>,
    /// The pin and its parents, nearest first: index, parent, keys, whether it has a motion.
    chain: Vec<(usize, Option<usize>, Vec<Key>, bool)>,
    /// Where a riding pin with no motion of its own is held (its path starts there).
    held: Option<DVec2>,
}

impl Default for Motion {
    fn default() -> Self {
        Motion {
            timeline: Timeline::new(0),
            armed: false,
            shift: HashMap::new(),
            last_ms: None,
            clipboard: None,
            dirty: false,
            revision: 0,
            recorded: Vec::new(),
            beat_s: None,
            loop_s: None,
            trajectories: RefCell::default(),
        }
    }
}

impl Motion {
    /// Takes the pins' motions into the timeline; all or nothing. `loop_s`: the sketch's loop
    /// for keys alone (s).
    pub fn load(&mut self, pins: &[PinSpec], loop_s: Option<f64>) -> Result<(), TrackError> {
        self.timeline
            .set_tracks(pins.iter().map(|p| p.motion.clone()).collect())?;
        self.loop_s = loop_s;
        self.timeline
            .set_keyed_cycle(played::keyed_loop_s(pins, loop_s));
        self.recorded.clear();
        self.dirty = true;
        self.revision += 1;
        Ok(())
    }

    /// The pins' keys changed (a key dragged): they are played again from the next tick, and
    /// the loop of keys takes its new length.
    pub fn touch(&mut self) {
        self.dirty = true;
        self.revision += 1;
    }

    /// After an edit of keys: the loop of keys takes the length they need.
    pub fn load_keys(&mut self, pins: &[PinSpec]) {
        self.timeline
            .set_keyed_cycle(played::keyed_loop_s(pins, self.loop_s));
        self.touch();
    }

    /// Writes the timeline's motions back onto the pins.
    pub fn store(&mut self, pins: &mut [PinSpec]) {
        self.revision += 1;
        for (p, t) in pins.iter_mut().zip(self.timeline.tracks()) {
            p.motion = t.clone();
        }
    }

    pub fn is_recording(&self) -> bool {
        self.timeline.is_recording()
    }

    pub fn is_playing(&self) -> bool {
        self.timeline.is_playing()
    }

    pub fn set_playing(&mut self, on: bool) {
        self.timeline.set_playing(on);
        self.last_ms = None;
    }

    /// The clock restarts from the next tick (a pause in ticking is not played through).
    pub fn restart_clock(&mut self) {
        self.last_ms = None;
    }

    /// Starts recording `indices` from where they are now. `beat_s`: from now to the nearest
    /// free-running metronome beat, so a first loop starts on the beat.
    pub fn begin(
        &mut self,
        indices: &[usize],
        pins: &[PinSpec],
        mode: RecordMode,
        beat_s: Option<f64>,
        now_ms: f64,
    ) -> Result<(), RecordError> {
        let at: Vec<DVec2> = indices
            .iter()
            .filter_map(|&i| pins.get(i).map(|p| p.to.unwrap_or(p.at)))
            .collect();
        self.timeline.begin_recording(indices, &at, mode)?;
        self.beat_s = beat_s;
        self.recorded = indices.to_vec();
        self.revision += 1;
        self.last_ms = Some(now_ms);
        Ok(())
    }

    /// Drops the take in progress; the motions are as before it.
    pub fn cancel(&mut self) {
        self.timeline.cancel_recording();
        self.recorded.clear();
        self.armed = false;
        self.revision += 1;
    }

    /// Ends the take and keeps it on the pins; an error says why nothing was kept.
    pub fn end(&mut self, pins: &mut [PinSpec]) -> Result<(), RecordError> {
        self.armed = false;
        self.recorded.clear();
        let r = self.timeline.end_recording_on_beat(self.beat_s.take());
        self.store(pins);
        let taken = r?;
        // A parented pin was dragged where it was seen, its parents' carry included: it keeps
        // the motion relative to them.
        let carried: Vec<usize> = taken
            .into_iter()
            .filter(|&i| pins.get(i).is_some_and(|p| p.parent.is_some()))
            .collect();
        if !carried.is_empty() {
            let played = self.played(pins);
            let own: Vec<(usize, Track)> = carried
                .iter()
                .filter_map(|&i| {
                    let mut m = pins[i].motion.clone()?;
                    let per_cycle = m.len() as f64 * 2f64.powi(m.speed_log2);
                    for (k, s) in m.samples.iter_mut().enumerate() {
                        let cycles = (k as f64 - m.offset as f64) / per_cycle;
                        let d = played.carry(i, cycles);
                        *s = [s[0] - d.x, s[1] - d.y];
                    }
                    m.quantize();
                    Some((i, m))
                })
                .collect();
            for (i, m) in own {
                pins[i].motion = Some(m);
            }
            // Finite samples moved by finite carries: the timeline takes them (a refusal would
            // leave it holding the take as seen, which still plays).
            let _ = self.load(pins, self.loop_s);
        }
        Ok(())
    }

    /// One frame at host time `now_ms`: the clock moves on by wall time (a take samples the
    /// dragged pins) and every other animated pin goes to its played position. Whether any pin
    /// moved (playing, recording, or once after a seek or edit while paused).
    pub fn tick(&mut self, pins: &mut [PinSpec], now_ms: f64) -> bool {
        let dt = self.last_ms.map_or(0.0, |l| (now_ms - l).max(0.0));
        self.last_ms = Some(now_ms);
        if self.timeline.is_recording() {
            let at: Vec<DVec2> = self
                .recorded
                .iter()
                .filter_map(|&i| pins.get(i).map(|p| p.to.unwrap_or(p.at)))
                .collect();
            self.timeline.record(dt / 1000.0, &at);
        } else {
            self.timeline.advance(dt / 1000.0);
        }
        let mut any = false;
        let played = self.played_at(pins, self.timeline.cycles());
        for (i, (p, pos)) in pins.iter_mut().zip(played).enumerate() {
            if let Some(pos) = pos {
                p.to = Some(pos + self.shift.get(&i).copied().unwrap_or(DVec2::ZERO));
                any = true;
            }
        }
        let moved = any && (self.timeline.is_playing() || self.is_recording() || self.dirty);
        self.dirty = false;
        moved
    }

    /// What plays the pins now.
    pub fn played<'a>(&'a self, pins: &'a [PinSpec]) -> Played<'a> {
        Played {
            pins,
            tracks: self.timeline.tracks(),
            cycle_s: self.timeline.cycle_s().unwrap_or(0.0),
            recording: self.timeline.recording_pins(),
        }
    }

    /// Every pin's played target at `cycles` (canvas px); `None` where a pin is not animated.
    pub fn played_at(&self, pins: &[PinSpec], cycles: f64) -> Vec<Option<DVec2>> {
        let played = self.played(pins);
        (0..pins.len()).map(|i| played.at(i, cycles)).collect()
    }

    /// Pin `i`'s trajectory as drawn (shifted while dragged) and the sample not joined to the
    /// next (`None`: a closed loop). A pin with keys or carried by a parent shows the path it
    /// plays over one loop (sampled once until what it plays changes).
    pub fn trajectory(&self, i: usize, pins: &[PinSpec]) -> Option<(Vec<DVec2>, Option<usize>)> {
        let plain = pins
            .get(i)
            .is_some_and(|p| p.keys.is_empty() && p.parent.is_none());
        let (mut points, gap) = if plain || self.recorded.contains(&i) {
            self.timeline.trajectory(i)?
        } else {
            (self.played_trajectory(i, pins)?, None)
        };
        if let Some(s) = self.shift.get(&i) {
            for p in &mut points {
                *p += *s;
            }
        }
        Some((points, gap))
    }

    /// The path pin `i` plays over one loop, from the cache when nothing it depends on changed.
    fn played_trajectory(&self, i: usize, pins: &[PinSpec]) -> Option<Vec<DVec2>> {
        let inputs = self.trajectory_inputs(i, pins);
        let mut cache = self.trajectories.borrow_mut();
        if let Some((was, path)) = cache.entries.get(&i) {
            if *was == inputs {
                return path.clone();
            }
        }
        let path = self.sample_played(i, pins);
        cache.samplings += 1;
        cache.entries.insert(i, (inputs, path.clone()));
        path
    }

    /// Samples the path pin `i` plays over one loop at 60 Hz (at most 2,000 points).
    fn sample_played(&self, i: usize, pins: &[PinSpec]) -> Option<Vec<DVec2>> {
        let played = self.played(pins);
        let n = ((played.cycle_s * SAMPLE_RATE_HZ).round() as usize).clamp(1, 2_000);
        (0..n).map(|k| played.at(i, k as f64 / n as f64)).collect()
    }

    fn trajectory_inputs(&self, i: usize, pins: &[PinSpec]) -> TrajectoryInputs {
        let mut chain = Vec::new();
        let mut at = Some(i);
        while let Some(k) = at.filter(|&k| chain.len() <= pins.len() && k < pins.len()) {
            let p = &pins[k];
            chain.push((k, p.parent, p.keys.clone(), p.motion.is_some()));
            at = p.parent.filter(|&a| a != i);
        }
        // Only a riding pin that plays nothing of its own starts where it is held.
        let own_motion = self.timeline.tracks().get(i).is_some_and(Option::is_some);
        let held = pins
            .get(i)
            .filter(|p| p.parent.is_some() && p.keys.is_empty() && !own_motion)
            .map(|p| p.to.unwrap_or(p.at));
        TrajectoryInputs {
            revision: self.revision,
            cycle_s: self.timeline.cycle_s(),
            recording: self.timeline.recording_pins().to_vec(),
            chain,
            held,
        }
    }

    /// Keyed and riding paths sampled so far.
    #[cfg(test)]
    fn trajectory_samplings(&self) -> u64 {
        self.trajectories.borrow().samplings
    }

    /// Bakes the whole-trajectory drags into the motions.
    pub fn commit_shift(&mut self, pins: &mut [PinSpec]) {
        for (&i, &d) in &self.shift {
            self.timeline.translate(&[i], d);
        }
        self.shift.clear();
        self.store(pins);
    }

    pub fn rewind(&mut self) {
        self.timeline.rewind();
        self.dirty = true;
        self.last_ms = None;
    }

    pub fn seek(&mut self, phase: f64) {
        self.timeline.seek(phase);
        self.dirty = true;
    }

    /// The master clock at host time `now_ms` (ms): the last tick's, carried on by the time
    /// since while it runs.
    pub fn clock_ms(&self, now_ms: f64) -> f64 {
        let moving = self.timeline.is_recording() || self.timeline.is_playing();
        let since = match self.last_ms {
            Some(l) if moving => (now_ms - l).max(0.0),
            _ => 0.0,
        };
        self.timeline.time_s() * 1000.0 + since
    }

    pub fn cycle_ms(&self) -> Option<f64> {
        self.timeline.cycle_s().map(|c| c * 1000.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// Pin 0 records a circle; pin 1 rides on it with keys of its own.
    fn pins() -> Vec<PinSpec> {
        let circle = (0..90)
            .map(|k| {
                let a = k as f64 / 90.0 * TAU;
                DVec2::new(100.0 + 20.0 * a.cos(), 100.0 + 20.0 * a.sin())
            })
            .collect();
        let mut parent = PinSpec::at(DVec2::new(120.0, 100.0));
        parent.motion = Some(Track::new(circle, 0));
        let mut child = PinSpec::at(DVec2::new(200.0, 100.0));
        child.parent = Some(0);
        child.keys = vec![
            Key::new(0.0, DVec2::new(200.0, 100.0)),
            Key::new(0.5, DVec2::new(210.0, 80.0)),
            Key::new(1.0, DVec2::new(190.0, 90.0)),
        ];
        vec![parent, child]
    }

    fn fresh(pins: &[PinSpec]) -> Option<(Vec<DVec2>, Option<usize>)> {
        let mut m = Motion::default();
        m.load(pins, None).expect("loads");
        m.trajectory(1, pins)
    }

    #[test]
    fn a_riding_keyed_path_is_sampled_once_while_it_plays_and_again_after_an_edit() {
        let mut pins = pins();
        let mut m = Motion::default();
        m.load(&pins, None).expect("loads");
        m.set_playing(true);
        let first = m.trajectory(1, &pins).expect("a path");
        assert_eq!(first.0.len(), 90, "a 1.5 s loop sampled at 60 Hz");
        assert_eq!(m.trajectory_samplings(), 1);
        // Frames that only play (the pins' targets move every one) take the same path.
        for f in 0..30 {
            m.tick(&mut pins, 16.0 * f as f64);
            assert_eq!(m.trajectory(1, &pins), Some(first.clone()));
        }
        assert_eq!(m.trajectory_samplings(), 1, "no frame sampled it again");
        assert_eq!(Some(first), fresh(&pins));

        // A key moved (as a drag does: the keys change, then the motion is touched).
        pins[1].keys[1].to = [230.0, 60.0];
        m.touch();
        let moved = m.trajectory(1, &pins);
        assert_eq!(m.trajectory_samplings(), 2);
        assert_eq!(moved, fresh(&pins), "the cached path is the fresh one");
        // A key changed with no touch is seen too.
        pins[1].keys.push(Key::new(1.25, DVec2::new(180.0, 120.0)));
        let keyed = m.trajectory(1, &pins);
        assert_eq!(m.trajectory_samplings(), 3);
        assert_eq!(keyed, fresh(&pins));
        assert_ne!(keyed, moved);
        // The parent's motion edited (reloaded, as every edit of motions is).
        if let Some(t) = pins[0].motion.as_mut() {
            for s in &mut t.samples {
                s[1] += 0.5 * (s[0] - 100.0);
            }
        }
        m.load(&pins, None).expect("loads");
        let carried = m.trajectory(1, &pins);
        assert_eq!(carried, fresh(&pins));
        assert_ne!(carried, keyed);
        // Freed from its parent: the path is its keys alone.
        pins[1].parent = None;
        m.touch();
        assert_eq!(m.trajectory(1, &pins), fresh(&pins));
        let samplings = m.trajectory_samplings();
        m.trajectory(1, &pins);
        assert_eq!(
            m.trajectory_samplings(),
            samplings,
            "reused when nothing changed"
        );
    }
}
