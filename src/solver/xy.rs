//! The xy half: ARAP with hard xy pins (and the attachments' xy rows, as stiff couplings in the
//! matrix). With planar rotations it does not depend on z at all; with full rotations it fits
//! rotations using the latest z it was given.

use super::pinned::PinnedSystem;
use super::pins::first_per_vertex;
use super::rest::RestModel;
use super::rotations;
use super::{Budget, PhaseTimes, StepReport};
use crate::clock::Clock;
use crate::linalg::sparse_spd::{SolveError, SpdFactor};
use glam::{DMat3, DQuat, DVec2, DVec3};
use std::sync::Arc;

/// The xy solver. Positions are model-space px.
pub struct XySolver {
    rest: Arc<RestModel>,
    system: PinnedSystem,
    /// (vertex, target xy) per pinned vertex.
    targets: Vec<(u32, DVec2)>,
    pub xy: Vec<DVec2>,
    z: Vec<f64>,
    planar: Vec<(f64, f64)>,
    full: Vec<DQuat>,
    rhs: Vec<f64>,
    iteration_ms: f64,
    pub times: PhaseTimes,
}

impl XySolver {
    /// A solver over `rest`; `symbolic` is a factor whose symbolic analysis of `rest.pattern`
    /// can be shared (the analysis is the expensive part of setting up).
    pub fn new(rest: Arc<RestModel>, symbolic: &SpdFactor) -> Result<XySolver, SolveError> {
        let n = rest.vertex_count();
        let system = PinnedSystem::new(&rest, symbolic, false)?;
        Ok(XySolver {
            xy: rest.rest.iter().map(|p| p.truncate()).collect(),
            z: rest.rest.iter().map(|p| p.z).collect(),
            planar: vec![(1.0, 0.0); n],
            full: vec![DQuat::IDENTITY; n],
            rhs: vec![0.0; 2 * n],
            rest,
            system,
            targets: Vec::new(),
            iteration_ms: 0.0,
            times: PhaseTimes::default(),
        })
    }

    /// Sets the pins: (vertex, target xy). Re-factorises (numerically) only when the set of
    /// pinned vertices changes; moving pins is free. Out-of-range vertices and non-finite
    /// targets are ignored; a vertex listed twice keeps its first target.
    pub fn set_pins(&mut self, pins: &[(u32, DVec2)]) -> Result<(), SolveError> {
        let rest = Arc::clone(&self.rest);
        let targets = first_per_vertex(pins, rest.vertex_count(), |t| t.is_finite());
        self.system.pin(&rest, targets.iter().map(|&(v, _)| v))?;
        self.targets = targets;
        Ok(())
    }

    /// The latest depth, for full 3D rotations (ignored with planar rotations).
    pub fn set_z(&mut self, z: &[f64]) {
        if z.len() == self.z.len() {
            self.z.copy_from_slice(z);
        }
    }

    pub fn pin_count(&self) -> usize {
        self.targets.len()
    }

    pub fn numeric_factorizations(&self) -> usize {
        self.system.factorizations()
    }

    /// Restores the rest pose.
    pub fn reset(&mut self) {
        self.xy = self.rest.rest.iter().map(|p| p.truncate()).collect();
        self.planar.iter_mut().for_each(|r| *r = (1.0, 0.0));
        self.full.iter_mut().for_each(|r| *r = DQuat::IDENTITY);
    }

    /// Runs up to `params.xy_iterations` local/global iterations within the budget.
    pub fn step(&mut self, budget: Budget, clock: &dyn Clock) -> Result<StepReport, SolveError> {
        let start = clock.now_ms();
        let deadline = start + budget.ms;
        let mut report = StepReport::default();
        let before = self.xy.clone();
        for _ in 0..budget.iterations.unwrap_or(self.rest.params.xy_iterations) {
            if report.iterations > 0 && clock.now_ms() + self.iteration_ms > deadline {
                break;
            }
            let t0 = clock.now_ms();
            self.local_global(clock)?;
            report.iterations += 1;
            let dt = clock.now_ms() - t0;
            self.iteration_ms = if self.iteration_ms == 0.0 {
                dt
            } else {
                0.8 * self.iteration_ms + 0.2 * dt
            };
        }
        // Energy once per step, not per iteration: it costs as much as a right-hand side.
        if report.iterations > 0 {
            report.energy = self.energy();
        }
        report.displacement = mean_displacement(&before, &self.xy);
        report.numeric_factorizations = self.system.take_new_factorizations();
        report.ms = clock.now_ms() - start;
        Ok(report)
    }

    /// One local/global iteration; returns the ARAP energy of the new positions under the
    /// rotations they were solved with (non-increasing from iteration to iteration).
    pub fn iterate(&mut self) -> Result<f64, SolveError> {
        self.iterate_timed(&crate::clock::NoClock)
    }

