//! Deterministic baking of the recorded loop: the deformed mesh at fixed times over whole master
//! cycles, for exports (animated glTF, OBJ sequences, a pose at a given time).
//!
//! The interactive app steps the solver once per display frame within a 16 ms budget, so what
//! it shows depends on the machine's speed and on when frames fall. Baking instead runs the
//! solver at fixed time steps of true (motion) time and **converges every frame** (iterating
//! until a step moves the mesh less than a tolerance, or an iteration cap), on
//! [`NoClock`](crate::clock::NoClock): no wall time is read anywhere, so the same sketch and
//! parameters always give the same positions, bit for bit, on the same build.
//!
//! Steps: reconstruct, settle the depth order (no pins), bind the pins on the settled model
//! (as the app binds them where the user pressed), then simulate a **pre-roll** (by default one
//! whole loop ending where the capture starts) so the captured loop is in its steady state, not
//! the transient of pins jumping onto their tracks; then capture `frames` frames over the clip
//! and one more at its end, to measure how well the loop closes. The clip's last frame is its
//! first (the loop is closed): a player looping it shows no jump.
//!
//! Spaces and units: positions are **model space px** (canvas px, z into the screen); times
//! are **seconds of motion time** (the master clock's, 60 samples per second of recording).

use crate::animation::layer_keys::{self, LayerKey};
use crate::animation::{played, Played, Timeline, Track, TrackError};
use crate::clock::NoClock;
use crate::geometry::triangle_grid::TriangleGrid;
use crate::linalg::sparse_spd::SolveError;
use crate::mesh::Model;
use crate::reconstruct::{reconstruct, ReconstructError, ReconstructParams};
use crate::sketch::{PinSpec, Sketch};
use crate::solver::pins::{bind, pick_grid, targets, PinBinding};
use crate::solver::{ArapL, Budget, SolverParams};
use glam::{DVec2, DVec3};
use std::fmt;

/// Frame rate when none is chosen (frames per second of motion time).
pub const DEFAULT_FPS: f64 = 30.0;
/// The most frames one bake captures: 20 s at 30 fps. A longer clip is sampled at a lower rate,
/// with a warning, so memory (every frame is kept for the encoders) and time stay bounded.
pub const MAX_FRAMES: usize = 600;
/// Settling the unpinned model before binding: frames and tolerance (px), as `mm inflate`.
const SETTLE_FRAMES: usize = 60;
const SETTLE_TOLERANCE_PX: f64 = 0.01;
/// A loop whose end misses its start by more than this (px) is reported: the motion does not
/// come back to the pose it started from, so the closed loop has a visible jump.
pub const CLOSING_WARNING_PX: f64 = 0.5;

/// How to bake.
#[derive(Debug, Clone, PartialEq)]
pub struct BakeParams {
    pub reconstruct: ReconstructParams,
    pub solver: SolverParams,
    /// Frames per second of motion time. The clip keeps its exact length (whole cycles), so the
    /// frame step is the clip length over the nearest whole number of frames.
    pub fps: f64,
    /// Master cycles to capture; `None`: one whole loop of every motion (one cycle, or more
    /// when a motion is slowed and takes several cycles to come round).
    pub cycles: Option<u32>,
    /// Loops simulated before the capture starts, so it starts in the steady state.
    pub preroll_loops: u32,
    /// A frame has converged when one iteration moves the vertices less than this on average
    /// (px).
    pub tolerance_px: f64,
    /// The most xy iterations (and, separately, depth solves) one frame may take.
    pub max_iterations: usize,
    /// The most frames captured (see [`MAX_FRAMES`]).
    pub max_frames: usize,
    /// The project's tempo (beats per minute, `settings.tempo_bpm`): breathing parts breathe
    /// in beats of it (fitted to the master cycle, as the metronome clicks).
    pub tempo_bpm: f64,
}

impl Default for BakeParams {
    fn default() -> Self {
        BakeParams {
            reconstruct: ReconstructParams::default(),
            solver: SolverParams::default(),
            fps: DEFAULT_FPS,
            cycles: None,
            preroll_loops: 1,
            tolerance_px: 0.01,
            max_iterations: 200,
            max_frames: MAX_FRAMES,
            tempo_bpm: crate::formats::project::DEFAULT_BPM,
        }
    }
}

