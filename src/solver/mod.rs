//! The solver layer: ARAP-L (paper §3.3), as two halves that can run apart.
//!
//! - [`xy::XySolver`]: ARAP with hard pins, planar rotations by default (full 3D as an option);
//! - [`z::ZSolver`]: depth with the layering inequalities, given the latest xy;
//! - [`ArapL`]: both stepped in turn on one thread, for the command line and tests;
//! - [`overlapped::Overlapped`]: both overlapped on two cores, frame k's depth beside frame
//!   k + 1's xy, as the page's two workers run them.
//!
//! Each has `step(budget, clock) -> StepReport`. The clock is the caller's (never
//! `Instant::now()` here: it panics on wasm32). Positions are model-space px.

pub mod breathing;
pub mod depth_qp;
pub mod face_grid;
pub mod jiggle;
pub mod layer_order;
pub mod layering;
pub mod overlapped;
pub mod pin_set;
pub mod pinned;
pub mod pins;
pub mod rest;
pub mod rotations;
pub mod xy;
pub mod z;

use crate::clock::Clock;
use crate::linalg::sparse_spd::SolveError;
use crate::mesh::Model;
use glam::{DVec2, DVec3};
pub use rest::{RestModel, SolverParams};
use serde::Serialize;
use std::sync::Arc;

/// How much one step may do: a time budget (ms on the caller's clock) and optionally a fixed
/// iteration count (overriding the per-frame default).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    pub ms: f64,
    pub iterations: Option<usize>,
}

impl Budget {
    pub fn ms(ms: f64) -> Budget {
        Budget {
            ms,
            iterations: None,
        }
    }
}

/// What one step did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct StepReport {
    pub iterations: usize,
    /// Worst layering violation, margin included (px; 0 when all hold).
    pub max_violation: f64,
    pub active_constraints: usize,
    /// Numeric factorisations done during this step.
    pub numeric_factorizations: usize,
    /// Mean vertex displacement caused by the step (px).
    pub displacement: f64,
    /// The depth QP converged with every row considered.
    pub converged: bool,
    pub ms: f64,
}

impl StepReport {
    /// One frame's report from its xy and depth halves' reports, taking `ms` as its time.
    pub fn of_frame(xy: StepReport, z: StepReport, ms: f64) -> StepReport {
        StepReport {
            iterations: xy.iterations,
            max_violation: z.max_violation,
            active_constraints: z.active_constraints,
            numeric_factorizations: xy.numeric_factorizations + z.numeric_factorizations,
            displacement: xy.displacement + z.displacement,
            converged: z.converged,
            ms,
        }
    }
}

/// Pins as the two halves take them: (vertex, xy target px) for every pin, and (vertex, depth
/// target px) for the xyz pins.
pub type HalfPins = (Vec<(u32, DVec2)>, Vec<(u32, f64)>);

/// Pins (vertex, xy target, depth target for xyz pins; model-space px) split for the halves.
pub fn split_pins(pins: &[(u32, DVec2, Option<f64>)]) -> HalfPins {
    let xy = pins.iter().map(|&(v, t, _)| (v, t)).collect();
    let z = pins
        .iter()
        .filter_map(|&(v, _, z)| z.map(|z| (v, z)))
        .collect();
    (xy, z)
}

/// Milliseconds spent per solver phase, accumulated until reset (for the benchmark).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct PhaseTimes {
    pub rotation_fit: f64,
    pub rhs: f64,
    pub back_substitution: f64,
    pub correspondence: f64,
    pub active_set: f64,
    /// Easing the folds the layering made (looking for them, mostly).
    pub relief: f64,
}

/// Vertices from which the two halves are set up on two cores: each half's set-up (its numeric
/// factorisation, and the depth half's fold and layering indexes) takes about 0.6 µs a vertex
/// (quadruped, 6,410 vertices: 3.7 and 4.0 ms), starting a thread tens of µs.
const SET_UP_ALONGSIDE_FROM: usize = 1000;

/// The combined solver: each step xy then z, on the calling thread (natively [`ArapL::new`]
/// sets the two halves up on two cores).
pub struct ArapL {
    pub rest: Arc<RestModel>,
    pub xy: xy::XySolver,
    pub z: z::ZSolver,
}

