//! The factorised system of one solver half with its pinned vertices eliminated: shared by the
//! xy and z halves, which differ only in their values (xy or depth regulariser) and targets.

use super::rest::RestModel;
use crate::linalg::sparse_spd::{SolveError, SpdFactor};
use glam::DVec2;

/// `A` with pinned rows eliminated, numerically re-factorised only when the pinned set changes.
pub struct PinnedSystem {
    pub factor: SpdFactor,
    pinned: Vec<bool>,
    /// Depth values (`base_values_z`) rather than xy values.
    depth: bool,
    factorizations: usize,
    /// Factorisations already reported by a step.
    reported: usize,
}

impl PinnedSystem {
    /// No pins yet; `symbolic` supplies the shared symbolic analysis.
    pub fn new(rest: &RestModel, symbolic: &SpdFactor, depth: bool) -> Result<Self, SolveError> {
        let mut factor = symbolic.share_symbolic();
        let pinned = vec![false; rest.vertex_count()];
        factor.factor(&rest.pinned_values(&pinned, depth))?;
        Ok(PinnedSystem {
            factor,
            pinned,
            depth,
            factorizations: 0,
            reported: 0,
        })
    }

    /// Pins `vertices`; returns whether the pinned set changed (and so the factor).
    pub fn pin(
        &mut self,
        rest: &RestModel,
        vertices: impl IntoIterator<Item = u32>,
    ) -> Result<bool, SolveError> {
        let pinned = rest.pinned_mask(vertices);
        if pinned == self.pinned {
            return Ok(false);
        }
        self.factor
            .factor(&rest.pinned_values(&pinned, self.depth))?;
        self.factorizations += 1;
        self.pinned = pinned;
        Ok(true)
    }

    /// Eliminates pinned vertices from one right-hand-side column: free rows lose the pinned
    /// couplings times the targets, pinned rows become the targets. Each pinned vertex must be
    /// listed once (the solvers' `set_pins` see to it).
    pub fn eliminate(
        &self,
        rest: &RestModel,
        rhs: &mut [f64],
        targets: impl Iterator<Item = (u32, f64)> + Clone,
    ) {
        let values = if self.depth {
            &rest.base_values_z
        } else {
            &rest.base_values
        };
        for (p, t) in targets.clone() {
            for &(i, e) in &rest.couplings[p as usize] {
                if !self.pinned[i as usize] {
                    rhs[i as usize] -= values[e] * t;
                }
            }
        }
        for (p, t) in targets {
            rhs[p as usize] = t;
        }
    }

    /// [`Self::eliminate`] for xy pairs interleaved by vertex (`rhs[2v]`, `rhs[2v + 1]`).
    pub fn eliminate_xy(&self, rest: &RestModel, rhs: &mut [f64], targets: &[(u32, DVec2)]) {
        let values = if self.depth {
            &rest.base_values_z
        } else {
            &rest.base_values
        };
        for &(p, t) in targets {
            for &(i, e) in &rest.couplings[p as usize] {
                if !self.pinned[i as usize] {
                    let i = i as usize;
                    rhs[2 * i] -= values[e] * t.x;
                    rhs[2 * i + 1] -= values[e] * t.y;
                }
            }
        }
        for &(p, t) in targets {
            rhs[2 * p as usize] = t.x;
            rhs[2 * p as usize + 1] = t.y;
        }
    }

    pub fn factorizations(&self) -> usize {
        self.factorizations
    }

    /// Factorisations since the last call.
    pub fn take_new_factorizations(&mut self) -> usize {
        self.factorizations - std::mem::replace(&mut self.reported, self.factorizations)
    }
}
