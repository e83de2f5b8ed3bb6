//! Sparse symmetric positive-definite systems with a fixed pattern: the symbolic Cholesky
//! analysis is done once per pattern, numeric factorisations as often as values change, and
//! solves reuse faer's solver. Built directly as a lower-triangle CSC from an edge list —
//! going through triplets (sort + dedupe of ~12 entries per face) costs more than the
//! factorisation itself on our meshes.

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use faer::{MatMut, Side};
use std::fmt;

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
    pub fn from_edges(n: usize, edges: impl IntoIterator<Item = (usize, usize)>) -> Self {
        let mut cols: Vec<Vec<usize>> = (0..n).map(|j| vec![j]).collect();
        for (i, j) in edges {
            if i != j && i < n && j < n {
                let (lo, hi) = (i.min(j), i.max(j));
                cols[lo].push(hi);
            }
        }
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::new();
        col_ptr.push(0);
        for c in &mut cols {
            c.sort_unstable();
            c.dedup();
            row_idx.extend_from_slice(c);
            col_ptr.push(row_idx.len());
        }
        SpdPattern {
            n,
            col_ptr,
            row_idx,
        }
    }

    pub fn size(&self) -> usize {
        self.n
    }

    pub fn nnz(&self) -> usize {
        self.row_idx.len()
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

/// A Cholesky factorisation over a fixed pattern.
pub struct SpdFactor {
    pattern: SpdPattern,
    symbolic: Option<SymbolicLlt<usize>>,
    llt: Option<Llt<usize, f64>>,
    /// Numeric factorisations done so far.
    pub numeric_count: usize,
}

impl SpdFactor {
    /// Runs the symbolic analysis (ordering, elimination tree) once.
    pub fn analyse(pattern: SpdPattern) -> Result<Self, SolveError> {
        let symbolic = if pattern.n == 0 {
            None
        } else {
            let sym = SymbolicSparseColMat::<usize>::new_checked(
                pattern.n,
                pattern.n,
                pattern.col_ptr.clone(),
                None,
                pattern.row_idx.clone(),
            );
            Some(
                SymbolicLlt::try_new(sym.as_ref(), Side::Lower)
                    .map_err(|e| SolveError::Build(format!("{e:?}")))?,
            )
        };
        Ok(SpdFactor {
            pattern,
            symbolic,
            llt: None,
            numeric_count: 0,
        })
    }

    /// A second factor over the same pattern sharing this one's symbolic analysis (no numeric
    /// factorisation yet).
    pub fn share_symbolic(&self) -> SpdFactor {
        SpdFactor {
            pattern: self.pattern.clone(),
            symbolic: self.symbolic.clone(),
            llt: None,
            numeric_count: 0,
        }
    }

    pub fn pattern(&self) -> &SpdPattern {
        &self.pattern
    }

    /// Numeric factorisation of the matrix with these lower-triangle values.
    pub fn factor(&mut self, values: &[f64]) -> Result<(), SolveError> {
        self.llt = None;
        let Some(symbolic) = &self.symbolic else {
            return Ok(());
        };
        if values.iter().any(|v| !v.is_finite()) {
            return Err(SolveError::NotPositiveDefinite);
        }
        let sym = SymbolicSparseColMat::<usize>::new_checked(
            self.pattern.n,
            self.pattern.n,
            self.pattern.col_ptr.clone(),
            None,
            self.pattern.row_idx.clone(),
        );
        let mat = SparseColMat::new(sym, values.to_vec());
        let llt = Llt::try_new_with_symbolic(symbolic.clone(), mat.as_ref(), Side::Lower)
            .map_err(|_| SolveError::NotPositiveDefinite)?;
        self.llt = Some(llt);
        self.numeric_count += 1;
        Ok(())
    }

    /// Solves `A x = b` in place for each column of `b` (column-major, `ncols` columns).
    pub fn solve_in_place(&self, b: &mut [f64], ncols: usize) -> Result<(), SolveError> {
        let n = self.pattern.n;
        if n == 0 {
            return Ok(());
        }
        let Some(llt) = &self.llt else {
            return Err(SolveError::NotPositiveDefinite);
        };
        let mat = MatMut::from_column_major_slice_mut(&mut b[..n * ncols], n, ncols);
        llt.solve_in_place(mat);
        if b[..n * ncols].iter().any(|v| !v.is_finite()) {
            return Err(SolveError::NonFinite);
        }
        Ok(())
    }
}
