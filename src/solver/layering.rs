//! Layering constraints (paper eq. 9), found on the current deformed mesh.
//!
//! For each drawn-contour vertex v of part P, among the parts whose surface lies under v in xy
//! (exact point-in-triangle over a grid sized to the model), only the nearest layer on each side
//! of P in depth order is used (paper §5):
//! - the nearest part Q **behind** P: v must stay in front of Q's *front* surface,
//!   `z_v ≤ z_Q(v) − margin`;
//! - the nearest part Q **in front of** P: v must stay behind Q's *back* surface,
//!   `z_v ≥ z_Q(v) + margin`.
//!
//! Model z points into the screen, so "in front" is the smaller z. Triangles touching v or its
//! one-ring are skipped (where a limb grows out of its host they are the same surface), the
//! margin fades to 0 toward seam ends, and a part attached to a host by equalities gets no
//! layering against that host; a part drawn between the two in depth is held against the
//! attached part's side that shows (its far side is sunk into the host). A host's contour
//! vertex within reach of a crotch is held against the child's far surface instead of its near
//! one, and any contour vertex there against the far (front) surface of every part in front of
//! it (it may lie inside those parts there, hidden by them; see [`RestModel::crotch_partner`]).
//!
//! Rim rows: a contour vertex held in front of the layer behind also keeps its own front
//! ring (its part's interior neighbours on the front side) in front of it, `z_f − z_v ≤ 0`,
//! and one held behind the layer in front keeps its back ring behind it. Why: the depth energy
//! is a membrane's (planar rotations keep depth differences), under which a row pushing one
//! contour vertex makes a spike, not a bulge; pushed past its own ring, the rim turns inside
//! out and its two faces fold onto each other (150–170° on 1.6 % of settled generated
//! characters). The rows are only the solve's: the fold easing of the depth shown may move a
//! ring vertex past them ([`LayerRow::is_rim`]), since holding the ring there moves a fold
//! one ring in, where only the easing can relieve it. With full rotations there are none: a
//! part turned out of the image plane may rightly have its front ring behind its contour.
//!
//! "Behind" and "in front" are the drawn order unless a [`LayerOrder`] turns a pair round (a
//! layer key); a turned pair's rows are loosened by its slack while the parts pass through
//! each other.

use super::face_grid::FaceGrid;
use super::layer_order::LayerOrder;
use super::rest::RestModel;
use crate::geometry::triangle_grid::{barycentric, cell_of_two_mean_edges};
use crate::linalg::buckets::Buckets;
use crate::mesh::VertexRole;
use crate::sketch::Side;
use glam::DVec2;

/// One inequality `Σ_a coeff[a] · z[vertex[a]] ≤ bound` (px).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LayerRow {
    pub vertices: [u32; 4],
    pub coeffs: [f64; 4],
    pub bound: f64,
    /// (contour vertex, 0 = against the layer behind, 1 = against the layer in front; 2, 3:
    /// a blending pair's old order) or, for rim rows, (the ring vertex's adjacency entry, 4 =
    /// front ring, 5 = back ring): stable across frames, for warm starts.
    pub key: (u32, u8),
}

/// Key kinds of rim rows (see the module's doc).
const RIM_FRONT: u8 = 4;
const RIM_BACK: u8 = 5;

/// A contour vertex gets its rim rows while its layer's row is violated, or slack by less than
/// this at the current depth (px): a row slacker than that does not push this frame.
const RIM_REACH_PX: f64 = 4.0;

/// A face corner weighing less than this in a row is left out of it. Why: a row can be met by
/// moving any of its vertices, each by the violation over its weight; where the others are
/// held (attachment equalities, other rows), a corner of weight 1e-4 is moved 10,000 times the
/// violation: one settled generated character had a vertex 570 px off its neighbours' mean.
const MIN_WEIGHT: f64 = 1e-3;

impl LayerRow {
    /// A rim row (a contour vertex's own ring kept on its side of it), not a layer's.
    pub fn is_rim(&self) -> bool {
        self.key.1 >= RIM_FRONT
    }

    /// How far the row is violated (px; ≤ 0 when satisfied).
    pub fn violation(&self, z: &[f64]) -> f64 {
        self.violation_by(|v| z[v])
    }

    /// [`Self::violation`] with each vertex's depth (px) from `z_of(vertex)`.
    pub fn violation_by(&self, z_of: impl Fn(usize) -> f64) -> f64 {
        let mut s = 0.0;
        for a in 0..4 {
            s += self.coeffs[a] * z_of(self.vertices[a] as usize);
        }
        s - self.bound
    }
}

