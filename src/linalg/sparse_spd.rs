//! Sparse symmetric positive-definite systems with a fixed pattern: the symbolic Cholesky
//! analysis (faer: AMD ordering, elimination tree) is done once per pattern, numeric
//! factorisations (faer's simplicial LLᵀ) as often as values change. Built directly as a
//! lower-triangle CSC from an edge list — going through triplets (sort + dedupe of ~12 entries
//! per face) costs more than the factorisation itself on our meshes.
//!
//! Solves are the solver's hottest loop (8 columns of back-substitution per xy frame, 2–4 per
//! depth frame, and batches of unit columns when the depth QP caches A⁻¹ entries), so the factor
//! is copied once per factorisation into a layout made for them: u32 indices, the reciprocal
//! diagonal, L by columns (the forward sweep scatters down each column, the backward sweep
//! gathers along it in four partial sums; a second copy by rows, for a gathering forward sweep,
//! was faster on small meshes and slower on large ones, `docs/PERFORMANCE.md`), and right-hand
//! sides interleaved (row-major, `k` values per vertex) so one index load serves every column.
//! That is about twice as fast as faer's general simplicial solve on these meshes (measured;
//! `docs/PERFORMANCE.md`).

use super::buckets::Buckets;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, SymbolicCholesky, SymbolicCholeskyRaw,
    SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Par, Side};
use std::fmt;
use std::sync::Arc;

/// Why a system could not be solved.
#[derive(Debug, Clone, PartialEq)]
pub enum SolveError {
    /// The pattern could not be analysed (out of memory, bad sizes).
    Build(String),
    /// Cholesky failed: the matrix is not positive definite (e.g. a surface with no fixed
    /// vertex, or NaN weights).
    NotPositiveDefinite,
    /// The solution holds NaN or infinity.
    NonFinite,
}

impl fmt::Display for SolveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolveError::Build(m) => write!(f, "the linear system could not be built: {m}"),
            SolveError::NotPositiveDefinite => write!(
                f,
                "the linear system is singular (a surface has nothing holding it in place)"
            ),
            SolveError::NonFinite => write!(f, "the solve produced non-finite values"),
        }
    }
}

impl std::error::Error for SolveError {}

/// The lower triangle (diagonal included) of an `n × n` symmetric pattern, column-compressed,
/// rows sorted within each column.
#[derive(Debug, Clone)]
pub struct SpdPattern {
    n: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
}

impl SpdPattern {
    /// The pattern with the diagonal and every (i, j) of `edges` (either order; duplicates and
    /// self-pairs are fine).
    ///
    /// The columns share one buffer ([`Buckets`]): one vector per column cost more than the
    /// rest of the build on 10k-vertex meshes.
    pub fn from_edges(n: usize, edges: impl IntoIterator<Item = (usize, usize)>) -> Self {
        let lower: Vec<(usize, usize)> = edges
            .into_iter()
            .filter(|&(i, j)| i != j && i < n && j < n)
            .map(|(i, j)| (i.min(j), i.max(j)))
            .collect();
        // Column j's candidates: its diagonal, then every edge whose lower end is j.
        let (start, mut rows) = Buckets::build(n, |sink| {
            for j in 0..n {
                sink(j, j);
            }
            for &(lo, hi) in &lower {
                sink(lo, hi);
            }
        })
        .into_parts();
        // Sort and dedupe each column, compacting in place (the diagonal, the smallest row,
        // comes first).
        let mut col_ptr = Vec::with_capacity(n + 1);
        col_ptr.push(0);
        let mut out = 0;
        for j in 0..n {
            rows[start[j]..start[j + 1]].sort_unstable();
            let mut last = usize::MAX;
            for k in start[j]..start[j + 1] {
                let r = rows[k];
                if r != last {
                    rows[out] = r;
                    out += 1;
                    last = r;
                }
            }
            col_ptr.push(out);
        }
        rows.truncate(out);
        SpdPattern {
            n,
            col_ptr,
            row_idx: rows,
        }
    }