/// Why nothing was baked.
#[derive(Debug, Clone, PartialEq)]
pub enum BakeError {
    /// A loop was asked for but no pin has a recorded motion.
    NoMotion,
    /// A recorded motion cannot be played.
    BadMotion {
        pin: String,
        error: TrackError,
    },
    /// No pin could be bound to the surface (each message says why).
    NoPinBound(Vec<String>),
    /// A parameter is out of range (the message names it).
    BadParameter(String),
    Reconstruct(ReconstructError),
    Solve(SolveError),
    /// The caller's progress callback asked to stop.
    Cancelled,
}

impl fmt::Display for BakeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BakeError::NoMotion => write!(
                f,
                "nothing moves: no pin has a recorded motion and no part breathes (record one in \
                 Animate: press E and drag a pin; or give a part breathing)"
            ),
            BakeError::BadMotion { pin, error } => {
                write!(f, "the motion of pin \"{pin}\" cannot be played: {error}")
            }
            BakeError::NoPinBound(why) => {
                write!(f, "no pin could be bound to the model ({})", why.join("; "))
            }
            BakeError::BadParameter(m) => write!(f, "{m}"),
            BakeError::Reconstruct(e) => write!(f, "the model could not be built: {e}"),
            BakeError::Solve(e) => write!(f, "the solver failed while baking: {e}"),
            BakeError::Cancelled => write!(f, "the export was cancelled"),
        }
    }
}

impl std::error::Error for BakeError {}

impl From<SolveError> for BakeError {
    fn from(e: SolveError) -> Self {
        BakeError::Solve(e)
    }
}

/// How far a bake is, for a progress bar: `done` of `total` solver frames (pre-roll included).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    pub done: usize,
    pub total: usize,
}

impl Progress {
    /// 0..=1.
    pub fn fraction(&self) -> f64 {
        if self.total == 0 {
            1.0
        } else {
            self.done as f64 / self.total as f64
        }
    }
}

/// A pin as baked: where it holds the surface, and what it follows.
#[derive(Debug, Clone, PartialEq)]
pub struct BakedPin {
    /// Index in the sketch's pin list.
    pub index: usize,
    pub name: String,
    pub binding: PinBinding,
    /// Its recorded motion (canvas px), if any; otherwise it is held at `held_at`.
    pub motion: Option<Track>,
    /// Where a pin without motion is held (canvas px): its `to`, else where it was bound.
    pub held_at: DVec2,
}

/// Solver effort over a bake.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct BakeStats {
    /// Solver frames run (pre-roll, capture and the closing check).
    pub solver_frames: usize,
    /// xy iterations over all frames, and the most one frame took.
    pub xy_iterations: usize,
    pub max_xy_iterations: usize,
    /// Depth solves over all frames.
    pub depth_solves: usize,
    /// Frames that hit the iteration cap before converging.
    pub unconverged_frames: usize,
}

/// A baked loop.
#[derive(Debug, Clone)]
pub struct BakedClip {
    /// Topology, parts and surfaces; positions are the settled rest pose (what the export
    /// space is centred on, so a pose exported alone lands where the clip has it).
    pub model: Model,
    /// `frames.len()` = frame count + 1: positions (model px) at `times_s`; the last is a copy
    /// of the first (the loop closed).
    pub frames: Vec<Vec<DVec3>>,
    /// Motion time of each frame from the clip's start (s): `k · duration_s / (frames − 1)`.
    pub times_s: Vec<f64>,
    /// The clip's length (s): whole master cycles.
    pub duration_s: f64,
    /// The master cycle (s).
    pub cycle_s: f64,
    /// Master cycles in the clip.
    pub cycles: u32,
    /// The frame rate actually used (frames over duration).
    pub fps: f64,
    pub pins: Vec<BakedPin>,
    /// Largest distance (px) between the simulated pose at the clip's end and its first frame:
    /// how far the loop is from closing by itself (the clip closes it by repeating frame 0).
    pub closing_gap_px: f64,
    pub stats: BakeStats,
    /// Things the user should know (pins not bound, a subsampled clip, an open loop…).
    pub warnings: Vec<String>,
}

