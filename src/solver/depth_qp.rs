//! The depth QP: minimise ½ zᵀA z − rᵀz subject to the layering rows C z ≤ d, by a primal
//! active-set method warm-started from the previous frame's active set.
//!
//! The sparse factor of A is never touched: the active rows live in a small dense system.
//! Every row involves four vertices (a contour vertex and a triangle), so the Schur complement
//! S = C A⁻¹ Cᵀ only needs the entries of A⁻¹ between *involved* vertices. Those are cached as a
//! dense symmetric block G (one batched back-substitution per vertex when it first appears,
//! kept across frames while A is unchanged). Then, with z₀ = A⁻¹ r:
//!
//! - each active-set iteration solves the small system S_WW λ = C_W z₀ − d_W, then one
//!   back-substitution gives z = z₀ − A⁻¹ C_Wᵀ λ, on which every candidate row is checked;
//! - only rows that enter the active set need cached columns, so a frame whose active set does
//!   not change costs two back-substitutions and a small dense Cholesky.

use super::layering::LayerRow;
use crate::clock::Clock;
use crate::linalg::sparse_spd::{SolveError, SpdFactor};
use faer::linalg::solvers::Solve;
use faer::{Mat, Side};
use std::collections::{HashMap, HashSet};

/// Most cached vertices before the cache is rebuilt from the vertices in use (bounds memory at
/// ~70 MB of f64).
const CACHE_LIMIT: usize = 3000;
/// Vertices solved per batched back-substitution.
const BATCH: usize = 48;
/// Rows added to the active set per iteration (the most violated first).
const ADD_PER_ITERATION: usize = 32;
/// A row counts as violated above this (px).
const TOLERANCE: f64 = 1e-7;

/// What one depth solve did.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct QpReport {
    pub candidates: usize,
    pub active: usize,
    pub iterations: usize,
    /// Largest violation over the candidate rows after the solve (px, margin included).
    pub max_violation: f64,
    /// Rows left out because their vertices' inverse columns did not fit in the budget.
    pub deferred: usize,
    pub new_columns: usize,
    pub converged: bool,
}

/// Active-set state carried from frame to frame.
#[derive(Debug, Default)]
pub struct DepthQp {
    slot_of: HashMap<u32, usize>,
    vertex_of: Vec<u32>,
    /// G[s][t] = (A⁻¹) between the vertices in slots s and t.
    g: Vec<Vec<f64>>,
    prev_active: HashSet<(u32, u8)>,
    /// Measured cost of one batched back-substitution (ms), to respect budgets.
    batch_ms: f64,
}

impl DepthQp {
    /// Forgets the cached inverse block (A changed).
    pub fn invalidate(&mut self) {
        self.slot_of.clear();
        self.vertex_of.clear();
        self.g.clear();
    }

    pub fn cached_vertices(&self) -> usize {
        self.vertex_of.len()
    }

    /// Caches A⁻¹ columns for `needed` vertices, within `deadline` (clock ms). Returns how many
    /// were added.
    fn ensure(
        &mut self,
        needed: &[u32],
        factor: &SpdFactor,
        clock: &dyn Clock,
        deadline: f64,
    ) -> Result<usize, SolveError> {
        let mut missing: Vec<u32> = needed
            .iter()
            .copied()
            .filter(|v| !self.slot_of.contains_key(v))
            .collect();
        missing.sort_unstable();
        missing.dedup();
        if self.vertex_of.len() + missing.len() > CACHE_LIMIT {
            // Start over with only what this frame needs.
            self.invalidate();
            missing = needed.to_vec();
            missing.sort_unstable();
            missing.dedup();
        }
        let n = factor.pattern().size();
        let mut added = 0;
        for chunk in missing.chunks(BATCH) {
            if added > 0 && clock.now_ms() + self.batch_ms > deadline {
                break;
            }
            let t0 = clock.now_ms();
            let mut b = vec![0.0; n * chunk.len()];
            for (c, &v) in chunk.iter().enumerate() {
                b[c * n + v as usize] = 1.0;
            }
            factor.solve_in_place(&mut b, chunk.len())?;
            for (c, &v) in chunk.iter().enumerate() {
                let col = &b[c * n..(c + 1) * n];
                let s = self.vertex_of.len();
                for (t, row) in self.g.iter_mut().enumerate() {
                    row.push(col[self.vertex_of[t] as usize]);
                }
                self.slot_of.insert(v, s);
                self.vertex_of.push(v);
                let row: Vec<f64> = self.vertex_of.iter().map(|&u| col[u as usize]).collect();
                self.g.push(row);
            }
            added += chunk.len();
            let dt = clock.now_ms() - t0;
            self.batch_ms = if self.batch_ms == 0.0 {
                dt
            } else {
                0.7 * self.batch_ms + 0.3 * dt
            };
        }
        Ok(added)
    }

