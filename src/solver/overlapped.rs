//! ARAP-L frames with the two halves overlapped on two cores, as the page runs them in its two
//! workers: the depth half solves frame k while the xy half solves frame k + 1.
//!
//! Why it gives the sequential answer: with planar rotations the xy half never reads depth, so
//! xy(k + 1) does not wait for z(k), and z(k) reads only xy(k) and frame k's depth pins. Each
//! frame comes out as [`ArapL::step`] would make it, one call later, and bit for bit so when
//! the budgets are iteration counts (with a time budget each half gets the whole of it here,
//! half of it there, and so may iterate differently). The frame rate is set by the slower half
//! instead of by the sum. With full rotations xy reads the last depth, so the halves run in
//! turn (each call completes its own frame).
//!
//! Natively the depth half runs on a helper thread ([`crate::parallel::join`]); on wasm32, on
//! one core and inside [`crate::parallel::in_order`] both halves run in turn on the calling
//! thread, so a call may take both halves' budgets (the page overlaps them across its workers).

use super::{split_pins, ArapL, Budget, StepReport};
use crate::clock::Clock;
use crate::linalg::sparse_spd::SolveError;
use crate::parallel;
use glam::{DVec2, DVec3};

/// A frame whose xy is solved and whose depth is not yet.
struct InFlight {
    xy: Vec<DVec2>,
    /// Its depth pins (xyz pins only), set on the depth half when it solves this frame.
    z_pins: Vec<(u32, f64)>,
    report: StepReport,
}

/// An [`ArapL`] stepped frame by frame with its halves overlapped.
pub struct Overlapped {
    solver: ArapL,
    in_flight: Option<InFlight>,
}

impl Overlapped {
    pub fn new(solver: ArapL) -> Overlapped {
        Overlapped {
            solver,
            in_flight: None,
        }
    }

    /// Starts the frame for `pins` (vertex, xy target in model-space px, depth target for xyz
    /// pins) and completes the one before it: its report, `None` when there was none (the
    /// first call). After the call, [`Self::positions`] are the completed frame's. The report's
    /// `ms` is this call's wall time: one frame interval.
    ///
    /// Each half gets the whole `budget` (they run in the same wall-clock time), unlike
    /// [`ArapL::step`], which splits it.
    ///
    /// On an error the frame in flight is dropped: the next call starts afresh from the xy
    /// solved so far, as a first call does (its report is `None`).
    pub fn frame(
        &mut self,
        pins: &[(u32, DVec2, Option<f64>)],
        budget: Budget,
        clock: &(dyn Clock + Sync),
    ) -> Result<Option<StepReport>, SolveError> {
        let start = clock.now_ms();
        if self.solver.rest.params.full_rotations {
            self.solver.set_pins(pins)?;
            return self.solver.step(budget, clock).map(Some);
        }
        let (xy_pins, z_pins) = split_pins(pins);
        self.solver.xy.set_pins(&xy_pins)?;
        let in_flight = self.in_flight.take();
        let ArapL { xy, z, .. } = &mut self.solver;
        let depth_budget = Budget {
            ms: budget.ms,
            iterations: None,
        };
        let (completed, xy_report) = parallel::join(
            in_flight.is_some(),
            || {
                in_flight
                    .map(|f| {
                        z.set_xy(&f.xy);
                        z.set_pins(&f.z_pins)?;
                        let rz = z.step(depth_budget, clock)?;
                        // Its `ms`, the call's wall time, is set once both halves are done.
                        Ok::<_, SolveError>(StepReport::of_frame(f.report, rz, 0.0))
                    })
                    .transpose()
            },
            || xy.step(budget, clock),
        );
        let completed = completed?;
        self.in_flight = Some(InFlight {
            xy: self.solver.xy.xy.clone(),
            z_pins,
            report: xy_report?,
        });
        let ms = clock.now_ms() - start;
        Ok(completed.map(|r| StepReport { ms, ..r }))
    }

    /// Completes the frame in flight (its depth, with no time limit) and hands the solver back,
    /// every half at the last frame; the report of the frame completed here, if any (`ms`: this
    /// call's wall time).
    pub fn finish(mut self, clock: &dyn Clock) -> Result<(ArapL, Option<StepReport>), SolveError> {
        let start = clock.now_ms();
        let Some(f) = self.in_flight.take() else {
            return Ok((self.solver, None));
        };
        let z = &mut self.solver.z;
        z.set_xy(&f.xy);
        z.set_pins(&f.z_pins)?;
        let rz = z.step(Budget::ms(f64::INFINITY), clock)?;
        let report = StepReport::of_frame(f.report, rz, clock.now_ms() - start);
        Ok((self.solver, Some(report)))
    }

    /// The last completed frame's positions (model-space px): its xy with its depth.
    pub fn positions(&self) -> Vec<DVec3> {
        let z = &self.solver.z;
        z.xy.iter().zip(&z.z).map(|(p, &d)| p.extend(d)).collect()
    }

    pub fn solver(&self) -> &ArapL {
        &self.solver
    }
}
