//! The z half, "ARAP-L" proper: depth that keeps the rest mesh's depth differentials (rotations
//! about the view axis leave them unchanged) subject to the layering inequalities, with the
//! attachments' z rows as stiff couplings and xyz pins (if any) as hard constraints. Given the
//! latest xy it rebuilds the layering rows and solves the depth QP. The depth it shows is the
//! QP's with any fold the layering made eased ([`FoldRelief`]).

use super::depth_qp::{DepthQp, QpReport};
use super::layer_order::LayerOrder;
use super::layering::{LayerRow, LayerSearch};
use super::pinned::PinnedSystem;
use super::pins::first_per_vertex;
use super::rest::RestModel;
use super::{Budget, PhaseTimes, StepReport};
use crate::clock::Clock;
use crate::linalg::buckets::Buckets;
use crate::linalg::sparse_spd::{SolveError, SpdFactor};
use crate::mesh::unfold::{EaseLimits, FoldRelief};
use crate::mesh::VertexRole;
use glam::{DQuat, DVec2, DVec3};
use std::sync::Arc;

/// The z solver. Depth is model-space px (into the screen).
pub struct ZSolver {
    rest: Arc<RestModel>,
    system: PinnedSystem,
    targets: Vec<(u32, f64)>,
    pub xy: Vec<DVec2>,
    /// The depth shown (px): the QP's, folds eased.
    pub z: Vec<f64>,
    /// The QP's own depth, which the next step starts from: easing is for the eye, so the
    /// depth solve (its proximal term, the layering search, the settle test) never reads it.
    solved: Vec<f64>,
    relief: Relief,
    rotations: Option<Vec<DQuat>>,
    search: LayerSearch,
    rows: Vec<LayerRow>,
    qp: DepthQp,
    /// The forward half of the unconstrained depth solve, L⁻¹ P r (kept between frames).
    w0: Vec<f64>,
    /// The right-hand side and the factorisation count `w0` was computed for: with planar
    /// rotations and no breathing r is the same every frame, and its forward sweep (a fifth
    /// of the depth step's sparse work) is skipped.
    w0_of: (Vec<f64>, usize),
    /// The buffer each step's right-hand side is built in (swapped with `w0_of`'s when that
    /// one is replaced), so no step allocates one.
    rhs: Vec<f64>,
    pub last: QpReport,
    pub times: PhaseTimes,
    /// Breathing: the factor on each rest edge vector (per adjacency entry) and the planar
    /// depth right-hand side built with it; `None` at rest size.
    breath: Option<(Vec<f64>, Vec<f64>)>,
    /// The depth order kept (the drawn one unless a layer key turns a pair round).
    order: LayerOrder,
}

/// Easing the layering's folds (module docs), with its per-frame buffers.
#[derive(Debug, Clone, Default)]
struct Relief {
    /// Watches the edges with both ends on a drawn contour or a seam, where every fold seen lay.
    folds: FoldRelief,
    /// The vertices whose depth easing may change: all but an attachment's (an attached
    /// part's anchored vertices and the host triangles' corners they are tied to); per frame,
    /// less depth pins, and a layering row's vertices only while their rows hold.
    free: Vec<bool>,
    movable: Vec<bool>,
    /// Interior and seam vertices (not drawn contours), and those of them movable this frame.
    inner: Vec<bool>,
    inner_movable: Vec<bool>,
    posed: Vec<DVec3>,
    /// Depth shown − depth solved, per vertex, after the last frame.
    offset: Vec<f64>,
    /// Whether any offset is left.
    eased: bool,
}

/// How much easing may do per pass (two a frame at most): about a millisecond where a frame
/// is folded everywhere, and no vertex further than two of its edge lengths from the QP's
/// depth, so the depth shown stays with the solve. Measured at the default density on 200
/// settled generated characters (45 fold without easing) and 120 frames of a drag on seven
/// that fold (714 folded frames without), moving interior vertices only: uncapped, 11
/// characters folded, but eased vertices wandered up to 330 px in the drag; one edge length,
/// 19; two, 15 characters and 334 folded frames; half an edge length, 31. Two, with seams and
/// rows' triangle corners free too: 4 and 287. Then, for the folds left, a second pass with
/// drawn contours free too (a row's own contour vertex under its row's rule): 1 and 148 (in
/// one pass with everything free: 2 and 145, but one of 100 hostile-set characters that had
/// eased folded at 151°).
const RELIEF: EaseLimits = EaseLimits {
    trials: 20_000,
    rounds: 8,
    reach_edges: 2.0,
};