    /// Every off-diagonal entry (i, j), i ≠ j, with its position in the value array: per
    /// vertex, its neighbours in the pattern in increasing order.
    pub fn couplings(&self) -> Vec<Vec<(u32, usize)>> {
        let mut len = vec![0usize; self.n];
        for col in 0..self.n {
            for k in self.col_ptr[col] + 1..self.col_ptr[col + 1] {
                len[col] += 1;
                len[self.row_idx[k]] += 1;
            }
        }
        let mut out: Vec<Vec<(u32, usize)>> = len.iter().map(|&l| Vec::with_capacity(l)).collect();
        // Columns in increasing order: vertex v first receives its neighbours below it (from
        // the earlier columns, in order), then its own column's rows above it.
        for col in 0..self.n {
            for k in self.col_ptr[col] + 1..self.col_ptr[col + 1] {
                let row = self.row_idx[k];
                out[col].push((row as u32, k));
                out[row].push((col as u32, k));
            }
        }
        out
    }

    pub fn size(&self) -> usize {
        self.n
    }

    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// Column pointers and row indices of the lower triangle (CSC).
    pub fn csc(&self) -> (&[usize], &[usize]) {
        (&self.col_ptr, &self.row_idx)
    }

    /// Position of entry (i, j) (either order) in the value array.
    #[inline]
    pub fn index(&self, i: usize, j: usize) -> Option<usize> {
        let (row, col) = if i >= j { (i, j) } else { (j, i) };
        let rows = &self.row_idx[self.col_ptr[col]..self.col_ptr[col + 1]];
        rows.binary_search(&row).ok().map(|k| self.col_ptr[col] + k)
    }

    /// Position of the diagonal entry (i, i): always the first of its column.
    #[inline]
    pub fn diagonal(&self, i: usize) -> usize {
        self.col_ptr[i]
    }

    /// `y += A x` for the symmetric matrix with these lower-triangle `values`.
    pub fn mul_add(&self, values: &[f64], x: &[f64], y: &mut [f64]) {
        for col in 0..self.n {
            for k in self.col_ptr[col]..self.col_ptr[col + 1] {
                let row = self.row_idx[k];
                let v = values[k];
                y[row] += v * x[col];
                if row != col {
                    y[col] += v * x[row];
                }
            }
        }
    }
}

/// Columns solved together by [`SpdFactor::solve_in_place`] (a block of interleaved columns
/// stays in cache: 16 × 8 bytes per vertex).
const BLOCK: usize = 16;

/// The numeric factor in the layout the solves use (see the module notes).
#[derive(Debug, Clone, Default)]
struct Triangular {
    /// `perm[i]`: the original index of permuted row i; `perm_inv` the other way.
    perm: Vec<u32>,
    perm_inv: Vec<u32>,
    inv_diag: Vec<f64>,
    /// Strictly lower L by columns: the forward sweep scatters down a column, the backward
    /// sweep (Lᵀ by rows) gathers along it. Rows in column j are ancestors of j in the
    /// elimination tree.
    col_ptr: Vec<u32>,
    col_rows: Vec<u32>,
    col_vals: Vec<f64>,
    /// Elimination tree (permuted indices): the parent of j is the first row below the
    /// diagonal in column j; `u32::MAX` for a root.
    parent: Vec<u32>,
}

impl Triangular {
    /// From faer's simplicial factor: column pointers, row indices (diagonal first in each
    /// column) and values; `perm_fwd[i]` is the original index of permuted row i. `None`
    /// unless every strict row index of column j lies in `j + 1..n` and the permutation has n
    /// entries below n: the sweeps index by these rows unchecked.
    fn new(
        col_ptr: &[usize],
        row_idx: &[usize],
        values: &[f64],
        perm_fwd: &[usize],
    ) -> Option<Self> {
        let n = col_ptr.len().checked_sub(1)?;
        if perm_fwd.len() != n || perm_fwd.iter().any(|&p| p >= n) || n > u32::MAX as usize {
            return None;
        }
        let strict = values.len().saturating_sub(n);
        let mut t = Triangular {
            perm: perm_fwd.iter().map(|&p| p as u32).collect(),
            perm_inv: vec![0; n],
            inv_diag: vec![0.0; n],
            col_ptr: Vec::with_capacity(n + 1),
            col_rows: Vec::with_capacity(strict),
            col_vals: Vec::with_capacity(strict),
            parent: vec![u32::MAX; n],
        };
        for (i, &p) in t.perm.iter().enumerate() {
            t.perm_inv[p as usize] = i as u32;
        }
        t.col_ptr.push(0);
        for j in 0..n {
            let (a, b) = (col_ptr[j], col_ptr[j + 1]);
            for k in a..b {
                let i = row_idx[k];
                if i == j {
                    t.inv_diag[j] = 1.0 / values[k];
                } else if i <= j || i >= n {
                    return None;
                } else {
                    t.col_rows.push(i as u32);
                    t.col_vals.push(values[k]);
                    t.parent[j] = t.parent[j].min(i as u32);
                }
            }
            t.col_ptr.push(t.col_rows.len() as u32);
        }
        Some(t)
    }

