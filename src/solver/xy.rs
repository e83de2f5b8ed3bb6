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

/// Each edge of `rest`'s adjacency once, with its weighted rest edge from the lower end.
fn rest_edges_once(rest: &RestModel) -> Vec<(u32, u32, DVec2)> {
    let mut out = Vec::with_capacity(rest.adj.len() / 2);
    for i in 0..rest.vertex_count() {
        for k in rest.adj_ptr[i] as usize..rest.adj_ptr[i + 1] as usize {
            let j = rest.adj[k];
            if j as usize > i {
                out.push((i as u32, j, rest.weighted_edge[k]));
            }
        }
    }
    out
}

/// The proximity term's share of the right-hand side, εM_i x_i, added to each vertex's (x, y).
fn add_proximity(rhs: &mut [[f64; 2]], xy: &[DVec2], prox: &[f64]) {
    for ((r, p), &prox) in rhs.iter_mut().zip(xy).zip(prox) {
        r[0] += prox * p.x;
        r[1] += prox * p.y;
    }
}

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
    /// Right-hand side, xy interleaved by vertex (then the solution).
    rhs: Vec<f64>,
    /// Solve workspace and the positions before a step (kept to avoid allocating per frame).
    work: Vec<f64>,
    before: Vec<DVec2>,
    iteration_ms: f64,
    pub times: PhaseTimes,
    /// Breathing: the factor on each rest edge vector (per adjacency entry) and the rest
    /// sums built with it; `None` at rest size.
    breath: Option<(Vec<f64>, Vec<DVec2>)>,
    /// Each edge once, `(i, j, w_ij e_ij)` with `i < j` (e_ij the rest edge i − j): the planar
    /// fit's two sums (`e·d` and `e×d`) are the same for an edge at either end (both vectors
    /// change sign), so at rest size each edge's are made once and added to both.
    edges: Vec<(u32, u32, DVec2)>,
    /// Per vertex the planar fit's sums (Σ e·d, Σ e×d).
    fit_sums: Vec<DVec2>,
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
            work: Vec::new(),
            before: Vec::with_capacity(n),
            system,
            targets: Vec::new(),
            iteration_ms: 0.0,
            times: PhaseTimes::default(),
            breath: None,
            edges: rest_edges_once(&rest),
            fit_sums: vec![DVec2::ZERO; n],
            rest,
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

    /// Each part's rest shape scaled by `part_scales[part]` (breathing; 1 = as built, one
    /// factor per model part, missing ones 1): the rest edge vectors the ARAP energy keeps
    /// are scaled from now on. Costs one pass over the edges when a factor is not 1.
    pub fn set_part_scales(&mut self, part_scales: &[f64]) {
        self.breath = self.rest.edge_scales(part_scales).map(|sigma| {
            let (half, _) = self.rest.scaled_edge_sums(&sigma);
            (sigma, half)
        });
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
        let mut before = std::mem::take(&mut self.before);
        before.clear();
        before.extend_from_slice(&self.xy);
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
        report.displacement = mean_displacement(&before, &self.xy);
        self.before = before;
        report.numeric_factorizations = self.system.take_new_factorizations();
        report.ms = clock.now_ms() - start;
        Ok(report)
    }

    /// `iterations` local/global iterations with no clock and no energy (a bake's convergence
    /// test needs only how far the vertices moved): the mean displacement (px) over them.
    pub fn iterate_for_displacement(&mut self, iterations: usize) -> Result<f64, SolveError> {
        let mut before = std::mem::take(&mut self.before);
        before.clear();
        before.extend_from_slice(&self.xy);
        for _ in 0..iterations {
            self.local_global(&crate::clock::NoClock)?;
        }
        let moved = mean_displacement(&before, &self.xy);
        self.before = before;
        Ok(moved)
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
        let mut rhs = std::mem::take(&mut self.rhs);
        rhs.clear();
        rhs.resize(2 * n, 0.0);
        if rest.params.full_rotations {
            self.local_full();
            lap(&mut self.times.rotation_fit);
            self.rhs_full(&mut rhs);
        } else {
            self.local_planar_with_rhs(&mut rhs);
            lap(&mut self.times.rotation_fit);
        }
        self.system.eliminate_xy(&rest, &mut rhs, &self.targets);
        lap(&mut self.times.rhs);
        let solved = self
            .system
            .factor
            .solve_interleaved(&mut rhs, 2, &mut self.work);
        lap(&mut self.times.back_substitution);
        if solved.is_ok() {
            for (p, b) in self.xy.iter_mut().zip(rhs.chunks_exact(2)) {
                *p = DVec2::new(b[0], b[1]);
            }
        }
        self.rhs = rhs;
        solved
    }

    /// Planar local step fused with the right-hand side (interleaved xy in `rhs`, zeroed):
    /// b_i = Σ_j (w_ij/2)(R_i + R_j) e_ij + εM_i x_i is R_i (½ Σ_j w_ij e_ij) — precomputed —
    /// plus, for each neighbour j, (w_ij/2) R_j e_ij, which vertex j scatters to i as soon as
    /// R_j is known. One pass over the edges instead of two, and no rotation is read back.
    fn local_planar_with_rhs(&mut self, rhs: &mut [f64]) {
        // Breathing scales each rest edge by a factor of its own; at rest size there is none,
        // and each edge's fit is made once for both its ends.
        match self.breath.take() {
            Some((sigma, half)) => {
                self.planar_pass(rhs, |k| sigma[k], &half);
                self.breath = Some((sigma, half));
            }
            None => self.planar_pass_at_rest(rhs),
        }
    }

    /// [`Self::planar_pass`] at rest size: the fit's sums made once per edge.
    fn planar_pass_at_rest(&mut self, rhs: &mut [f64]) {
        let rest = &*self.rest;
        let n = rest.vertex_count();
        let xy = &self.xy[..n];
        // Zero between passes: each vertex's sums are taken as they are read.
        let sums = &mut self.fit_sums[..n];
        for &(i, j, e) in &self.edges {
            let d = xy[i as usize] - xy[j as usize];
            let fit = DVec2::new(e.dot(d), e.perp_dot(d));
            sums[i as usize] += fit;
            sums[j as usize] += fit;
        }
        let (ptr, adj, we) = (&rest.adj_ptr[..], &rest.adj[..], &rest.weighted_edge[..]);
        let we = &we[..adj.len()];
        let half_sum = &rest.half_edge_sum[..n];
        let rhs = &mut rhs.as_chunks_mut::<2>().0[..n];
        add_proximity(rhs, xy, &rest.prox[..n]);
        // The scatter below is `planar_pass`'s, written out: shared through an inlined helper
        // it cost 2 % more instructions in this loop (callgrind).
        for i in 0..n {
            let (a, b) = (ptr[i] as usize, ptr[i + 1] as usize);
            let f = std::mem::take(&mut sums[i]);
            let (c, s) = rotations::planar([f.x, f.y, 0.0, 0.0]);
            self.planar[i] = (c, s);
            let h = half_sum[i];
            rhs[i][0] += c * h.x - s * h.y;
            rhs[i][1] += s * h.x + c * h.y;
            let (hc, hs) = (0.5 * c, 0.5 * s);
            for (&j, &e) in adj[a..b].iter().zip(&we[a..b]) {
                let r = &mut rhs[j as usize];
                r[0] -= hc * e.x - hs * e.y;
                r[1] -= hs * e.x + hc * e.y;
            }
        }
    }

    /// [`Self::local_planar_with_rhs`] with rest edge `k` scaled by `sigma(k)` and the
    /// matching ½ Σ_j w_ij σ_ij e_ij in `half_sum`.
    #[inline(always)]
    fn planar_pass(&mut self, rhs: &mut [f64], sigma: impl Fn(usize) -> f64, half_sum: &[DVec2]) {
        let rest = &*self.rest;
        let n = rest.vertex_count();
        let xy = &self.xy[..n];
        let (ptr, adj, we) = (&rest.adj_ptr[..], &rest.adj[..], &rest.weighted_edge[..]);
        let we = &we[..adj.len()];
        let half_sum = &half_sum[..n];
        // The right-hand side as one (x, y) pair per vertex: one bounds check per scatter.
        let rhs = &mut rhs.as_chunks_mut::<2>().0[..n];
        add_proximity(rhs, xy, &rest.prox[..n]);
        for i in 0..n {
            let (a, b) = (ptr[i] as usize, ptr[i + 1] as usize);
            let (adj_i, we_i) = (&adj[a..b], &we[a..b]);
            let xi = xy[i];
            let (mut s0, mut s1, mut s2, mut s3) = (0.0, 0.0, 0.0, 0.0);
            for (k, (&j, &e)) in adj_i.iter().zip(we_i).enumerate() {
                let d = xi - xy[j as usize];
                let e = e * sigma(a + k);
                s0 += e.x * d.x;
                s1 += e.x * d.y;
                s2 += e.y * d.x;
                s3 += e.y * d.y;
            }
            let (c, s) = rotations::planar([s0, s1, s2, s3]);
            self.planar[i] = (c, s);
            let h = half_sum[i];
            rhs[i][0] += c * h.x - s * h.y;
            rhs[i][1] += s * h.x + c * h.y;
            let (hc, hs) = (0.5 * c, 0.5 * s);
            for (k, (&j, &e)) in adj_i.iter().zip(we_i).enumerate() {
                let e = e * sigma(a + k);
                let r = &mut rhs[j as usize];
                r[0] -= hc * e.x - hs * e.y;
                r[1] -= hs * e.x + hc * e.y;
            }
        }
    }

    /// Full 3D local step (Müller et al., warm-started from the last rotations).
    fn local_full(&mut self) {
        let rest = &*self.rest;
        let sigma = self.breath.as_ref().map(|b| &b.0[..]);
        for i in 0..rest.vertex_count() {
            let pi = rest.rest[i];
            let gi = self.xy[i].extend(self.z[i]);
            let mut s = DMat3::ZERO;
            for k in rest.adj_ptr[i] as usize..rest.adj_ptr[i + 1] as usize {
                let (j, w) = (rest.adj[k] as usize, rest.adj_w[k]);
                let e = (pi - rest.rest[j]) * sigma.map_or(1.0, |s| s[k]);
                let e2 = gi - self.xy[j].extend(self.z[j]);
                s += DMat3::from_cols(e * e2.x, e * e2.y, e * e2.z) * w;
            }
            self.full[i] = rotations::full(s.transpose(), self.full[i], 6);
        }
    }

    /// Right-hand side with full rotations (interleaved xy in `rhs`, zeroed).
    fn rhs_full(&self, rhs: &mut [f64]) {
        let rest = &*self.rest;
        let sigma = self.breath.as_ref().map(|b| &b.0[..]);
        for i in 0..rest.vertex_count() {
            let pi = rest.rest[i];
            let mut b = DVec3::ZERO;
            for k in rest.adj_ptr[i] as usize..rest.adj_ptr[i + 1] as usize {
                let (j, w) = (rest.adj[k] as usize, rest.adj_w[k]);
                let e = (pi - rest.rest[j]) * sigma.map_or(1.0, |s| s[k]);
                b += 0.5 * w * (self.full[i] * e + self.full[j] * e);
            }
            rhs[2 * i] = b.x + rest.prox[i] * self.xy[i].x;
            rhs[2 * i + 1] = b.y + rest.prox[i] * self.xy[i].y;
        }
    }

    /// ARAP energy Σ_i Σ_j w_ij |e'_ij − R_i e_ij|² over the xy components (all three with full
    /// rotations), px².
    pub fn energy(&self) -> f64 {
        let rest = &*self.rest;
        let n = rest.vertex_count();
        let mut e_total = 0.0;
        let sigma = self.breath.as_ref().map(|b| &b.0[..]);
        if rest.params.full_rotations {
            for i in 0..n {
                for k in rest.adj_ptr[i] as usize..rest.adj_ptr[i + 1] as usize {
                    let (j, w) = (rest.adj[k] as usize, rest.adj_w[k]);
                    let e = (rest.rest[i] - rest.rest[j]) * sigma.map_or(1.0, |s| s[k]);
                    let d = (self.xy[i].extend(self.z[i]) - self.xy[j].extend(self.z[j]))
                        - self.full[i] * e;
                    e_total += w * d.length_squared();
                }
            }
            return e_total;
        }
        let (xy, p) = (&self.xy[..n], &rest.rest_xy[..n]);
        for i in 0..n {
            let (c, s) = self.planar[i];
            let xi = xy[i];
            let mut acc = 0.0;
            for k in rest.adj_ptr[i] as usize..rest.adj_ptr[i + 1] as usize {
                let e = (p[i] - p[rest.adj[k] as usize]) * sigma.map_or(1.0, |s| s[k]);
                let r = DVec2::new(c * e.x - s * e.y, s * e.x + c * e.y);
                let d = xi - xy[rest.adj[k] as usize] - r;
                acc += rest.adj_w[k] * d.length_squared();
            }
            e_total += acc;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clock::NoClock;
    use crate::reconstruct::{reconstruct, ReconstructParams};
    use crate::solver::SolverParams;

    /// The fit made once per edge gives what the per-vertex fit gives, on a mesh far from rest
    /// (each vertex moved its own way, so every rotation and sum differs).
    #[test]
    fn the_fit_made_once_per_edge_matches_the_fit_made_at_each_end() {
        let c = crate::fuzz::characters::character(7);
        let rec = reconstruct(&c.sketch, &ReconstructParams::default(), &NoClock).unwrap();
        let rest = Arc::new(RestModel::new(rec.model, SolverParams::default()));
        let symbolic = rest.analyse().unwrap();
        let mut xy = XySolver::new(Arc::clone(&rest), &symbolic).unwrap();
        let n = rest.vertex_count();
        for (v, p) in xy.xy.iter_mut().enumerate() {
            let t = v as f64 * 0.37;
            *p = DVec2::new(
                p.x * 1.1 + 3.0 * t.sin(),
                p.y * 0.9 + 2.0 * t.cos() + 0.01 * p.x,
            );
        }
        let mut once = vec![0.0; 2 * n];
        xy.planar_pass_at_rest(&mut once);
        let rotations_once = xy.planar.clone();
        let mut each = vec![0.0; 2 * n];
        xy.planar_pass(&mut each, |_| 1.0, &rest.half_edge_sum);
        let scale = each.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (a, b) in once.iter().zip(&each) {
            assert!((a - b).abs() <= 1e-12 * scale, "{a} vs {b}");
        }
        let mut turned = 0;
        for ((c0, s0), (c1, s1)) in rotations_once.iter().zip(&xy.planar) {
            assert!((c0 - c1).abs() < 1e-12 && (s0 - s1).abs() < 1e-12);
            turned += usize::from(s0.abs() > 1e-3);
        }
        assert!(turned > n / 2, "{turned} of {n} rotated");
        // And again: the sums were left at zero for the next pass.
        let mut again = vec![0.0; 2 * n];
        xy.planar_pass_at_rest(&mut again);
        assert_eq!(again, once);
    }
}