/// The share of last frame's easing a frame starts from. Started from nothing, the easing of
/// a moving fold jumped 1–5 px (median) from one frame to the next; started from 0.9 of the
/// last, 0.1–1.2 px, and an easing no longer needed is under 2 % of itself within 40 frames.
const RELIEF_FADE: f64 = 0.9;

impl Relief {
    fn new(rest: &RestModel) -> Relief {
        let model = &rest.model;
        let roles = &model.vertex_role;
        let folds = FoldRelief::new(roles.len(), &model.faces, |v| {
            roles[v as usize] != VertexRole::Interior
        });
        // Free: every vertex but an attachment's, the attached part's anchored vertices and
        // the corners of the host triangles they are tied to (the part would stand off its
        // host). Drawn contours are free too: their depth is not seen in the drawn view, and a
        // rim that a layering row holds is where most folds left after easing the rest lay.
        let mut free = vec![true; roles.len()];
        for &(a, f, _) in model.attachments.iter().flat_map(|a| &a.anchors) {
            for &v in model
                .faces
                .get(f as usize)
                .into_iter()
                .flatten()
                .chain([&a])
            {
                if let Some(x) = free.get_mut(v as usize) {
                    *x = false;
                }
            }
        }
        let inner: Vec<bool> = roles
            .iter()
            .map(|&r| matches!(r, VertexRole::Interior | VertexRole::Seam))
            .collect();
        Relief {
            folds,
            inner_movable: inner.clone(),
            inner,
            movable: free.clone(),
            offset: vec![0.0; free.len()],
            free,
            posed: Vec::new(),
            eased: false,
        }
    }

    /// Sets `movable` for this frame's easing — free vertices less depth pins — and returns
    /// the layering rows through each vertex (as the row's contour vertex or a triangle
    /// corner), rim rows left out.
    fn prepare(&mut self, rows: &[LayerRow], pins: &[(u32, f64)]) -> Buckets<u32> {
        self.movable.copy_from_slice(&self.free);
        for &(v, _) in pins {
            if let Some(m) = self.movable.get_mut(v as usize) {
                *m = false;
            }
        }
        // Rim rows are the solve's alone (see `layering`): the easing may move a ring past
        // its contour, or a fold held one ring in would stay.
        Buckets::build(self.free.len(), |sink| {
            for (k, r) in rows.iter().enumerate().filter(|(_, r)| !r.is_rim()) {
                for &v in &r.vertices {
                    sink(v as usize, k as u32);
                }
            }
        })
    }

    /// The depth shown, `z` (equal to `solved`, the QP's, on entry), eased where the pose
    /// folds it. A depth pin keeps its depth; a layering row's vertices move only while the
    /// row holds as well as solved. The last frame's easing is the start, fading (row vertices
    /// start from the solve): from frame to frame the depth shown moves as the solve does, and
    /// an easing no longer needed fades out instead of snapping back.
    fn ease(
        &mut self,
        xy: &[DVec2],
        solved: &[f64],
        z: &mut [f64],
        rows: &[LayerRow],
        pins: &[(u32, f64)],
    ) {
        let n = z.len();
        if xy.len() != n || solved.len() != n || self.free.len() != n {
            return;
        }
        if self.offset.len() != n {
            self.offset = vec![0.0; n];
            self.eased = false;
        }
        // Most frames have nothing to fade and no fold: one scan of the watched edges, and
        // neither the movable set nor the posed positions is built.
        let mut corners = None;
        if self.eased {
            let rows_of = self.prepare(rows, pins);
            for v in 0..n {
                let o = &mut self.offset[v];
                let carry = self.movable[v] && rows_of.of(v).is_empty();
                *o = if carry && o.abs() > 1e-3 {
                    *o * RELIEF_FADE
                } else {
                    0.0
                };
                z[v] = solved[v] + *o;
            }
            corners = Some(rows_of);
        }
        let folded = self.folds.folded(|v| xy[v as usize].extend(z[v as usize]));
        if folded.is_empty() {
            self.eased = self.offset.iter().any(|&o| o != 0.0);
            return;
        }
        let rows_of = match corners {
            Some(r) => r,
            None => self.prepare(rows, pins),
        };
        self.posed.clear();
        self.posed
            .extend(xy.iter().zip(z.iter()).map(|(p, &d)| p.extend(d)));
        // A row's vertex may move while the row holds as well as solved (as it was, or within
        // 1e-9 px of holding).
        let allowed: Vec<f64> = rows
            .iter()
            .map(|r| r.violation(solved).max(0.0) + 1e-9)
            .collect();
        let admit = |v: u32, p: &[DVec3]| {
            rows_of
                .of(v as usize)
                .iter()
                .all(|&k| rows[k as usize].violation_by(|u| p[u].z) <= allowed[k as usize])
        };
        // Interior and seam vertices first, as far as they go; then drawn contours too, for
        // the folds left.
        for (k, v) in self.movable.iter().enumerate() {
            self.inner_movable[k] = *v && self.inner[k];
        }
        self.folds.ease(
            &mut self.posed,
            &folded,
            &self.inner_movable,
            RELIEF,
            Some(solved),
            &admit,
        );
        let left = self.folds.folded(|v| self.posed[v as usize]);
        self.folds.ease(
            &mut self.posed,
            &left,
            &self.movable,
            RELIEF,
            Some(solved),
            &admit,
        );
        for (v, p) in self.posed.iter().enumerate() {
            z[v] = p.z;
            self.offset[v] = p.z - solved[v];
        }
        self.eased = self.offset.iter().any(|&o| o != 0.0);
    }
}