    /// Solves L Lᵀ y = y in place for `K` interleaved columns (`y` is n × K, row-major, in the
    /// permuted order).
    #[inline(never)]
    fn sweep<const K: usize>(&self, y: &mut [f64]) {
        self.forward::<K>(y);
        self.backward::<K>(y);
    }

    /// L y = y in place (scatter down each column).
    fn forward<const K: usize>(&self, y: &mut [f64]) {
        let n = self.inv_diag.len();
        let y = &mut y.as_chunks_mut::<K>().0[..n];
        for j in 0..n {
            let d = self.inv_diag[j];
            let yj = y[j].map(|v| v * d);
            y[j] = yj;
            let (a, b) = (self.col_ptr[j] as usize, self.col_ptr[j + 1] as usize);
            for (&i, &l) in self.col_rows[a..b].iter().zip(&self.col_vals[a..b]) {
                // SAFETY: `Triangular::new` admits no row index at or past n, and `y` has n
                // rows. Unchecked, the two-column inner loop is 10 instructions, not 12: the
                // solves are a third of a frame.
                let yi = unsafe { y.get_unchecked_mut(i as usize) };
                for c in 0..K {
                    yi[c] -= l * yj[c];
                }
            }
        }
    }

    /// Lᵀ y = y in place (gather along each column, last column first).
    ///
    /// Each column's dot product goes into four partial sums, entry k into sum k mod 4: one
    /// running sum made every multiply-add wait for the one before (the sweep is bound by that
    /// latency, not by arithmetic or memory).
    fn backward<const K: usize>(&self, y: &mut [f64]) {
        let n = self.inv_diag.len();
        let y = &mut y.as_chunks_mut::<K>().0[..n];
        for j in (0..n).rev() {
            let (a, b) = (self.col_ptr[j] as usize, self.col_ptr[j + 1] as usize);
            let (rows, vals) = (&self.col_rows[a..b], &self.col_vals[a..b]);
            let mut acc = [[0.0; K]; 4];
            let (rows4, rows_left) = rows.as_chunks::<4>();
            let (vals4, vals_left) = vals.as_chunks::<4>();
            for (r, v) in rows4.iter().zip(vals4) {
                for lane in 0..4 {
                    // SAFETY: as in `forward`.
                    let yi = unsafe { y.get_unchecked(r[lane] as usize) };
                    for c in 0..K {
                        acc[lane][c] += v[lane] * yi[c];
                    }
                }
            }
            for (lane, (&i, &l)) in rows_left.iter().zip(vals_left).enumerate() {
                // SAFETY: as in `forward`.
                let yi = unsafe { y.get_unchecked(i as usize) };
                for c in 0..K {
                    acc[lane][c] += l * yi[c];
                }
            }
            let d = self.inv_diag[j];
            let yj = &mut y[j];
            for c in 0..K {
                let dot = (acc[0][c] + acc[1][c]) + (acc[2][c] + acc[3][c]);
                yj[c] = (yj[c] - dot) * d;
            }
        }
    }