impl BakedClip {
    /// Frames in the loop, not counting the closing copy of the first.
    pub fn frame_count(&self) -> usize {
        self.frames.len().saturating_sub(1)
    }

    /// The model posed at frame `k` (clamped to the last).
    pub fn frame_model(&self, k: usize) -> Model {
        let mut m = self.model.clone();
        if let Some(p) = self.frames.get(k.min(self.frames.len().saturating_sub(1))) {
            m.positions = p.clone();
        }
        m
    }
}

/// A single baked pose.
#[derive(Debug, Clone)]
pub struct BakedPose {
    /// The model at the pose (model px).
    pub model: Model,
    /// The settled rest pose's positions (model px), which the export space is centred on.
    pub rest_positions: Vec<DVec3>,
    pub time_s: f64,
    pub pins: Vec<BakedPin>,
    pub stats: BakeStats,
    pub warnings: Vec<String>,
}

/// A bake in progress, one solver frame per [`Baker::advance`], so a worker can report
/// progress and take a Cancel message between frames. [`bake_loop`] and [`bake_pose`] drive it
/// with a callback instead.
pub struct Baker {
    solver: ArapL,
    settled: Model,
    pins: Vec<BakedPin>,
    /// Motion time of every solver frame, in order; frames from `capture_from` on are kept.
    schedule: Vec<f64>,
    capture_from: usize,
    /// Frames to keep (the rest of the schedule after them is the closing check).
    capture_count: usize,
    next: usize,
    cycle_s: f64,
    captured: Vec<Vec<DVec3>>,
    closing: Option<Vec<DVec3>>,
    params: BakeParams,
    stats: BakeStats,
    warnings: Vec<String>,
    duration_s: f64,
    cycles: u32,
    /// xy of the last two frames, for the warm start.
    history: Vec<Vec<DVec2>>,
    /// Every pin of the sketch and its recorded motion: bound or not, a pin's motion may carry
    /// the pins riding on it.
    all_pins: Vec<PinSpec>,
    tracks: Vec<Option<Track>>,
    /// The beat breathing parts count in (s), when a part breathes.
    breath_beat_s: Option<f64>,
    /// The sketch's layer keys (depth order that follows the loop).
    layer_keys: Vec<LayerKey>,
    /// Jiggling parts' springs (committed after each frame), the xy shown with their lags,
    /// and the frame the capture starts at when the springs settle into the loop there.
    jiggle: Option<crate::solver::jiggle::BakedSprings>,
    jiggled_xy: Option<Vec<DVec2>>,
    jiggle_settle_at: Option<usize>,
}

/// Depth solves allowed per frame (the QP warm-starts, so a second carries on from the first).
const MAX_DEPTH_SOLVES: usize = 8;

/// A sketch's model built, settled and bound: the slow first part of every bake. It depends on
/// the sketch and on the model's parameters (reconstruction, solver, tempo), not on the bake's
/// own (frame rate, cycles, pre-roll, tolerance, time), so the app builds it while the user is
/// still choosing an export's options. Everything is deterministic, so a bake started from it
/// gives the same file, bit for bit, as one started from the sketch.
pub struct Prepared {
    baker: Baker,
    sketch: Sketch,
}

impl Prepared {
    pub fn new(sketch: &Sketch, params: &BakeParams) -> Result<Prepared, BakeError> {
        check_params(params)?;
        Ok(Prepared {
            baker: Baker::prepare(sketch, params)?,
            sketch: sketch.clone(),
        })
    }

    /// Whether a bake of `sketch` with `params` may start from this: the same sketch and the
    /// same model parameters.
    pub fn fits(&self, sketch: &Sketch, params: &BakeParams) -> bool {
        self.same_model_params(params) && self.sketch == *sketch
    }

    fn same_model_params(&self, params: &BakeParams) -> bool {
        let made = &self.baker.params;
        made.reconstruct == params.reconstruct
            && made.solver == params.solver
            && made.tempo_bpm == params.tempo_bpm
    }

