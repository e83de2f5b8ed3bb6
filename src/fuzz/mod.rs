//! Fuzzing the modeling core: seeded generators of plausible characters ([`characters`]) and
//! of hostile sketch files ([`hostile`]), and the check that says what became of one case
//! ([`Outcome`]). `mm fuzz` runs them by the thousand; the test suite runs a few thousand at a
//! low density.
//!
//! Every case is generated from one `u64` seed alone, so a failure reported with its seed is
//! reproduced by `mm fuzz --count 1 --seed SEED`.

pub mod characters;
pub mod hostile;

use crate::clock::Clock;
use crate::mesh::topology::analyze;
use crate::reconstruct::{reconstruct, ReconstructError, ReconstructParams};
use crate::sketch::Sketch;

/// splitmix64: small, fast, and every seed (0 included) gives a good stream.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed ^ 0x6A09_E667_F3BC_C908)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    /// Uniform integer in lo..=hi.
    pub fn int(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.next_u64() % (hi - lo + 1) as u64) as usize
    }
    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    /// Roughly normal (sum of uniforms), mean 0, deviation `sd`.
    pub fn normal(&mut self, sd: f64) -> f64 {
        (self.unit() + self.unit() + self.unit() + self.unit() - 2.0) * sd * 1.732
    }
}

/// What became of one case.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// A clean model with no warning.
    Model,
    /// A clean model with per-part warnings.
    Warnings(usize),
    /// A clear refusal (file or sketch), with its text.
    Message(String),
    /// Something that must never happen: the reason.
    Failure(String),
}

/// Models `sketch` and checks the result: every model closed, oriented, manifold and finite.
/// `body`: the sketch is a generated character whose part `body` every model must contain;
/// for it no model at all is a failure too.
pub fn check_sketch(
    sketch: &Sketch,
    params: &ReconstructParams,
    body: Option<usize>,
    clock: &dyn Clock,
) -> Outcome {
    check_sketch_then(sketch, params, body, clock, &mut |_| {})
}

/// [`check_sketch`], handing the model (when there is one) to `inspect` first, so a caller
/// measuring it (`mm fuzz --crease`) does not build it again.
pub fn check_sketch_then(
    sketch: &Sketch,
    params: &ReconstructParams,
    body: Option<usize>,
    clock: &dyn Clock,
    inspect: &mut dyn FnMut(&crate::mesh::Model),
) -> Outcome {
    match reconstruct(sketch, params, clock) {
        Ok(rec) => {
            let m = &rec.model;
            inspect(m);
            if let Some(p) = m.positions.iter().find(|p| !p.is_finite()) {
                return Outcome::Failure(format!("non-finite vertex {p}"));
            }
            let topo = analyze(m.vertex_count(), &m.faces);
            if !topo.is_clean() || topo.unreferenced_vertices > 0 {
                return Outcome::Failure(format!("model not clean: {topo:?}"));
            }
            if let Some(b) = body {
                if !m.vertex_part.iter().any(|&p| p as usize == b) {
                    let why: Vec<&str> = rec
                        .warnings
                        .iter()
                        .filter(|w| w.index == b)
                        .map(|w| w.message.as_str())
                        .collect();
                    return Outcome::Failure(format!(
                        "the body is missing from the model: {why:?}"
                    ));
                }
            }
            if rec.warnings.is_empty() {
                Outcome::Model
            } else {
                Outcome::Warnings(rec.warnings.len())
            }
        }
        Err(e) => {
            let text = e.to_string();
            if body.is_some() || matches!(e, ReconstructError::Solve(_)) {
                Outcome::Failure(text)
            } else {
                Outcome::Message(text)
            }
        }
    }
}

/// Parses and models a sketch file's text (hostile input: refusals are expected).
/// Plays every pin of a file that was accepted at a few times of its loop (recorded motions,
/// keys and parents as the page and the bake play them): each is finite or not animated.
fn check_playback(sketch: &crate::sketch::Sketch) -> Option<String> {
    use crate::animation::{played, Played, Timeline};
    let mut timeline = Timeline::new(sketch.pins.len());
    let tracks: Vec<_> = sketch.pins.iter().map(|p| p.motion.clone()).collect();
    if let Err(e) = timeline.set_tracks(tracks.clone()) {
        return Some(format!(
            "a file accepted with motions the timeline refuses: {e}"
        ));
    }
    timeline.set_keyed_cycle(played::keyed_loop_s(&sketch.pins, sketch.loop_s));
    let play = Played {
        pins: &sketch.pins,
        tracks: &tracks,
        cycle_s: timeline.cycle_s().unwrap_or(0.0),
        recording: &[],
    };
    for i in 0..sketch.pins.len() {
        for c in [0.0, 0.37, 0.999, 5.5] {
            if let Some(p) = play.at(i, c) {
                if !p.is_finite() {
                    return Some(format!("pin {i} plays a non-finite target at {c} cycles"));
                }
            }
        }
    }
    None
}

pub fn check_file(text: &str, params: &ReconstructParams, clock: &dyn Clock) -> Outcome {
    match crate::sketch::format::parse(text) {
        Ok(sketch) => match check_playback(&sketch) {
            Some(why) => Outcome::Failure(why),
            None => check_sketch(&sketch, params, None, clock),
        },
        Err(e) => {
            let m = e.to_string();
            if m.is_empty() {
                Outcome::Failure("a refusal with no message".into())
            } else {
                Outcome::Message(m)
            }
        }
    }
}