    /// Solves `K` columns interleaved by vertex in `b` (original order), through `work`
    /// (n × K, permuted order); whether every value came out finite.
    fn solve_interleaved<const K: usize>(&self, b: &mut [f64], work: &mut [f64]) -> bool {
        let n = self.perm.len();
        let to = &mut work.as_chunks_mut::<K>().0[..n];
        let from = &b.as_chunks::<K>().0[..n];
        for (d, &p) in to.iter_mut().zip(&self.perm) {
            *d = from[p as usize];
        }
        self.sweep::<K>(work);
        let to = &mut b.as_chunks_mut::<K>().0[..n];
        let from = &work.as_chunks::<K>().0[..n];
        let mut finite = true;
        for (s, &p) in from.iter().zip(&self.perm) {
            finite &= s.iter().all(|v| v.is_finite());
            to[p as usize] = *s;
        }
        finite
    }

    /// [`Self::sweep`] for any width up to [`BLOCK`].
    fn sweep_any(&self, y: &mut [f64], k: usize) {
        match k {
            1 => self.sweep::<1>(y),
            2 => self.sweep::<2>(y),
            3 => self.sweep::<3>(y),
            4 => self.sweep::<4>(y),
            5..=8 => self.sweep::<8>(y),
            _ => self.sweep::<BLOCK>(y),
        }
    }
}

/// Widths the kernels exist for: `k` columns are solved as `padded(k)` (spare columns zero).
fn padded(k: usize) -> usize {
    match k {
        0..=4 => k,
        5..=8 => 8,
        _ => BLOCK,
    }
}

/// A Cholesky factorisation over a fixed pattern.
pub struct SpdFactor {
    pattern: SpdPattern,
    symbolic: Option<Arc<SymbolicCholesky<usize>>>,
    numeric: Option<Triangular>,
    /// Numeric factorisations done so far.
    pub numeric_count: usize,
}

impl SpdFactor {
    /// Runs the symbolic analysis (ordering, elimination tree) once.
    pub fn analyse(pattern: SpdPattern) -> Result<Self, SolveError> {
        let symbolic = if pattern.n == 0 {
            None
        } else {
            let sym = SymbolicSparseColMatRef::<usize>::new_checked(
                pattern.n,
                pattern.n,
                &pattern.col_ptr,
                None,
                &pattern.row_idx,
            );
            let params = CholeskySymbolicParams {
                supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SIMPLICIAL,
                ..Default::default()
            };
            let symbolic =
                factorize_symbolic_cholesky(sym, Side::Lower, SymmetricOrdering::Amd, params)
                    .map_err(|e| SolveError::Build(format!("{e:?}")))?;
            Some(Arc::new(symbolic))
        };
        Ok(SpdFactor {
            pattern,
            symbolic,
            numeric: None,
            numeric_count: 0,
        })
    }

    /// A second factor over the same pattern sharing this one's symbolic analysis (no numeric
    /// factorisation yet).
    pub fn share_symbolic(&self) -> SpdFactor {
        SpdFactor {
            pattern: self.pattern.clone(),
            symbolic: self.symbolic.clone(),
            numeric: None,
            numeric_count: 0,
        }
    }

    pub fn pattern(&self) -> &SpdPattern {
        &self.pattern
    }

    /// Non-zeros of the factor L (diagonal included; 0 before the first factorisation).
    pub fn factor_nnz(&self) -> usize {
        self.numeric
            .as_ref()
            .map_or(0, |t| t.inv_diag.len() + t.col_vals.len())
    }

    /// (height, mean depth) of the elimination tree: a unit right-hand side's forward solve
    /// touches only the vertex's ancestors, so this is what [`Self::unit_forward`] costs.
    pub fn etree_depths(&self) -> (usize, f64) {
        let Some(t) = &self.numeric else {
            return (0, 0.0);
        };
        let n = t.inv_diag.len();
        let mut depth = vec![0usize; n];
        for j in (0..n).rev() {
            if let Some(&d) = t.parent.get(j).and_then(|&p| depth.get(p as usize)) {
                depth[j] = d + 1;
            }
        }
        (
            depth.iter().copied().max().unwrap_or(0),
            depth.iter().sum::<usize>() as f64 / n.max(1) as f64,
        )
    }