    /// [`Self::iterate`], adding each phase's time on `clock` to `self.times`.
    pub fn iterate_timed(&mut self, clock: &dyn Clock) -> Result<f64, SolveError> {
        self.local_global(clock)?;
        Ok(self.energy())
    }

    /// One local step and one global step, timed on `clock`.
    fn local_global(&mut self, clock: &dyn Clock) -> Result<(), SolveError> {
        let mut t = clock.now_ms();
        let mut lap = |acc: &mut f64| {
            let now = clock.now_ms();
            *acc += now - t;
            t = now;
        };
        let rest = Arc::clone(&self.rest);
        let n = rest.vertex_count();
        let full = rest.params.full_rotations;
        // Local step.
        for i in 0..n {
            let pi = rest.rest[i];
            if full {
                let gi = self.xy[i].extend(self.z[i]);
                let mut s = DMat3::ZERO;
                for (j, w) in rest.neighbours(i) {
                    let e = pi - rest.rest[j];
                    let e2 = gi - self.xy[j].extend(self.z[j]);
                    s += DMat3::from_cols(e * e2.x, e * e2.y, e * e2.z) * w;
                }
                self.full[i] = rotations::full(s.transpose(), self.full[i], 6);
            } else {
                let mut s = [0.0; 4];
                for (j, w) in rest.neighbours(i) {
                    let e = (pi - rest.rest[j]).truncate();
                    let e2 = self.xy[i] - self.xy[j];
                    s[0] += w * e.x * e2.x;
                    s[1] += w * e.x * e2.y;
                    s[2] += w * e.y * e2.x;
                    s[3] += w * e.y * e2.y;
                }
                self.planar[i] = rotations::planar(s);
            }
        }
        lap(&mut self.times.rotation_fit);
        // Global step: (L + εM) x = Σ_j (w_ij/2)(R_i + R_j) e_ij + εM x_current.
        let mut rhs = std::mem::take(&mut self.rhs);
        let (bx, by) = rhs.split_at_mut(n);
        for i in 0..n {
            let pi = rest.rest[i];
            let mut b = DVec3::ZERO;
            for (j, w) in rest.neighbours(i) {
                let e = pi - rest.rest[j];
                b += 0.5 * w * (self.rotate(i, e) + self.rotate(j, e));
            }
            bx[i] = b.x + rest.prox[i] * self.xy[i].x;
            by[i] = b.y + rest.prox[i] * self.xy[i].y;
        }
        self.system
            .eliminate(&rest, bx, self.targets.iter().map(|&(p, t)| (p, t.x)));
        self.system
            .eliminate(&rest, by, self.targets.iter().map(|&(p, t)| (p, t.y)));
        lap(&mut self.times.rhs);
        let solved = self.system.factor.solve_in_place(&mut rhs, 2);
        lap(&mut self.times.back_substitution);
        let (bx, by) = rhs.split_at(n);
        if solved.is_ok() {
            for i in 0..n {
                self.xy[i] = DVec2::new(bx[i], by[i]);
            }
        }
        self.rhs = rhs;
        solved
    }

    fn rotate(&self, i: usize, e: DVec3) -> DVec3 {
        if self.rest.params.full_rotations {
            self.full[i] * e
        } else {
            let (c, s) = self.planar[i];
            rotations::rotate_planar(c, s, e)
        }
    }

    /// ARAP energy Σ_i Σ_j w_ij |e'_ij − R_i e_ij|² over the xy components (all three with full
    /// rotations), px².
    pub fn energy(&self) -> f64 {
        let rest = &self.rest;
        let full = rest.params.full_rotations;
        let mut e_total = 0.0;
        for i in 0..rest.vertex_count() {
            for (j, w) in rest.neighbours(i) {
                let e = rest.rest[i] - rest.rest[j];
                let r = self.rotate(i, e);
                let d = if full {
                    (self.xy[i].extend(self.z[i]) - self.xy[j].extend(self.z[j])) - r
                } else {
                    (self.xy[i] - self.xy[j] - r.truncate()).extend(0.0)
                };
                e_total += w * d.length_squared();
            }
        }
        e_total
    }

    /// The rotations of the last local step, for a z solver that shares them.
    pub fn full_rotations(&self) -> &[DQuat] {
        &self.full
    }
}

/// Area-unweighted mean displacement between two position sets (px).
pub fn mean_displacement(a: &[DVec2], b: &[DVec2]) -> f64 {
    if a.is_empty() {
        return 0.0;
    }
    a.iter().zip(b).map(|(p, q)| p.distance(*q)).sum::<f64>() / a.len() as f64
}