    /// Takes the bake's own parameters (after checking that the model's are the ones it was
    /// built with).
    fn into_baker(self, params: &BakeParams) -> Result<(Baker, Sketch), BakeError> {
        check_params(params)?;
        if !self.same_model_params(params) {
            return Err(BakeError::BadParameter(
                "the model was prepared with other reconstruction, solver or tempo settings".into(),
            ));
        }
        let mut b = self.baker;
        b.params = params.clone();
        Ok((b, self.sketch))
    }
}

impl Baker {
    /// Builds the model, settles it and binds the pins, ready to bake the loop (`BakeError::
    /// NoMotion` when nothing moves).
    pub fn new_loop(sketch: &Sketch, params: &BakeParams) -> Result<Baker, BakeError> {
        Baker::loop_from(Prepared::new(sketch, params)?, params)
    }

    /// [`Baker::new_loop`] from a model already prepared.
    pub fn loop_from(prepared: Prepared, params: &BakeParams) -> Result<Baker, BakeError> {
        let (mut b, sketch) = prepared.into_baker(params)?;
        let sketch = &sketch;
        let cycle_s = b.cycle_s;
        if cycle_s <= 0.0 {
            return Err(BakeError::NoMotion);
        }
        // One loop of every motion: a motion slowed to 1/2^k of normal speed comes round every
        // 2^k cycles.
        let slowest = b
            .tracks
            .iter()
            .flatten()
            .map(|t| t.speed_log2.min(0).unsigned_abs())
            .max()
            .unwrap_or(0);
        let loop_cycles = 1u32 << slowest.min(3);
        let cycles = params.cycles.unwrap_or(loop_cycles);
        if let Some(breath) = b
            .breath_beat_s
            .and_then(|beat| crate::solver::breathing::loop_s(&b.settled, beat))
        {
            let laps = cycles as f64 * cycle_s / breath;
            if (laps - laps.round()).abs() > 1e-6 {
                b.warnings.push(format!(
                    "the breathing ({breath:.2} s a round) does not fit the clip of {:.2} s a \
                     whole number of times, so it jumps where the clip loops (give breaths a \
                     number of beats that divides the loop's)",
                    cycles as f64 * cycle_s
                ));
            }
        }
        if !cycles.is_multiple_of(loop_cycles) {
            b.warnings.push(format!(
                "a slowed motion comes round every {loop_cycles} cycles, so a clip of {cycles} \
                 does not loop seamlessly (use --cycles {loop_cycles})"
            ));
        }
        let duration_s = cycles as f64 * cycle_s;
        let wanted = (duration_s * params.fps).round().max(1.0) as usize;
        let frames = wanted.min(params.max_frames.max(1));
        if frames < wanted {
            b.warnings.push(format!(
                "the clip is {duration_s:.2} s long: sampled at {:.2} fps instead of {} to keep \
                 it to {frames} frames",
                frames as f64 / duration_s,
                params.fps
            ));
        }
        let step = duration_s / frames as f64;
        let preroll_s = params.preroll_loops as f64 * loop_cycles as f64 * cycle_s;
        // Bounded like the capture (a slowed motion's loop can be 8 clips long).
        let preroll = ((preroll_s / step).round() as usize).min(params.max_frames.max(1));
        // Pre-roll frames, the captured frames, and one more at the clip's end.
        b.schedule = (0..preroll + frames + 1)
            .map(|k| (k as f64 - preroll as f64) * step)
            .collect();
        b.capture_from = preroll;
        b.capture_count = frames;
        b.duration_s = duration_s;
        b.cycles = cycles;
        // Jiggle: the springs settle into the loop (of every motion) as the capture starts.
        let loop_frames = (loop_cycles as f64 * cycle_s / step).round() as usize;
        b.jiggle = crate::solver::jiggle::BakedSprings::new(&b.solver.rest, sketch, loop_frames);
        b.jiggle_settle_at = Some(preroll);
        Ok(b)
    }