    /// Numeric factorisation of the matrix with these lower-triangle values.
    pub fn factor(&mut self, values: &[f64]) -> Result<(), SolveError> {
        self.numeric = None;
        let Some(symbolic) = &self.symbolic else {
            return Ok(());
        };
        if values.len() != self.pattern.nnz() || values.iter().any(|v| !v.is_finite()) {
            return Err(SolveError::NotPositiveDefinite);
        }
        let n = self.pattern.n;
        let SymbolicCholeskyRaw::Simplicial(simplicial) = symbolic.raw() else {
            return Err(SolveError::Build("expected a simplicial factor".into()));
        };
        let sym = SymbolicSparseColMatRef::<usize>::new_checked(
            n,
            n,
            &self.pattern.col_ptr,
            None,
            &self.pattern.row_idx,
        );
        let mat = SparseColMatRef::new(sym, values);
        let mut l_values = vec![0.0; symbolic.len_val()];
        let scratch = symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default());
        let mut mem =
            MemBuffer::try_new(scratch).map_err(|_| SolveError::Build("out of memory".into()))?;
        symbolic
            .factorize_numeric_llt(
                &mut l_values,
                mat,
                Side::Lower,
                Default::default(),
                Par::Seq,
                MemStack::new(&mut mem),
                Default::default(),
            )
            .map_err(|_| SolveError::NotPositiveDefinite)?;
        let identity: Vec<usize>;
        let perm_fwd = match symbolic.perm() {
            Some(p) => p.arrays().0,
            None => {
                identity = (0..n).collect();
                &identity
            }
        };
        self.numeric = Some(
            Triangular::new(
                simplicial.col_ptr(),
                simplicial.row_idx(),
                &l_values,
                perm_fwd,
            )
            .ok_or_else(|| SolveError::Build("the factor's row indices are out of order".into()))?,
        );
        self.numeric_count += 1;
        Ok(())
    }

    /// Solves `A x = b` in place for each column of `b` (column-major, `ncols` columns).
    pub fn solve_in_place(&self, b: &mut [f64], ncols: usize) -> Result<(), SolveError> {
        let mut work = Vec::new();
        self.solve_in_place_with(b, ncols, &mut work)
    }

    /// [`Self::solve_in_place`] with a caller-kept workspace (no allocation once it has grown).
    pub fn solve_in_place_with(
        &self,
        b: &mut [f64],
        ncols: usize,
        work: &mut Vec<f64>,
    ) -> Result<(), SolveError> {
        let n = self.pattern.n;
        if n == 0 || ncols == 0 {
            return Ok(());
        }
        let Some(t) = &self.numeric else {
            return Err(SolveError::NotPositiveDefinite);
        };
        if b.len() < n * ncols {
            return Err(SolveError::Build(format!(
                "{} right-hand-side values for {ncols} columns of {n}",
                b.len()
            )));
        }
        for c0 in (0..ncols).step_by(BLOCK) {
            let k = (ncols - c0).min(BLOCK);
            let w = padded(k);
            work.clear();
            work.resize(n * w, 0.0);
            for (i, &p) in t.perm.iter().enumerate() {
                for c in 0..k {
                    work[i * w + c] = b[(c0 + c) * n + p as usize];
                }
            }
            t.sweep_any(work, w);
            for (i, &p) in t.perm.iter().enumerate() {
                for c in 0..k {
                    b[(c0 + c) * n + p as usize] = work[i * w + c];
                }
            }
        }
        if b[..n * ncols].iter().any(|v| !v.is_finite()) {
            return Err(SolveError::NonFinite);
        }
        Ok(())
    }

    /// Solves `A X = B` in place for `k` ≤ 16 columns interleaved by vertex: `b[v * k + c]` is
    /// column c at vertex v (e.g. xy pairs). `work` is a caller-kept workspace.
    pub fn solve_interleaved(
        &self,
        b: &mut [f64],
        k: usize,
        work: &mut Vec<f64>,
    ) -> Result<(), SolveError> {
        let n = self.pattern.n;
        if n == 0 || k == 0 {
            return Ok(());
        }
        let Some(t) = &self.numeric else {
            return Err(SolveError::NotPositiveDefinite);
        };
        if k > BLOCK || b.len() < n * k {
            return Err(SolveError::Build(format!(
                "{} interleaved values for {k} columns of {n}",
                b.len()
            )));
        }
        let w = padded(k);
        work.clear();
        work.resize(n * w, 0.0);
        // Up to four columns the width is a constant: each vertex's values are copied as one
        // array, not through a `memcpy` call for a run-time length (3 M calls in 60 frames).
        let finite = match k {
            1 => t.solve_interleaved::<1>(b, work),
            2 => t.solve_interleaved::<2>(b, work),
            3 => t.solve_interleaved::<3>(b, work),
            4 => t.solve_interleaved::<4>(b, work),
            _ => {
                for (i, &p) in t.perm.iter().enumerate() {
                    let p = p as usize;
                    work[i * w..i * w + k].copy_from_slice(&b[p * k..p * k + k]);
                }
                t.sweep_any(work, w);
                let mut finite = true;
                for (i, &p) in t.perm.iter().enumerate() {
                    let p = p as usize;
                    let src = &work[i * w..i * w + k];
                    finite &= src.iter().all(|v| v.is_finite());
                    b[p * k..p * k + k].copy_from_slice(src);
                }
                finite
            }
        };
        if finite {
            Ok(())
        } else {
            Err(SolveError::NonFinite)
        }
    }

    /// The forward half of a solve: `w = L⁻¹ P b` (n values in the factor's permuted order) for
    /// one column `b` (original order). With [`Self::backward_into`], `A⁻¹ b = Pᵀ L⁻ᵀ w`; the
    /// depth QP works on `w` so that each active-set iteration costs only a backward sweep.
    pub fn forward_permuted(&self, b: &[f64], w: &mut Vec<f64>) -> Result<(), SolveError> {
        let n = self.pattern.n;
        w.clear();
        if n == 0 {
            return Ok(());
        }
        let Some(t) = &self.numeric else {
            return Err(SolveError::NotPositiveDefinite);
        };
        if b.len() < n {
            return Err(SolveError::Build(format!(
                "{} values for {n} rows",
                b.len()
            )));
        }
        w.extend(t.perm.iter().map(|&p| b[p as usize]));
        t.forward::<1>(w);
        Ok(())
    }

    /// The backward half: `x = Pᵀ L⁻ᵀ w` (original order) from `w` (permuted order; used as
    /// workspace).
    pub fn backward_into(&self, w: &mut [f64], x: &mut [f64]) -> Result<(), SolveError> {
        let n = self.pattern.n;
        if n == 0 {
            return Ok(());
        }
        let Some(t) = &self.numeric else {
            return Err(SolveError::NotPositiveDefinite);
        };
        if w.len() < n || x.len() < n {
            return Err(SolveError::Build(format!(
                "{} values for {n} rows",
                w.len()
            )));
        }
        t.backward::<1>(w);
        let mut finite = true;
        for (i, &p) in t.perm.iter().enumerate() {
            finite &= w[i].is_finite();
            x[p as usize] = w[i];
        }
        if finite {
            Ok(())
        } else {
            Err(SolveError::NonFinite)
        }
    }

    /// `L⁻¹ P e_v` for the unit vector at vertex `v` (original index): non-zero only on the
    /// elimination-tree path from v's row to its root, so it costs that path's columns instead
    /// of a whole solve. Returns the path root first (`nodes`, permuted indices) with the values
    /// (`values`); `scratch` must hold n zeros and is left so. Two vertices' paths share a prefix
    /// (their common ancestors), and (A⁻¹)_{uv} is the dot product of the values over it.
    pub fn unit_forward(
        &self,
        v: u32,
        scratch: &mut [f64],
        nodes: &mut Vec<u32>,
        values: &mut Vec<f64>,
    ) -> Result<(), SolveError> {
        nodes.clear();
        values.clear();
        let n = self.pattern.n;
        if n == 0 {
            return Ok(());
        }
        let Some(t) = &self.numeric else {
            return Err(SolveError::NotPositiveDefinite);
        };
        let (Some(&start), true) = (t.perm_inv.get(v as usize), scratch.len() >= n) else {
            return Err(SolveError::Build(format!("vertex {v} of {n}")));
        };
        let mut j = start as usize;
        scratch[j] = 1.0;
        loop {
            let yj = scratch[j] * t.inv_diag[j];
            scratch[j] = 0.0;
            nodes.push(j as u32);
            values.push(yj);
            for k in t.col_ptr[j] as usize..t.col_ptr[j + 1] as usize {
                scratch[t.col_rows[k] as usize] -= t.col_vals[k] * yj;
            }
            match t.parent[j] {
                u32::MAX => break,
                p => j = p as usize,
            }
        }
        nodes.reverse();
        values.reverse();
        if values.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(SolveError::NonFinite)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{SpdPattern, Triangular};

    /// The sweeps read rows unchecked, so a factor with a row index out of place is refused.
    #[test]
    fn a_factor_with_a_row_out_of_place_is_refused() {
        // L of a 3 × 3 system: column 0 has rows 0, 1, 2; column 1 rows 1, 2; column 2 row 2.
        let col_ptr = [0, 3, 5, 6];
        let values = [2.0, 0.5, 0.25, 1.5, 0.1, 1.0];
        let good = Triangular::new(&col_ptr, &[0, 1, 2, 1, 2, 2], &values, &[2, 0, 1]).unwrap();
        let mut y = [1.0, 2.0, 3.0];
        good.sweep::<1>(&mut y);
        // L Lᵀ y gives back the right-hand side.
        let l = [[2.0, 0.0, 0.0], [0.5, 1.5, 0.0], [0.25, 0.1, 1.0]];
        let lt_y: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|k| l[k][i] * y[k]).sum())
            .collect();
        for (i, b) in [1.0, 2.0, 3.0].iter().enumerate() {
            let l_lt_y: f64 = (0..3).map(|k| l[i][k] * lt_y[k]).sum();
            assert!((l_lt_y - b).abs() < 1e-12, "row {i}: {l_lt_y}");
        }
        for rows in [[0, 1, 3, 1, 2, 2], [0, 1, 2, 1, 0, 2], [0, 1, 2, 1, 2, 7]] {
            assert!(
                Triangular::new(&col_ptr, &rows, &values, &[2, 0, 1]).is_none(),
                "{rows:?}"
            );
        }
        assert!(Triangular::new(&col_ptr, &[0, 1, 2, 1, 2, 2], &values, &[2, 0, 3]).is_none());
        assert!(Triangular::new(&col_ptr, &[0, 1, 2, 1, 2, 2], &values, &[2, 0]).is_none());
    }

    #[test]
    fn a_pattern_holds_each_pair_once_in_order_with_the_diagonal_first() {
        // Duplicates, both orders, a self-pair and an out-of-range vertex.
        let edges = [
            (3, 0),
            (0, 3),
            (1, 2),
            (2, 2),
            (4, 1),
            (1, 4),
            (0, 9),
            (2, 1),
        ];
        let p = SpdPattern::from_edges(5, edges);
        let (col_ptr, rows) = p.csc();
        let columns: Vec<&[usize]> = (0..5).map(|j| &rows[col_ptr[j]..col_ptr[j + 1]]).collect();
        assert_eq!(
            columns,
            vec![&[0, 3][..], &[1, 2, 4][..], &[2][..], &[3][..], &[4][..]]
        );
        assert_eq!(p.nnz(), 8);
        for j in 0..5 {
            assert_eq!(rows[p.diagonal(j)], j);
        }
        assert_eq!(p.index(3, 0), p.index(0, 3));
        assert!(p.index(2, 4).is_none());
    }

    #[test]
    fn couplings_list_every_neighbour_once_sorted_with_its_entry() {
        let edges = [(0, 1), (1, 2), (2, 0), (2, 3), (3, 2), (4, 0)];
        let p = SpdPattern::from_edges(5, edges);
        let c = p.couplings();
        let expected: [&[u32]; 5] = [&[1, 2, 4], &[0, 2], &[0, 1, 3], &[2], &[0]];
        for (v, want) in expected.iter().enumerate() {
            let got: Vec<u32> = c[v].iter().map(|&(j, _)| j).collect();
            assert_eq!(&got[..], *want, "vertex {v}");
            for &(j, e) in &c[v] {
                assert_eq!(Some(e), p.index(v, j as usize));
            }
        }
    }
}