impl ZSolver {
    /// A solver over `rest`; `symbolic` is a factor whose symbolic analysis of `rest.pattern`
    /// can be shared (the analysis is the expensive part of setting up).
    pub fn new(rest: Arc<RestModel>, symbolic: &SpdFactor) -> Result<ZSolver, SolveError> {
        let system = PinnedSystem::new(&rest, symbolic, true)?;
        Ok(ZSolver {
            xy: rest.rest.iter().map(|p| p.truncate()).collect(),
            z: rest.rest.iter().map(|p| p.z).collect(),
            solved: rest.rest.iter().map(|p| p.z).collect(),
            relief: Relief::new(&rest),
            search: LayerSearch::new(&rest),
            rest,
            system,
            targets: Vec::new(),
            rotations: None,
            rows: Vec::new(),
            qp: DepthQp::default(),
            w0: Vec::new(),
            w0_of: (Vec::new(), usize::MAX),
            rhs: Vec::new(),
            last: QpReport::default(),
            times: PhaseTimes::default(),
            breath: None,
            order: LayerOrder::drawn(),
        })
    }

    /// Depth pins (xyz pins only; xy pins leave depth free). Re-factorises only when the set
    /// changes, which also drops the cached inverse block. Out-of-range vertices and non-finite
    /// targets are ignored; a vertex listed twice keeps its first target.
    pub fn set_pins(&mut self, pins: &[(u32, f64)]) -> Result<(), SolveError> {
        let rest = Arc::clone(&self.rest);
        let targets = first_per_vertex(pins, rest.vertex_count(), |t| t.is_finite());
        if self.system.pin(&rest, targets.iter().map(|&(v, _)| v))? {
            self.qp.invalidate();
        }
        self.targets = targets;
        Ok(())
    }

    /// Each part's rest shape scaled by `part_scales[part]` (breathing; see
    /// [`super::xy::XySolver::set_part_scales`]): depth keeps the scaled rest differentials, so
    /// a breathing part thickens as it widens.
    pub fn set_part_scales(&mut self, part_scales: &[f64]) {
        self.breath = self.rest.edge_scales(part_scales).map(|sigma| {
            let (_, depth) = self.rest.scaled_edge_sums(&sigma);
            (sigma, depth)
        });
    }

    /// The depth order to keep from the next step on (layer keys; see [`LayerOrder`]).
    pub fn set_layer_order(&mut self, order: LayerOrder) {
        self.order = order;
    }

    /// The depth order kept.
    pub fn layer_order(&self) -> &LayerOrder {
        &self.order
    }

    /// The rest model solved over.
    pub fn rest_model(&self) -> &RestModel {
        &self.rest
    }

    /// The latest xy from the xy solver.
    pub fn set_xy(&mut self, xy: &[DVec2]) {
        if xy.len() == self.xy.len() {
            self.xy.copy_from_slice(xy);
        }
    }

    /// Rotations for full 3D mode (from the xy solver's local step); `None` for planar.
    pub fn set_rotations(&mut self, r: Option<&[DQuat]>) {
        self.rotations = r.map(|r| r.to_vec());
    }

    pub fn numeric_factorizations(&self) -> usize {
        self.system.factorizations()
    }

    pub fn reset(&mut self) {
        self.xy = self.rest.rest.iter().map(|p| p.truncate()).collect();
        self.z = self.rest.rest.iter().map(|p| p.z).collect();
        self.solved.clone_from(&self.z);
        self.relief.offset.fill(0.0);
        self.relief.eased = false;
    }

    /// The QP's own depth (px) from the last step, before its folds were eased for showing.
    pub fn solved(&self) -> &[f64] {
        &self.solved
    }

    /// The current layering rows (after the last step).
    pub fn rows(&self) -> &[LayerRow] {
        &self.rows
    }