    /// Builds the model, settles it and binds the pins, ready to bake the pose at `time_s` of
    /// motion time (after a pre-roll of whole loops ending there). Without motions it is the
    /// model with the pins held where they are.
    pub fn new_pose(sketch: &Sketch, params: &BakeParams, time_s: f64) -> Result<Baker, BakeError> {
        Baker::pose_from(Prepared::new(sketch, params)?, params, time_s)
    }

    /// [`Baker::new_pose`] from a model already prepared.
    pub fn pose_from(
        prepared: Prepared,
        params: &BakeParams,
        time_s: f64,
    ) -> Result<Baker, BakeError> {
        if !time_s.is_finite() {
            return Err(BakeError::BadParameter(format!(
                "the time must be a finite number of seconds, not {time_s}"
            )));
        }
        let (mut b, sketch) = prepared.into_baker(params)?;
        let sketch = &sketch;
        let step = 1.0 / params.fps;
        let preroll = if b.cycle_s > 0.0 {
            ((params.preroll_loops as f64 * b.cycle_s / step).round() as usize)
                .min(params.max_frames.max(1))
        } else {
            0
        };
        b.schedule = (0..=preroll)
            .map(|k| time_s - (preroll - k) as f64 * step)
            .collect();
        b.capture_from = preroll;
        b.capture_count = 1;
        b.duration_s = 0.0;
        // Jiggle: warmed up over the pre-roll (no loop to settle into).
        b.jiggle = crate::solver::jiggle::BakedSprings::new(&b.solver.rest, sketch, 0);
        Ok(b)
    }

    fn prepare(sketch: &Sketch, params: &BakeParams) -> Result<Baker, BakeError> {
        let pin_name = |i: usize| {
            sketch.pins[i]
                .name
                .clone()
                .unwrap_or_else(|| format!("pin-{i}"))
        };
        let mut timeline = Timeline::new(sketch.pins.len());
        let tracks: Vec<Option<Track>> = sketch.pins.iter().map(|p| p.motion.clone()).collect();
        for (i, t) in tracks.iter().enumerate() {
            if let Some(t) = t {
                t.validate().map_err(|error| BakeError::BadMotion {
                    pin: pin_name(i),
                    error,
                })?;
            }
        }
        timeline
            .set_tracks(tracks.clone())
            .map_err(|error| BakeError::BadMotion {
                pin: "?".into(),
                error,
            })?;
        timeline.set_keyed_cycle(played::keyed_loop_s(&sketch.pins, sketch.loop_s));
        let cycle_s = timeline.cycle_s().unwrap_or(0.0);
        let rec =
            reconstruct(sketch, &params.reconstruct, &NoClock).map_err(BakeError::Reconstruct)?;
        let mut warnings: Vec<String> = rec
            .warnings
            .iter()
            .map(|w| format!("part \"{}\" ({}): {}", w.part, w.index, w.message))
            .collect();
        let mut solver = ArapL::new(rec.model, params.solver)?;
        solver.settle(SETTLE_FRAMES, SETTLE_TOLERANCE_PX, &NoClock)?;
        let settled = solver.posed_model();
        let grid: TriangleGrid = pick_grid(&settled);
        let mut pins = Vec::new();
        let mut unbound = Vec::new();
        for (i, spec) in sketch.pins.iter().enumerate() {
            match bind(&settled, &grid, spec) {
                Ok(binding) => pins.push(BakedPin {
                    index: i,
                    name: pin_name(i),
                    binding,
                    motion: timeline.track(i).cloned(),
                    held_at: spec.to.unwrap_or(binding.point.truncate()),
                }),
                Err(e) => {
                    let m = format!("pin \"{}\" not bound: {e}", pin_name(i));
                    unbound.push(m.clone());
                    warnings.push(m);
                }
            }
        }
        if pins.is_empty() && !sketch.pins.is_empty() {
            return Err(BakeError::NoPinBound(unbound));
        }
        // The cycle counts only motions of pins that hold the surface.
        let play = Played {
            pins: &sketch.pins,
            tracks: &tracks,
            cycle_s,
            recording: &[],
        };
        let cycle_s = if pins.iter().any(|p| play.is_animated(p.index)) {
            cycle_s
        } else {
            0.0
        };
        // Breathing counts in beats of the loop; with no motion its own round is the loop.
        let breathes = crate::solver::breathing::breathes(&settled);
        let breath_beat_s = breathes.then(|| {
            crate::sketch::breathing::beat_s(params.tempo_bpm, (cycle_s > 0.0).then_some(cycle_s))
        });
        let cycle_s = match breath_beat_s {
            Some(beat) if cycle_s <= 0.0 => {
                crate::solver::breathing::loop_s(&settled, beat).unwrap_or(0.0)
            }
            _ => cycle_s,
        };
        Ok(Baker {
            solver,
            settled,
            pins,
            schedule: Vec::new(),
            capture_from: 0,
            capture_count: 0,
            next: 0,
            cycle_s,
            captured: Vec::new(),
            closing: None,
            params: params.clone(),
            stats: BakeStats::default(),
            warnings,
            duration_s: 0.0,
            cycles: 0,
            history: Vec::new(),
            all_pins: sketch.pins.clone(),
            tracks,
            breath_beat_s,
            layer_keys: sketch.layer_keys.clone(),
            jiggle: None,
            jiggled_xy: None,
            jiggle_settle_at: None,
        })
    }