/// Reusable state for the search: the face grid, updated (not rebuilt) from frame to frame.
#[derive(Debug, Default)]
pub struct LayerSearch {
    grid: FaceGrid,
    cell: f64,
    /// Per part: its depth extent at rest (px), for a turned pair's slack.
    depth_extent: Vec<f64>,
    /// Per part lying on a host (attachment equalities): its side sunk into the host (the
    /// back of a part on its host's front).
    sunk: Vec<Option<Side>>,
    /// Parallel to `rest.contour`: each contour vertex's ring on its own part, as (adjacency
    /// entry, neighbour, on the front side).
    rims: Buckets<(u32, u32, bool)>,
}

impl LayerSearch {
    pub fn new(rest: &RestModel) -> LayerSearch {
        let m = &rest.model;
        let mut lo = vec![f64::INFINITY; m.parts.len()];
        let mut hi = vec![f64::NEG_INFINITY; m.parts.len()];
        for (p, &part) in rest.rest.iter().zip(&m.vertex_part) {
            if let (Some(l), Some(h)) = (lo.get_mut(part as usize), hi.get_mut(part as usize)) {
                *l = l.min(p.z);
                *h = h.max(p.z);
            }
        }
        let mut sunk = vec![None; m.parts.len()];
        for a in &m.attachments {
            if let Some(s) = sunk.get_mut(a.part) {
                *s = Some(match a.host_side {
                    Side::Front => Side::Back,
                    Side::Back => Side::Front,
                });
            }
        }
        LayerSearch {
            sunk,
            rims: rims(rest),
            grid: FaceGrid::default(),
            cell: cell_of_two_mean_edges(&m.faces, |v| rest.rest[v].truncate()),
            depth_extent: lo
                .iter()
                .zip(&hi)
                .map(|(l, h)| if h > l { h - l } else { 0.0 })
                .collect(),
        }
    }

    /// Full rebuilds of the face grid so far (the rest are updates).
    pub fn grid_rebuilds(&self) -> usize {
        self.grid.rebuilds
    }

    /// How far a turned pair's rows are loosened at slack 1 (px): both parts' depth extents
    /// and twice the margin, so that no row of the pair binds wherever the two are.
    fn reach(&self, p: u32, q: u32, margin: f64) -> f64 {
        let extent = |k: u32| self.depth_extent.get(k as usize).copied().unwrap_or(0.0);
        extent(p) + extent(q) + 2.0 * margin
    }