    /// One depth solve: layering rows on the current xy, then the QP, within the budget.
    pub fn step(&mut self, budget: Budget, clock: &dyn Clock) -> Result<StepReport, SolveError> {
        let start = clock.now_ms();
        let deadline = start + budget.ms;
        let rest = Arc::clone(&self.rest);
        let n = rest.vertex_count();
        let mut r = std::mem::take(&mut self.rhs);
        r.clear();
        r.resize(n, 0.0);
        let sigma = self.breath.as_ref().map(|b| &b.0[..]);
        match &self.rotations {
            Some(rot) => {
                for i in 0..n {
                    let pi = rest.rest[i];
                    let mut b = 0.0;
                    for k in rest.adj_ptr[i] as usize..rest.adj_ptr[i + 1] as usize {
                        let (j, w) = (rest.adj[k] as usize, rest.adj_w[k]);
                        let e = (pi - rest.rest[j]) * sigma.map_or(1.0, |s| s[k]);
                        b += 0.5 * w * (rot[i] * e + rot[j] * e).z;
                    }
                    // Toward the current depth: with full rotations depth carries the pose
                    // out of the image plane, and a pull toward rest would damp it.
                    r[i] = b + rest.prox_z[i] * self.solved[i];
                }
            }
            // Planar rotations keep depth differentials: the edge part is constant, and the
            // proximal pull is toward rest depth (see `SolverParams::depth_proximal`).
            None => {
                let depth_rhs = self
                    .breath
                    .as_ref()
                    .map_or(&rest.depth_rhs[..], |b| &b.1[..]);
                for i in 0..n {
                    r[i] = depth_rhs[i] + rest.prox_z[i] * rest.rest[i].z;
                }
            }
        }
        self.system
            .eliminate(&rest, &mut r, self.targets.iter().copied());
        let t1 = clock.now_ms();
        self.times.rhs += t1 - start;
        // Only the forward half here: the QP finishes each candidate depth with a backward
        // sweep (see depth_qp).
        let factorizations = self.system.factorizations();
        if self.w0_of.1 != factorizations || self.w0_of.0 != r {
            self.system.factor.forward_permuted(&r, &mut self.w0)?;
            // The old right-hand side becomes the next step's buffer.
            std::mem::swap(&mut self.w0_of.0, &mut r);
            self.w0_of.1 = factorizations;
        }
        self.rhs = r;
        let t2 = clock.now_ms();
        self.times.back_substitution += t2 - t1;
        self.search
            .rows(&rest, &self.xy, &self.solved, &self.order, &mut self.rows);
        let t3 = clock.now_ms();
        self.times.correspondence += t3 - t2;
        let qp = self.qp.solve(
            &self.rows,
            &self.w0,
            &self.system.factor,
            budget.iterations.unwrap_or(rest.params.qp_iterations),
            clock,
            deadline,
        )?;
        self.times.active_set += clock.now_ms() - t3 - qp.sweep_ms;
        self.times.back_substitution += qp.sweep_ms;
        let displacement = self
            .qp
            .depth()
            .iter()
            .zip(&self.solved)
            .map(|(a, b)| (a - b).abs())
            .sum::<f64>()
            / n.max(1) as f64;
        self.qp.swap_depth(&mut self.solved);
        self.z.clone_from(&self.solved);
        let t4 = clock.now_ms();
        self.relief.ease(
            &self.xy,
            &self.solved,
            &mut self.z,
            &self.rows,
            &self.targets,
        );
        self.times.relief += clock.now_ms() - t4;
        self.last = qp;
        Ok(StepReport {
            iterations: qp.iterations,
            max_violation: qp.max_violation,
            active_constraints: qp.active,
            numeric_factorizations: self.system.take_new_factorizations(),
            displacement,
            converged: qp.converged,
            ms: clock.now_ms() - start,
        })
    }

    /// Depth part of the ARAP energy: Σ_i Σ_j w_ij ((z_i − z_j) − (p_i − p_j)_z)² (planar).
    pub fn energy(&self) -> f64 {
        let rest = &*self.rest;
        let n = rest.vertex_count();
        let (z, rz) = (&self.solved[..n], &rest.rest[..n]);
        let sigma = self.breath.as_ref().map(|b| &b.0[..]);
        let mut e = 0.0;
        for i in 0..n {
            for k in rest.adj_ptr[i] as usize..rest.adj_ptr[i + 1] as usize {
                let j = rest.adj[k] as usize;
                let d = (z[i] - z[j]) - (rz[i].z - rz[j].z) * sigma.map_or(1.0, |s| s[k]);
                e += rest.adj_w[k] * d * d;
            }
        }
        e
    }
}