    pub fn progress(&self) -> Progress {
        Progress {
            done: self.next,
            total: self.schedule.len(),
        }
    }

    pub fn is_done(&self) -> bool {
        self.next >= self.schedule.len()
    }

    /// The pins' xy targets at motion time `t_s` (canvas px).
    fn pin_targets(&self, t_s: f64) -> Vec<(PinBinding, Option<DVec2>)> {
        let cycles = if self.cycle_s > 0.0 {
            t_s / self.cycle_s
        } else {
            0.0
        };
        let play = Played {
            pins: &self.all_pins,
            tracks: &self.tracks,
            cycle_s: self.cycle_s,
            recording: &[],
        };
        self.pins
            .iter()
            .map(|p| {
                (
                    p.binding,
                    Some(play.at(p.index, cycles).unwrap_or(p.held_at)),
                )
            })
            .collect()
    }

    /// Runs the next solver frame; `Ok(true)` once every frame is done.
    pub fn advance(&mut self) -> Result<bool, BakeError> {
        let Some(&t) = self.schedule.get(self.next) else {
            return Ok(true);
        };
        let (vt, _) = targets(&self.solver.rest.model, &self.pin_targets(t));
        self.solver.set_pins(&vt)?;
        if let Some(beat) = self.breath_beat_s {
            let scales = crate::solver::breathing::part_scales(&self.settled, t, beat);
            self.solver.set_part_scales(&scales);
        }
        if !self.layer_keys.is_empty() {
            let parts = &self.settled.parts;
            let order = layer_keys::order_at(&self.layer_keys, t, self.cycle_s, |name| {
                parts.iter().position(|p| p.name == name).map(|i| i as u32)
            });
            self.solver.set_layer_order(order);
        }
        // The pre-roll only needs xy to reach its steady state (planar rotations: depth does
        // not feed back into xy); depth is solved from the first captured frame on.
        self.converge(self.next + 1 >= self.capture_from)?;
        if self.next >= self.capture_from {
            let mut p = self.solver.positions();
            if let Some(xy) = &self.jiggled_xy {
                for (q, j) in p.iter_mut().zip(xy) {
                    (q.x, q.y) = (j.x, j.y);
                }
            }
            if self.captured.len() < self.capture_count {
                self.captured.push(p);
            } else {
                self.closing = Some(p);
            }
        }
        self.next += 1;
        Ok(self.is_done())
    }