    /// Finds the rows for positions `xy` (px) and depths `z` (used only to pick the most
    /// restrictive of several overlapping triangles of one surface; equal depths go to the
    /// lower face index, so the rows do not depend on the grid's candidate order), keeping the
    /// parts in `order`.
    ///
    /// A pair on its way from one order to the other (slack above 0) gets rows both ways: the
    /// order it is going to, loosened by its slack, and the order it comes from, loosened by
    /// the rest. Between them the pair's depth is held in a window that slides from the old
    /// order to the new one as the slack falls, so the parts pass through each other at the
    /// pace of the blend.
    pub fn rows(
        &mut self,
        rest: &RestModel,
        xy: &[DVec2],
        z: &[f64],
        order: &LayerOrder,
        out: &mut Vec<LayerRow>,
    ) {
        out.clear();
        let m = &rest.model;
        self.grid.update(xy, &m.faces, self.cell);
        let margin = rest.params.margin;
        let blending = order.pairs.iter().any(|o| o.slack > 0.0);
        // With full rotations a part may turn its front ring behind its own contour.
        let rims_on = !rest.params.full_rotations;
        let per_contour = rest.crotch_partner.iter().zip(&rest.near_crotch);
        for (ci, (&(v, part), (&crotch, &near_crotch))) in
            rest.contour.iter().zip(per_contour).enumerate()
        {
            let p = xy[v as usize];
            if !p.is_finite() {
                continue;
            }
            // Best (part, face, weights, depth) behind and in front.
            let mut behind: Option<(u32, u32, [f64; 3], f64)> = None;
            let mut front: Option<(u32, u32, [f64; 3], f64)> = None;
            for &f in self.grid.candidates(p) {
                // Cheap rejections first: most candidates are the vertex's own part.
                let (q, side) = rest.face_owner[f as usize];
                if q == part {
                    continue;
                }
                let q_behind = order.in_front(part, q);
                // The surface of `q` facing `v`, or next to a crotch the one beyond it: the
                // child's (for its host), and any part's in front (see
                // `RestModel::crotch_partner`).
                let facing = if q_behind { Side::Front } else { Side::Back };
                // A part lying on a host has its far side sunk into the host: a part drawn
                // between the two is held against the side that shows.
                let sunk = self.sunk.get(q as usize).copied().flatten() == Some(facing);
                let beyond = crotch == Some(q) || (near_crotch && !q_behind) || sunk;
                let useful = if beyond {
                    side != facing
                } else {
                    side == facing
                };
                if !useful {
                    continue;
                }
                let Some((w, depth)) = self.under(rest, xy, z, v, f) else {
                    continue;
                };
                // The nearest layer on each side: the front-most of those behind, the back-most
                // of those in front.
                if q_behind {
                    let better = match behind {
                        None => true,
                        Some((bq, bf, _, bz)) => {
                            (q != bq && order.in_front(q, bq))
                                || (q == bq && (depth < bz || (depth == bz && f < bf)))
                        }
                    };
                    if better {
                        behind = Some((q, f, w, depth));
                    }
                } else {
                    let better = match front {
                        None => true,
                        Some((fq, ff, _, fz)) => {
                            (q != fq && order.in_front(fq, q))
                                || (q == fq && (depth > fz || (depth == fz && f < ff)))
                        }
                    };
                    if better {
                        front = Some((q, f, w, depth));
                    }
                }
            }
            let gap = margin * rest.margin_scale[v as usize];
            let loosened = |q: u32| {
                let s = order.slack(part, q);
                if s > 0.0 {
                    s * self.reach(part, q, margin)
                } else {
                    0.0
                }
            };
            // Whether the row pushed is within reach of binding at the current depth (rim
            // rows, none with full rotations, are only needed where a row pushes).
            let mut push = |r: LayerRow| {
                let near = rims_on && r.violation(z) > -RIM_REACH_PX;
                out.push(r);
                near
            };
            let pushed_forward = behind.is_some_and(|(q, f, w, _)| {
                push(row(v, m.faces[f as usize], w, true, loosened(q) - gap, 0))
            });
            let pushed_back = front.is_some_and(|(q, f, w, _)| {
                push(row(v, m.faces[f as usize], w, false, loosened(q) - gap, 1))
            });
            let rims = if pushed_forward || pushed_back {
                self.rims.of(ci)
            } else {
                &[]
            };
            for &(k, j, front_side) in rims {
                let (held, s, kind) = if front_side {
                    (pushed_forward, 1.0, RIM_FRONT)
                } else {
                    (pushed_back, -1.0, RIM_BACK)
                };
                if held {
                    out.push(LayerRow {
                        vertices: [j, v, v, v],
                        coeffs: [s, -s, 0.0, 0.0],
                        bound: 0.0,
                        key: (k, kind),
                    });
                }
            }
            if blending {
                for o in &order.pairs {
                    let q = match (o.front == part, o.behind == part) {
                        (true, _) => o.behind,
                        (_, true) => o.front,
                        _ => continue,
                    };
                    if o.slack <= 0.0 || self.attached(rest, part, q) {
                        continue;
                    }
                    // The order the pair comes from: `part` in front of `q` if it is going
                    // behind it.
                    let was_in_front = o.behind == part;
                    let bound = (1.0 - o.slack) * self.reach(part, q, margin) - gap;
                    if let Some((f, w)) = self.nearest_of(rest, xy, z, v, q, was_in_front) {
                        let kind = if was_in_front { 2 } else { 3 };
                        out.push(row(v, m.faces[f as usize], w, was_in_front, bound, kind));
                    }
                }
            }
        }
    }

    /// Whether `p` and `q` are joined by attachment equalities (no layering between them).
    fn attached(&self, rest: &RestModel, p: u32, q: u32) -> bool {
        rest.attached_to[p as usize] == Some(q) || rest.attached_to[q as usize] == Some(p)
    }