impl ArapL {
    pub fn new(model: Model, params: SolverParams) -> Result<ArapL, SolveError> {
        let rest = Arc::new(RestModel::new(model, params));
        let symbolic = rest.analyse()?;
        // The halves' numeric factorisations are independent: natively the depth half's is
        // made on a second core.
        let (z, xy) = crate::parallel::join(
            rest.vertex_count() >= SET_UP_ALONGSIDE_FROM,
            || z::ZSolver::new(Arc::clone(&rest), &symbolic),
            || xy::XySolver::new(Arc::clone(&rest), &symbolic),
        );
        Ok(ArapL {
            xy: xy?,
            z: z?,
            rest,
        })
    }

    /// Pins: (vertex, target). xy targets always; z targets only for xyz pins (`Some`).
    pub fn set_pins(&mut self, pins: &[(u32, DVec2, Option<f64>)]) -> Result<(), SolveError> {
        let (xy, z) = split_pins(pins);
        self.xy.set_pins(&xy)?;
        self.z.set_pins(&z)
    }

    /// Scales each part's rest shape by `part_scales[part]` in both halves (breathing; see
    /// [`breathing::part_scales`]).
    pub fn set_part_scales(&mut self, part_scales: &[f64]) {
        self.xy.set_part_scales(part_scales);
        self.z.set_part_scales(part_scales);
    }

    /// The depth order to keep from the next step on (layer keys).
    pub fn set_layer_order(&mut self, order: layer_order::LayerOrder) {
        self.z.set_layer_order(order);
    }

    /// One frame: xy iterations, then the layering update and the depth QP.
    pub fn step(&mut self, budget: Budget, clock: &dyn Clock) -> Result<StepReport, SolveError> {
        let start = clock.now_ms();
        let rxy = self.xy.step(
            Budget {
                ms: budget.ms * 0.5,
                iterations: budget.iterations,
            },
            clock,
        )?;
        self.z.set_xy(&self.xy.xy);
        if self.rest.params.full_rotations {
            self.z.set_rotations(Some(self.xy.full_rotations()));
        }
        let remaining = (start + budget.ms - clock.now_ms()).max(0.0);
        let rz = self.z.step(
            Budget {
                ms: remaining,
                iterations: None,
            },
            clock,
        )?;
        if self.rest.params.full_rotations {
            self.xy.set_z(&self.z.z);
        }
        Ok(StepReport::of_frame(rxy, rz, clock.now_ms() - start))
    }

    /// ARAP energy of the current positions (px²): the xy half's (all three components with
    /// full rotations), plus the depth half's with planar ones. Not part of a step's report:
    /// it costs as much as a right-hand side, and no frame shown needs it.
    pub fn energy(&self) -> f64 {
        self.xy.energy()
            + if self.rest.params.full_rotations {
                0.0
            } else {
                self.z.energy()
            }
    }

    /// Phase times of both halves since the last call, then resets them.
    pub fn take_times(&mut self) -> PhaseTimes {
        let (a, b) = (
            std::mem::take(&mut self.xy.times),
            std::mem::take(&mut self.z.times),
        );
        PhaseTimes {
            rotation_fit: a.rotation_fit,
            rhs: a.rhs + b.rhs,
            back_substitution: a.back_substitution + b.back_substitution,
            correspondence: b.correspondence,
            active_set: b.active_set,
            relief: b.relief,
        }
    }

    /// Current positions (model space px).
    pub fn positions(&self) -> Vec<DVec3> {
        self.xy
            .xy
            .iter()
            .zip(&self.z.z)
            .map(|(p, &z)| p.extend(z))
            .collect()
    }

    /// The model at the current positions.
    pub fn posed_model(&self) -> Model {
        let mut m = self.rest.model.clone();
        m.positions = self.positions();
        m
    }

    /// Steps until the depth order holds and nothing moves (mean displacement below
    /// `tolerance` px), at most `max_frames`. Returns the frames taken and the last report.
    /// With no pins and planar rotations xy stays at rest (a fixed point), so only depth steps.
    pub fn settle(
        &mut self,
        max_frames: usize,
        tolerance: f64,
        clock: &dyn Clock,
    ) -> Result<(usize, StepReport), SolveError> {
        let mut last = StepReport::default();
        let depth_only = self.xy.pin_count() == 0 && !self.rest.params.full_rotations;
        for frame in 0..max_frames {
            last = if depth_only {
                self.z.step(Budget::ms(f64::INFINITY), clock)?
            } else {
                self.step(Budget::ms(f64::INFINITY), clock)?
            };
            if last.converged && last.displacement < tolerance {
                return Ok((frame + 1, last));
            }
        }
        Ok((max_frames, last))
    }
}