    /// Iterates the current frame to convergence. xy: local/global iterations until one moves
    /// the vertices less than the tolerance on average (checked after every iteration: checking
    /// after pairs took 8 % more iterations on the quadruped's walk, 604 against 558). Depth: solves until the QP converges (one, nearly always: depth's
    /// proximal weight is tiny, so one solve reaches the constrained optimum; a second changes
    /// it by < 0.001 px on the quadruped). With planar rotations xy does not depend on depth, so
    /// one pass suffices and `with_depth: false` (the pre-roll) skips depth altogether; full
    /// rotations couple the halves, so passes repeat until neither moves.
    fn converge(&mut self, with_depth: bool) -> Result<(), BakeError> {
        let cap = self.params.max_iterations.max(1);
        let tol = self.params.tolerance_px;
        let full = self.solver.rest.params.full_rotations;
        let with_depth = with_depth || full;
        // Warm start: the previous two frames extrapolated (frames are evenly spaced), which
        // cuts the iterations a frame needs about threefold on smooth motions.
        if let [.., a, b] = self.history.as_slice() {
            self.solver.xy.xy = b.iter().zip(a).map(|(b, a)| 2.0 * *b - *a).collect();
        }
        let mut frame_xy = 0;
        let mut converged = false;
        let mut jiggle_next = None;
        for _pass in 0..if full { 8 } else { 1 } {
            let mut xy_iters = 0;
            let mut xy_ok = false;
            let mut xy_moved = 0.0;
            while xy_iters < cap {
                let moved = self.solver.xy.iterate_for_displacement(1)?;
                xy_iters += 1;
                xy_moved += moved;
                if moved < tol {
                    xy_ok = true;
                    break;
                }
            }
            frame_xy += xy_iters;
            converged = xy_ok;
            // Jiggle: the lags go between the halves, so depth and layering see them.
            let jiggled = self.jiggle.as_ref().map(|j| {
                let dt = match self.next {
                    0 => 0.0,
                    k => self
                        .schedule
                        .get(k)
                        .zip(self.schedule.get(k - 1))
                        .map_or(0.0, |(a, b)| a - b),
                };
                let settle = self.jiggle_settle_at == Some(self.next);
                j.frame(&self.solver.rest.rest_xy, &self.solver.xy.xy, dt, settle)
            });
            if let Some((xy, next)) = jiggled {
                self.jiggled_xy = Some(xy);
                jiggle_next = Some(next);
            }
            if !with_depth {
                break;
            }
            self.solver
                .z
                .set_xy(self.jiggled_xy.as_deref().unwrap_or(&self.solver.xy.xy));
            if full {
                self.solver
                    .z
                    .set_rotations(Some(self.solver.xy.full_rotations()));
            }
            let mut z_ok = false;
            let mut z_moved = 0.0;
            for _ in 0..cap.min(MAX_DEPTH_SOLVES) {
                let r = self.solver.z.step(Budget::ms(f64::INFINITY), &NoClock)?;
                self.stats.depth_solves += 1;
                z_moved += r.displacement;
                if r.converged {
                    z_ok = true;
                    break;
                }
            }
            converged &= z_ok;
            if !full {
                break;
            }
            self.solver.xy.set_z(&self.solver.z.z);
            if converged && xy_moved < tol && z_moved < tol {
                break;
            }
        }
        if jiggle_next.is_some() {
            self.jiggle = jiggle_next;
        }
        if self.history.len() == 2 {
            self.history.remove(0);
        }
        self.history.push(self.solver.xy.xy.clone());
        self.stats.solver_frames += 1;
        self.stats.xy_iterations += frame_xy;
        self.stats.max_xy_iterations = self.stats.max_xy_iterations.max(frame_xy);
        if !converged {
            self.stats.unconverged_frames += 1;
        }
        Ok(())
    }

    /// The baked loop (call once [`Baker::advance`] has returned `true`).
    pub fn finish_loop(mut self) -> Result<BakedClip, BakeError> {
        while !self.is_done() {
            self.advance()?;
        }
        let mut frames = std::mem::take(&mut self.captured);
        let first = frames.first().cloned().unwrap_or_default();
        let closing_gap_px = self
            .closing
            .as_ref()
            .map(|c| {
                c.iter()
                    .zip(&first)
                    .map(|(a, b)| a.distance(*b))
                    .fold(0.0, f64::max)
            })
            .unwrap_or(0.0);
        if closing_gap_px > CLOSING_WARNING_PX {
            self.warnings.push(format!(
                "the loop does not come back to its first pose by itself (it misses by {:.1} px): \
                 it is closed with a jump",
                closing_gap_px
            ));
        }
        frames.push(first);
        let n = frames.len() - 1;
        self.add_convergence_warning();
        Ok(BakedClip {
            times_s: (0..=n)
                .map(|k| k as f64 * self.duration_s / n.max(1) as f64)
                .collect(),
            frames,
            duration_s: self.duration_s,
            cycle_s: self.cycle_s,
            cycles: self.cycles,
            fps: n as f64 / self.duration_s.max(f64::MIN_POSITIVE),
            model: self.settled,
            pins: self.pins,
            closing_gap_px,
            stats: self.stats,
            warnings: self.warnings,
        })
    }

