//! The depth QP: minimise ½ zᵀA z − rᵀz subject to the layering rows C z ≤ d, by a primal
//! active-set method warm-started from the previous frame's active set.
//!
//! The sparse factor A = Pᵀ L Lᵀ P is never touched: the active rows live in a small dense
//! system. Every row involves four vertices (a contour vertex and a triangle), so the Schur
//! complement S = C A⁻¹ Cᵀ only needs the entries of A⁻¹ between *involved* vertices. Those are
//! cached as a dense symmetric block G, kept across frames while A is unchanged. An entry needs
//! no whole solve: y_v = L⁻¹ P e_v is non-zero only on v's elimination-tree path (a few percent
//! of the vertices), and (A⁻¹)_uv = y_u · y_v over the two paths' common part (their shared
//! ancestors, a common prefix when stored root first). So a vertex entering the cache costs one
//! short sparse forward solve and a dot product per cached vertex.
//!
//! The same split serves each frame. With w₀ = L⁻¹ P r (one forward sweep per frame), the
//! unconstrained depth at a cached vertex is z₀_v = y_v · w₀ (a path-long dot product), and
//! the constrained depth is z = Pᵀ L⁻ᵀ (w₀ − Σ_a λ_a L⁻¹ P c_a), where L⁻¹ P c_a is the sum of
//! the row's four cached paths. So each active-set iteration solves the small system
//! S_WW λ = C_W z₀ − d_W and does *one backward sweep* — half a solve — for the z on which
//! every candidate row is checked. The small Cholesky of S_WW grows by appended rows as rows
//! enter, and a row that leaves is deleted from it by a rank-one update of the rows after it.
//! It is built afresh each frame (the rows' weights move with the pose).

use super::layering::LayerRow;
use crate::clock::Clock;
use crate::linalg::sparse_spd::{SolveError, SpdFactor};

/// Most cached vertices before the cache is rebuilt from the vertices in use (bounds memory:
/// G is CACHE_LIMIT² f64, ~70 MB, plus one elimination-tree path per vertex).
const CACHE_LIMIT: usize = 3000;
/// Vertices added to the cache between clock checks.
const BATCH: usize = 32;
/// Rows added to the active set per iteration (the most violated first).
const ADD_PER_ITERATION: usize = 32;
/// A row counts as violated above this (px).
const TOLERANCE: f64 = 1e-7;
/// Relative regularisation of S_WW's diagonal (nearly dependent rows stay solvable).
const REGULARISATION: f64 = 1e-10;
const NONE: u32 = u32::MAX;

/// What one depth solve did.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct QpReport {
    pub candidates: usize,
    pub active: usize,
    pub iterations: usize,
    /// Largest violation over the candidate rows after the solve (px, margin included).
    pub max_violation: f64,
    /// Rows left out because their vertices' inverse entries did not fit in the budget.
    pub deferred: usize,
    pub new_columns: usize,
    pub converged: bool,
    /// Time spent in sparse sweeps (backward sweeps and the cache's path solves), ms.
    pub sweep_ms: f64,
}

/// The Cholesky factor of S_WW, one row per active row in the order they entered.
#[derive(Debug, Default)]
struct DenseCholesky {
    /// Row i of L holds its i + 1 entries (lower triangle).
    rows: Vec<Vec<f64>>,
    /// Row buffers no longer in use, for the next rows (the factor is rebuilt every frame:
    /// in wasm, allocating its ~120 rows each frame was a few per cent of the depth step).
    spare: Vec<Vec<f64>>,
}

impl DenseCholesky {
    fn len(&self) -> usize {
        self.rows.len()
    }

    fn clear(&mut self) {
        self.spare.append(&mut self.rows);
    }

    /// Keeps the first `len` rows; the rest become spare buffers.
    fn truncate(&mut self, len: usize) {
        if len < self.rows.len() {
            self.spare.extend(self.rows.drain(len..));
        }
    }