    /// Face `f` of another part, if it lies under contour vertex `v` (and is not next to it) and
    /// the two parts are not attached: its weights at `v` and its depth there.
    fn under(
        &self,
        rest: &RestModel,
        xy: &[DVec2],
        z: &[f64],
        v: u32,
        f: u32,
    ) -> Option<([f64; 3], f64)> {
        let (q, _) = rest.face_owner[f as usize];
        let part = rest.model.vertex_part[v as usize];
        if self.attached(rest, part, q) {
            return None;
        }
        let t = rest.model.faces[f as usize];
        let corners = t.map(|u| xy[u as usize]);
        let p = xy[v as usize];
        // Most candidates only share a grid cell with `v`: a point outside the triangle's box
        // is outside the triangle, found without the weights' divisions. A point a distance D
        // beyond the box along x has a weight below −D / (2 (W + D)) (W the box's width, the
        // weights summing to 1), so a box widened by 4e-9 of its width and height rejects
        // only points whose weights miss the −1e-9 tolerance below.
        let (lo, hi) = (
            corners[0].min(corners[1]).min(corners[2]),
            corners[0].max(corners[1]).max(corners[2]),
        );
        let slack = 4e-9 * ((hi.x - lo.x) + (hi.y - lo.y));
        if p.x < lo.x - slack || p.x > hi.x + slack || p.y < lo.y - slack || p.y > hi.y + slack {
            return None;
        }
        let w = barycentric(p, corners[0], corners[1], corners[2])?;
        if w.iter().any(|&x| x < -1e-9) {
            return None;
        }
        let near = |u: u32| u == v || rest.neighbours(v as usize).any(|(j, _)| j as u32 == u);
        if t.iter().any(|&u| near(u)) {
            return None;
        }
        Some((
            w,
            w[0] * z[t[0] as usize] + w[1] * z[t[1] as usize] + w[2] * z[t[2] as usize],
        ))
    }

    /// Part `q`'s most restrictive face under `v` for `v` in front of it (its front surface,
    /// the nearest depth) or behind it (its back surface, the farthest).
    fn nearest_of(
        &self,
        rest: &RestModel,
        xy: &[DVec2],
        z: &[f64],
        v: u32,
        q: u32,
        v_in_front: bool,
    ) -> Option<(u32, [f64; 3])> {
        let side = if v_in_front { Side::Front } else { Side::Back };
        let mut best: Option<(u32, [f64; 3], f64)> = None;
        for &f in self.grid.candidates(xy[v as usize]) {
            if rest.face_owner[f as usize] != (q, side) {
                continue;
            }
            let Some((w, depth)) = self.under(rest, xy, z, v, f) else {
                continue;
            };
            let better = match best {
                None => true,
                Some((bf, _, bz)) => {
                    let tighter = if v_in_front { depth < bz } else { depth > bz };
                    tighter || (depth == bz && f < bf)
                }
            };
            if better {
                best = Some((f, w, depth));
            }
        }
        best.map(|(f, w, _)| (f, w))
    }
}

/// Per contour vertex (parallel to `rest.contour`): its interior neighbours on its own part, as
/// (adjacency entry, neighbour, on the front side: rest depth below 0).
fn rims(rest: &RestModel) -> Buckets<(u32, u32, bool)> {
    let m = &rest.model;
    Buckets::build(rest.contour.len(), |sink| {
        for (ci, &(v, part)) in rest.contour.iter().enumerate() {
            let (a, b) = (rest.adj_ptr[v as usize], rest.adj_ptr[v as usize + 1]);
            for k in a..b {
                let j = rest.adj[k as usize];
                let (jp, role) = (m.vertex_part[j as usize], m.vertex_role[j as usize]);
                let z = rest.rest[j as usize].z;
                if jp == part && role == VertexRole::Interior && z != 0.0 {
                    sink(ci, (k, j, z < 0.0));
                }
            }
        }
    })
}

/// Barycentric weights with those below [`MIN_WEIGHT`] set to 0 and the rest scaled back to
/// a sum of 1 (the point moved onto the opposite edge, by under 1e-3 of the face; weights
/// summing to 1 keep at least one over 1/3).
fn lever_free(w: [f64; 3]) -> [f64; 3] {
    let kept = w.map(|x| if x < MIN_WEIGHT { 0.0 } else { x });
    let sum: f64 = kept.iter().sum();
    kept.map(|x| x / sum)
}

/// The row keeping contour vertex `v` in front of (`in_front`) or behind the point of face `t`
/// at weights `w`: `z_v − z_t(w) ≤ bound` in front, `z_t(w) − z_v ≤ bound` behind (model z
/// points into the screen). `kind` goes into the row's key (0, 1: nearest layers behind and in
/// front; 2, 3: a blending pair's old order).
fn row(v: u32, t: [u32; 3], w: [f64; 3], in_front: bool, bound: f64, kind: u8) -> LayerRow {
    let s = if in_front { 1.0 } else { -1.0 };
    let w = lever_free(w);
    LayerRow {
        vertices: [v, t[0], t[1], t[2]],
        coeffs: [s, -s * w[0], -s * w[1], -s * w[2]],
        bound,
        key: (v, kind),
    }
}