    /// The baked pose (for a baker made by [`Baker::new_pose`]).
    pub fn finish_pose(mut self) -> Result<BakedPose, BakeError> {
        while !self.is_done() {
            self.advance()?;
        }
        self.add_convergence_warning();
        let mut model = self.settled.clone();
        if let Some(p) = self.captured.pop() {
            model.positions = p;
        }
        Ok(BakedPose {
            model,
            rest_positions: self.settled.positions,
            time_s: self.schedule.last().copied().unwrap_or(0.0),
            pins: self.pins,
            stats: self.stats,
            warnings: self.warnings,
        })
    }

    fn add_convergence_warning(&mut self) {
        if self.stats.unconverged_frames > 0 {
            self.warnings.push(format!(
                "{} of {} frames did not converge within {} iterations",
                self.stats.unconverged_frames, self.stats.solver_frames, self.params.max_iterations
            ));
        }
    }
}

fn check_params(p: &BakeParams) -> Result<(), BakeError> {
    if !(p.fps.is_finite() && p.fps > 0.0 && p.fps <= 240.0) {
        return Err(BakeError::BadParameter(format!(
            "the frame rate must be between 0 and 240 fps, not {}",
            p.fps
        )));
    }
    if p.cycles == Some(0) || p.cycles.is_some_and(|c| c > 64) {
        return Err(BakeError::BadParameter(
            "the number of cycles must be between 1 and 64".into(),
        ));
    }
    if !(p.tolerance_px.is_finite() && p.tolerance_px > 0.0) {
        return Err(BakeError::BadParameter(
            "the convergence tolerance must be a positive number of px".into(),
        ));
    }
    if !(p.tempo_bpm.is_finite() && crate::animation::metronome::BPM_RANGE.contains(&p.tempo_bpm)) {
        return Err(BakeError::BadParameter(format!(
            "the tempo must be between {} and {} bpm, not {}",
            crate::animation::metronome::BPM_RANGE.start(),
            crate::animation::metronome::BPM_RANGE.end(),
            p.tempo_bpm
        )));
    }
    if p.preroll_loops > 8 {
        return Err(BakeError::BadParameter(
            "the pre-roll must be at most 8 loops".into(),
        ));
    }
    Ok(())
}

/// Bakes the loop of `sketch`'s recorded motions. `on_progress` is called after every solver
/// frame; returning `false` cancels ([`BakeError::Cancelled`]).
pub fn bake_loop(
    sketch: &Sketch,
    params: &BakeParams,
    on_progress: &mut dyn FnMut(Progress) -> bool,
) -> Result<BakedClip, BakeError> {
    let mut b = Baker::new_loop(sketch, params)?;
    drive(&mut b, on_progress)?;
    b.finish_loop()
}

/// Bakes the pose at `time_s` of motion time (s from the start of the master cycle).
pub fn bake_pose(
    sketch: &Sketch,
    params: &BakeParams,
    time_s: f64,
    on_progress: &mut dyn FnMut(Progress) -> bool,
) -> Result<BakedPose, BakeError> {
    let mut b = Baker::new_pose(sketch, params, time_s)?;
    drive(&mut b, on_progress)?;
    b.finish_pose()
}

fn drive(b: &mut Baker, on_progress: &mut dyn FnMut(Progress) -> bool) -> Result<(), BakeError> {
    if !on_progress(b.progress()) {
        return Err(BakeError::Cancelled);
    }
    while !b.advance()? {
        if !on_progress(b.progress()) {
            return Err(BakeError::Cancelled);
        }
    }
    on_progress(b.progress());
    Ok(())
}