    /// Removes row and column `p` of S from the factor: rows above `p` are unchanged, and the
    /// rows below satisfy L₂₂' L₂₂'ᵀ = L₂₂ L₂₂ᵀ + x xᵀ with x their old column `p`, a rank-one
    /// update in (m − p)² / 2 steps — where appending them again would cost their S entries
    /// and m² / 2 each. False (and the factor cut at `p`, to be appended again) where a pivot
    /// is not finite and positive.
    fn delete(&mut self, p: usize) -> bool {
        if p >= self.rows.len() {
            return true;
        }
        let gone = self.rows.remove(p);
        self.spare.push(gone);
        let mut x: Vec<f64> = self.rows[p..].iter_mut().map(|r| r.remove(p)).collect();
        let m = self.rows.len();
        for j in p..m {
            let (ljj, xj) = (self.rows[j][j], x[j - p]);
            let r = ljj.hypot(xj);
            if !(ljj > 0.0 && r.is_finite()) {
                self.truncate(p);
                return false;
            }
            let (c, s) = (r / ljj, xj / ljj);
            self.rows[j][j] = r;
            for i in j + 1..m {
                let lij = (self.rows[i][j] + s * x[i - p]) / c;
                self.rows[i][j] = lij;
                x[i - p] = c * x[i - p] - s * lij;
            }
        }
        true
    }

    /// Appends the row [s; s_rr] of S (`s` against the current rows, `diag` its own entry):
    /// the new row of L is s solved against L, its pivot what is left of the diagonal.
    fn append(&mut self, s: &[f64], diag: f64) -> Result<(), SolveError> {
        let m = self.rows.len();
        let mut l = self.spare.pop().unwrap_or_default();
        l.clear();
        l.reserve(m + 1);
        let mut sum_sq = 0.0;
        for j in 0..m {
            let lj = &self.rows[j];
            let v = (s[j] - dot(&l, &lj[..j])) / lj[j];
            sum_sq += v * v;
            l.push(v);
        }
        let pivot = diag * (1.0 + REGULARISATION) - sum_sq;
        if !(pivot > 0.0 && pivot.is_finite()) {
            self.spare.push(l);
            return Err(SolveError::NotPositiveDefinite);
        }
        l.push(pivot.sqrt());
        self.rows.push(l);
        Ok(())
    }

    /// Solves L Lᵀ x = b in place.
    fn solve(&self, b: &mut [f64]) {
        let m = self.rows.len();
        for i in 0..m {
            let li = &self.rows[i];
            b[i] = (b[i] - dot(&li[..i], &b[..i])) / li[i];
        }
        for i in (0..m).rev() {
            let bi = b[i] / self.rows[i][i];
            b[i] = bi;
            for (k, bk) in b[..i].iter_mut().enumerate() {
                *bk -= self.rows[i][k] * bi;
            }
        }
    }
}

/// Active-set state carried from frame to frame.
#[derive(Debug, Default)]
pub struct DepthQp {
    /// Per vertex: its cache slot, or NONE.
    slot_of: Vec<u32>,
    vertex_of: Vec<u32>,
    /// Per slot: the elimination-tree path of L⁻¹ P e_v (root first) and its values.
    path_nodes: Vec<Vec<u32>>,
    path_values: Vec<Vec<f64>>,
    /// G[s][t] = (A⁻¹) between the vertices in slots s and t.
    g: Vec<Vec<f64>>,
    /// The keys of the last solve's active rows, sorted (a warm start for the next).
    prev_active: Vec<(u32, u8)>,
    /// Measured cost of caching one vertex (ms), to respect budgets.
    vertex_ms: f64,
    /// n zeros for the path solves.
    scratch: Vec<f64>,
    chol: DenseCholesky,
    /// Bumped whenever the cache starts over (slots change meaning).
    generation: u64,
    /// The last solve's depth (px), and the buffers of each solve, kept from frame to frame
    /// (n values each, written whole by every solve).
    depth: Vec<f64>,
    w: Vec<f64>,
    /// The S entries of a row entering the factor.
    s_row: Vec<f64>,
}

/// Σ a_i b_i with four partial sums (independent chains the CPU can overlap; a plain fold is
/// one long dependency chain, as floating-point addition may not be reordered for us).
#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let m = a.len().min(b.len());
    let (a, b) = (&a[..m], &b[..m]);
    let mut acc = [0.0; 4];
    let mut ca = a.chunks_exact(4);
    let mut cb = b.chunks_exact(4);
    for (x, y) in (&mut ca).zip(&mut cb) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// (A⁻¹)_uv from two root-first paths: the dot product over their common prefix.