    /// Solves the QP. `z0 = A⁻¹ r` is the unconstrained minimiser; returns the constrained one.
    pub fn solve(
        &mut self,
        rows: &[LayerRow],
        z0: &[f64],
        factor: &SpdFactor,
        max_iterations: usize,
        clock: &dyn Clock,
        deadline: f64,
    ) -> Result<(Vec<f64>, QpReport), SolveError> {
        let mut report = QpReport {
            candidates: rows.len(),
            ..Default::default()
        };
        let n = z0.len();
        let mut in_w: Vec<bool> = rows
            .iter()
            .map(|r| self.prev_active.contains(&r.key))
            .collect();
        let mut lambda = vec![0.0; rows.len()];
        let mut z = z0.to_vec();
        let mut converged = false;
        let mut corr = vec![0.0; n];
        for it in 0..max_iterations.max(1) {
            report.iterations = it + 1;
            // Only rows whose vertices have cached columns can be active; the rest wait for a
            // later frame when the budget is spent.
            let needed: Vec<u32> = (0..rows.len())
                .filter(|&k| in_w[k])
                .flat_map(|k| rows[k].vertices)
                .collect();
            report.new_columns += self.ensure(&needed, factor, clock, deadline)?;
            for k in 0..rows.len() {
                if in_w[k]
                    && rows[k]
                        .vertices
                        .iter()
                        .any(|v| !self.slot_of.contains_key(v))
                {
                    in_w[k] = false;
                    report.deferred += 1;
                }
            }
            let w: Vec<usize> = (0..rows.len()).filter(|&k| in_w[k]).collect();
            lambda.iter_mut().for_each(|l| *l = 0.0);
            if !w.is_empty() {
                let m = w.len();
                let slots: Vec<[usize; 4]> = w
                    .iter()
                    .map(|&k| rows[k].vertices.map(|v| self.slot_of[&v]))
                    .collect();
                let mut s = Mat::<f64>::zeros(m, m);
                for a in 0..m {
                    let ca = &rows[w[a]].coeffs;
                    for b in 0..=a {
                        let cb = &rows[w[b]].coeffs;
                        let mut acc = 0.0;
                        for x in 0..4 {
                            let gx = &self.g[slots[a][x]];
                            for y in 0..4 {
                                acc += ca[x] * cb[y] * gx[slots[b][y]];
                            }
                        }
                        s[(a, b)] = acc;
                        s[(b, a)] = acc;
                    }
                }
                let trace: f64 = (0..m).map(|a| s[(a, a)]).sum::<f64>() / m as f64;
                for a in 0..m {
                    s[(a, a)] += 1e-10 * trace.max(1e-300);
                }
                let mut rhs = Mat::<f64>::zeros(m, 1);
                for (a, &k) in w.iter().enumerate() {
                    rhs[(a, 0)] = rows[k].violation(z0);
                }
                let llt = s
                    .llt(Side::Lower)
                    .map_err(|_| SolveError::NotPositiveDefinite)?;
                llt.solve_in_place(&mut rhs);
                for (a, &k) in w.iter().enumerate() {
                    lambda[k] = rhs[(a, 0)];
                }
                let negative: Vec<usize> = w.iter().copied().filter(|&k| lambda[k] < 0.0).collect();
                if !negative.is_empty() {
                    // Drop rows that pull instead of push: all at once early on, then only the
                    // most negative, against cycling.
                    if it < max_iterations / 2 {
                        negative.iter().for_each(|&k| in_w[k] = false);
                    } else if let Some(&k) = negative
                        .iter()
                        .min_by(|&&a, &&b| lambda[a].total_cmp(&lambda[b]))
                    {
                        in_w[k] = false;
                    }
                    continue;
                }
            }
            // z = z0 − A⁻¹ C_Wᵀ λ.
            corr.iter_mut().for_each(|c| *c = 0.0);
            for &k in &w {
                for x in 0..4 {
                    corr[rows[k].vertices[x] as usize] += rows[k].coeffs[x] * lambda[k];
                }
            }
            z.copy_from_slice(z0);
            if !w.is_empty() {
                factor.solve_in_place(&mut corr, 1)?;
                for v in 0..n {
                    z[v] -= corr[v];
                }
            }
            // Add the most violated rows, a few at a time: each added row costs a cached
            // column, and many rows violated at first become slack once a few hold.
            let mut violated: Vec<(usize, f64)> = (0..rows.len())
                .filter(|&k| !in_w[k])
                .map(|k| (k, rows[k].violation(&z)))
                .filter(|&(_, v)| v > TOLERANCE)
                .collect();
            violated.sort_unstable_by(|a, b| b.1.total_cmp(&a.1));
            let take = if it < max_iterations / 2 {
                ADD_PER_ITERATION
            } else {
                1
            };
            let added = violated.len().min(take);
            for &(k, _) in &violated[..added] {
                in_w[k] = true;
            }
            if added == 0 {
                converged = true;
                break;
            }
            if clock.now_ms() > deadline {
                break;
            }
        }
        self.prev_active = (0..rows.len())
            .filter(|&k| in_w[k] && lambda[k] > 0.0)
            .map(|k| rows[k].key)
            .collect();
        report.active = self.prev_active.len();
        report.max_violation = rows.iter().map(|r| r.violation(&z)).fold(0.0f64, f64::max);
        report.converged = converged && report.deferred == 0;
        Ok((z, report))
    }
}