fn path_dot(an: &[u32], av: &[f64], bn: &[u32], bv: &[f64]) -> f64 {
    let m = an.len().min(bn.len());
    // Paths agree up to the deepest common ancestor and never again: binary search the end.
    let (mut lo, mut hi) = (0, m);
    while lo < hi {
        let mid = (lo + hi) / 2;
        if an[mid] == bn[mid] {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    dot(&av[..lo], &bv[..lo])
}

impl DepthQp {
    /// Forgets the cached inverse block (A changed).
    pub fn invalidate(&mut self) {
        for &v in &self.vertex_of {
            if let Some(s) = self.slot_of.get_mut(v as usize) {
                *s = NONE;
            }
        }
        self.vertex_of.clear();
        self.generation += 1;
        self.path_nodes.clear();
        self.path_values.clear();
        self.g.clear();
    }

    pub fn cached_vertices(&self) -> usize {
        self.vertex_of.len()
    }

    fn slot(&self, v: u32) -> Option<usize> {
        match self.slot_of.get(v as usize) {
            Some(&s) if s != NONE => Some(s as usize),
            _ => None,
        }
    }

    /// Caches A⁻¹ entries for `needed` vertices, within `deadline` (clock ms). Returns how
    /// many were added.
    fn ensure(
        &mut self,
        needed: &[u32],
        factor: &SpdFactor,
        clock: &dyn Clock,
        deadline: f64,
    ) -> Result<usize, SolveError> {
        let n = factor.pattern().size();
        if self.slot_of.len() != n {
            self.invalidate();
            self.slot_of = vec![NONE; n];
            self.scratch = vec![0.0; n];
        }
        let mut missing: Vec<u32> = needed
            .iter()
            .copied()
            .filter(|&v| (v as usize) < n && self.slot(v).is_none())
            .collect();
        missing.sort_unstable();
        missing.dedup();
        if self.vertex_of.len() + missing.len() > CACHE_LIMIT {
            // Start over with only what this frame needs.
            self.invalidate();
            missing = needed
                .iter()
                .copied()
                .filter(|&v| (v as usize) < n)
                .collect();
            missing.sort_unstable();
            missing.dedup();
        }
        let mut added = 0;
        for chunk in missing.chunks(BATCH) {
            if added > 0 && clock.now_ms() + self.vertex_ms * chunk.len() as f64 > deadline {
                break;
            }
            let t0 = clock.now_ms();
            for &v in chunk {
                let (mut nodes, mut values) = (Vec::new(), Vec::new());
                factor.unit_forward(v, &mut self.scratch, &mut nodes, &mut values)?;
                let s = self.vertex_of.len();
                let mut row = Vec::with_capacity(s + 1);
                for t in 0..s {
                    let g = path_dot(&nodes, &values, &self.path_nodes[t], &self.path_values[t]);
                    self.g[t].push(g);
                    row.push(g);
                }
                row.push(dot(&values, &values));
                self.g.push(row);
                self.path_nodes.push(nodes);
                self.path_values.push(values);
                self.vertex_of.push(v);
                self.slot_of[v as usize] = s as u32;
            }
            added += chunk.len();
            let dt = (clock.now_ms() - t0) / chunk.len() as f64;
            self.vertex_ms = if self.vertex_ms == 0.0 {
                dt
            } else {
                0.7 * self.vertex_ms + 0.3 * dt
            };
        }
        Ok(added)
    }

    /// S entry between two rows whose vertices are cached (slots given).
    fn s_entry(&self, ca: &[f64; 4], sa: &[usize; 4], cb: &[f64; 4], sb: &[usize; 4]) -> f64 {
        let mut acc = 0.0;
        for x in 0..4 {
            let gx = &self.g[sa[x]];
            for y in 0..4 {
                acc += ca[x] * cb[y] * gx[sb[y]];
            }
        }
        acc
    }

    /// The constrained depth (px) of the last solve, until [`Self::swap_depth`] hands it on
    /// (empty after a solve that failed).
    pub fn depth(&self) -> &[f64] {
        &self.depth
    }

    /// Hands the last solve's depth to `out` by swapping buffers: `out`'s old values become
    /// the next solve's buffer, which that solve writes whole.
    pub fn swap_depth(&mut self, out: &mut Vec<f64>) {
        std::mem::swap(&mut self.depth, out);
    }

    /// Solves the QP. `w0 = L⁻¹ P r` is the forward half of the unconstrained solve (see the
    /// module notes; [`SpdFactor::forward_permuted`]); the constrained depth is then
    /// [`Self::depth`].
    pub fn solve(
        &mut self,
        rows: &[LayerRow],
        w0: &[f64],
        factor: &SpdFactor,
        max_iterations: usize,
        clock: &dyn Clock,
        deadline: f64,
    ) -> Result<QpReport, SolveError> {
        let mut report = QpReport {
            candidates: rows.len(),
            ..Default::default()
        };
        let n = w0.len();
        let mut in_w: Vec<bool> = rows
            .iter()
            .map(|r| self.prev_active.binary_search(&r.key).is_ok())
            .collect();
        // The active rows in the order of the Cholesky factor's rows, and their slots.
        let mut order: Vec<usize> = Vec::new();
        let mut slots: Vec<[usize; 4]> = Vec::new();
        self.chol.clear();
        let mut lambda = vec![0.0; rows.len()];
        let (mut z, mut w, mut s_row) = (
            std::mem::take(&mut self.depth),
            std::mem::take(&mut self.w),
            std::mem::take(&mut self.s_row),
        );
        // A solve that fails part way leaves them taken: the next one allocates them again.
        z.resize(n, 0.0);
        w.resize(n, 0.0);
        // z₀ at each slot, computed once per frame when first needed (NaN until then).
        let mut z0_slot: Vec<f64> = Vec::new();
        let mut mu: Vec<f64> = Vec::new();
        let mut have_z = false;
        let mut converged = false;
        for it in 0..max_iterations.max(1) {
            report.iterations = it + 1;
            // Only rows whose vertices are cached can be active; the rest wait for a later
            // frame when the budget is spent.
            let needed: Vec<u32> = (0..rows.len())
                .filter(|&k| in_w[k])
                .flat_map(|k| rows[k].vertices)
                .collect();
            let t0 = clock.now_ms();
            let generation = self.generation;
            report.new_columns += self.ensure(&needed, factor, clock, deadline)?;
            if self.generation != generation {
                // The cache started over: every slot changed.
                self.chol.clear();
                order.clear();
                slots.clear();
                z0_slot.clear();
            }
            report.sweep_ms += clock.now_ms() - t0;
            for k in 0..rows.len() {
                if in_w[k] && rows[k].vertices.iter().any(|&v| self.slot(v).is_none()) {
                    in_w[k] = false;
                    report.deferred += 1;
                }
            }
            // Rows that left are deleted from the factor, last first (row i of L depends only
            // on rows ≤ i, so the positions below stay valid); where a deletion fails, the
            // factor is cut there and the rows after it are appended again.
            for p in (0..order.len()).rev() {
                if in_w[order[p]] {
                    continue;
                }
                order.remove(p);
                slots.remove(p);
                if !self.chol.delete(p) {
                    slots.truncate(p);
                }
            }
            let mut listed = vec![false; rows.len()];
            for &k in &order {
                listed[k] = true;
            }
            order.extend((0..rows.len()).filter(|&k| in_w[k] && !listed[k]));
            while self.chol.len() < order.len() {
                let k = order[self.chol.len()];
                let sk = rows[k].vertices.map(|v| self.slot(v).unwrap_or(0));
                let ck = &rows[k].coeffs;
                s_row.clear();
                s_row.extend(
                    order[..self.chol.len()]
                        .iter()
                        .zip(&slots)
                        .map(|(&j, sj)| self.s_entry(ck, &sk, &rows[j].coeffs, sj)),
                );
                let diag = self.s_entry(ck, &sk, ck, &sk);
                self.chol.append(&s_row, diag)?;
                slots.push(sk);
            }
            lambda.iter_mut().for_each(|l| *l = 0.0);
            let m = order.len();
            if m > 0 {
                // z₀ only at the slots the active rows use (NaN: not computed yet this
                // frame); most cached vertices belong to rows that are not active now.
                z0_slot.resize(self.vertex_of.len(), f64::NAN);
                for s in &slots {
                    for &t in s {
                        if z0_slot[t].is_nan() {
                            z0_slot[t] = self.path_nodes[t]
                                .iter()
                                .zip(&self.path_values[t])
                                .map(|(&i, &y)| y * w0[i as usize])
                                .sum::<f64>();
                        }
                    }
                }
                let mut rhs: Vec<f64> = order
                    .iter()
                    .zip(&slots)
                    .map(|(&k, s)| {
                        let c = &rows[k].coeffs;
                        (0..4).map(|x| c[x] * z0_slot[s[x]]).sum::<f64>() - rows[k].bound
                    })
                    .collect();
                self.chol.solve(&mut rhs);
                for (a, &k) in order.iter().enumerate() {
                    lambda[k] = rhs[a];
                }
                let negative: Vec<usize> =
                    order.iter().copied().filter(|&k| lambda[k] < 0.0).collect();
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
            // z = Pᵀ L⁻ᵀ (w₀ − Σ_a λ_a L⁻¹ P c_a).
            let t0 = clock.now_ms();
            w.copy_from_slice(w0);
            if m > 0 {
                mu.clear();
                mu.resize(self.vertex_of.len(), 0.0);
                for (&k, s) in order.iter().zip(&slots) {
                    for x in 0..4 {
                        mu[s[x]] += rows[k].coeffs[x] * lambda[k];
                    }
                }
                for (s, &f) in mu.iter().enumerate() {
                    if f != 0.0 {
                        for (&i, &y) in self.path_nodes[s].iter().zip(&self.path_values[s]) {
                            w[i as usize] -= f * y;
                        }
                    }
                }
            }
            factor.backward_into(&mut w, &mut z)?;
            have_z = true;
            report.sweep_ms += clock.now_ms() - t0;
            // Add the most violated rows, a few at a time: many rows violated at first become
            // slack once a few hold.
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
        if !have_z {
            // Every iteration only dropped rows: the unconstrained depth, as a start.
            w.copy_from_slice(w0);
            factor.backward_into(&mut w, &mut z)?;
        }
        self.prev_active.clear();
        self.prev_active.extend(
            (0..rows.len())
                .filter(|&k| in_w[k] && lambda[k] > 0.0)
                .map(|k| rows[k].key),
        );
        self.prev_active.sort_unstable();
        self.prev_active.dedup();
        report.active = self.prev_active.len();
        report.max_violation = rows.iter().map(|r| r.violation(&z)).fold(0.0f64, f64::max);
        report.converged = converged && report.deferred == 0;
        self.depth = z;
        self.w = w;
        self.s_row = s_row;
        Ok(report)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A symmetric positive-definite m × m matrix with every entry non-zero.
    fn spd(m: usize) -> Vec<Vec<f64>> {
        let b: Vec<Vec<f64>> = (0..m)
            .map(|i| {
                (0..m)
                    .map(|j| ((i * 7 + j * 3) % 11) as f64 / 5.0 - 1.0)
                    .collect()
            })
            .collect();
        (0..m)
            .map(|i| {
                (0..m)
                    .map(|j| {
                        let bb: f64 = (0..m).map(|k| b[i][k] * b[j][k]).sum();
                        bb + if i == j { 1.0 } else { 0.0 }
                    })
                    .collect()
            })
            .collect()
    }

    fn factor_of(s: &[Vec<f64>], keep: &[usize]) -> DenseCholesky {
        let mut c = DenseCholesky::default();
        for (a, &i) in keep.iter().enumerate() {
            let row: Vec<f64> = keep[..a].iter().map(|&j| s[i][j]).collect();
            c.append(&row, s[i][i] / (1.0 + REGULARISATION)).unwrap();
        }
        c
    }

    #[test]
    fn deleting_a_row_gives_the_factor_of_what_is_left() {
        let m = 12;
        let s = spd(m);
        let mut c = factor_of(&s, &(0..m).collect::<Vec<_>>());
        let mut keep: Vec<usize> = (0..m).collect();
        // The last row, a middle one, the first: each leaves L Lᵀ equal to S without it.
        for p in [m - 1, 5, 0] {
            assert!(c.delete(p));
            keep.remove(p);
            assert_eq!(c.len(), keep.len());
            for (a, &i) in keep.iter().enumerate() {
                for (b, &j) in keep.iter().enumerate().take(a + 1) {
                    let llt: f64 = (0..=b).map(|k| c.rows[a][k] * c.rows[b][k]).sum();
                    assert!(
                        (llt - s[i][j]).abs() < 1e-10 * s[i][i].abs().max(1.0),
                        "after deleting {p}: (L Lᵀ)[{a}][{b}] = {llt}, S = {}",
                        s[i][j]
                    );
                }
            }
        }
        // It solves like a factor built from the rows that are left.
        let fresh = factor_of(&s, &keep);
        let b: Vec<f64> = (0..keep.len()).map(|i| i as f64 - 3.0).collect();
        let (mut x, mut y) = (b.clone(), b);
        c.solve(&mut x);
        fresh.solve(&mut y);
        for (x, y) in x.iter().zip(&y) {
            assert!((x - y).abs() < 1e-9 * y.abs().max(1.0), "{x} vs {y}");
        }
    }
}
