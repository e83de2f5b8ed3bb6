//! What the solver precomputes once per mesh: the rest shape, cotangent weights of the inflated
//! rest mesh, the system pattern (with the attachment couplings) and its symbolic analysis, and
//! the per-vertex data the layering constraints use.

use crate::geometry::triangle_grid::barycentric;
use crate::inflate::laplacian::{half_cot_weights, vertex_areas, voronoi_corner_areas};
use crate::linalg::buckets::Buckets;
use crate::linalg::sparse_spd::{SolveError, SpdFactor, SpdPattern};
use crate::mesh::crease::seam_membership;
use crate::mesh::{Model, VertexRole};
use crate::sketch::Side;
use glam::{DVec2, DVec3};

/// Solver constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverParams {
    /// Proximal weight toward the current iterate, relative to the Laplacian's mean diagonal and
    /// scaled by vertex area (the notes' εM; the reference's 1 − rigidity = 0.001).
    pub proximal: f64,
    /// The same for depth, but (with planar rotations) toward the *rest* depth rather than the
    /// current one. Much
    /// smaller: depth should reach the constrained optimum within a frame (depth live), while
    /// xy keeps the reference's soft, "inflatable toy" dynamics. Toward rest, so that a part
    /// standing apart (depth differentials fix its shape, not where it sits) pushed back by
    /// another comes forward again once free, and a loop's depth closes by itself.
    pub depth_proximal: f64,
    /// Stiffness of the attachment equalities (closed parts lying on a host), relative to the
    /// mean diagonal: they hold to ~1e-6 px.
    pub attachment_stiffness: f64,
    /// Depth separation kept between layers (px), against z-fighting.
    pub margin: f64,
    /// Distance from a seam end over which the margin fades in (px).
    pub margin_falloff: f64,
    /// How near a crotch (px, in xy) a drawn contour is layered against the far surface of the
    /// child, and of any part in front, instead of the near one (see
    /// [`RestModel::crotch_partner`]).
    pub crotch_reach: f64,
    /// ARAP weight factor on every face with a corner on a seam (lip A, lip B or an end).
    ///
    /// Why: the seam's triangles are the mesh's smallest (2 px along the seam, against 12 px
    /// inside), so the depth settle, which moves a child 1–40 px against its host, bent the
    /// joint almost entirely in that one ring — the quadruped's settled seam edges at p99
    /// 91.7°. Stiffer there, the ring keeps its rest shape and the bend spreads to the next
    /// rings: seam p99 62.2°, edges over 60° 134 → 87, all edges p99 50.3° → 50.1° (max 106.1°
    /// → 107.9°); settled generated characters folded over 150° 522 → 411 of 1,000. ×3 and ×5
    /// fold fewer seams still but raise the maximum elsewhere (the example's 104.4° → 111.5°
    /// / 125.2°).
    pub seam_stiffness: f64,
    /// Edges shorter than this (px, in xy at rest) get their ARAP weight multiplied by
    /// (`short_edge_px` / length)², at most `short_edge_max`.
    ///
    /// Why: cotangent weights do not change with a triangle's size, so a depth difference
    /// across an edge costs the same whether the edge is 12 px or 0.3 px long — and the settle,
    /// whose layering rows hold single contour vertices, put its steps across the shortest
    /// ones: rim-ring slivers at a tip, strips at seams, a contour sandwiched between two
    /// parts. Scaled by the inverse square length, what a short edge resists is its slope.
    /// Settled (with `seam_stiffness` 2): generated characters folded over 150° 411 → 318 of
    /// 1,000; quadruped p99 / max 50.1° / 107.9° → 49.3° / 107.9°, example 50.0° / 106.4° →
    /// 49.4° / 106.4°. From 2.5 px (so also the 2 px boundary samples) 326 folded, but a
    /// jiggling tail's loop no longer closed as well as a plain one (1.18 against 1.08 px);
    /// from 4 px 352, and the quadruped's max rose to 127.7°.
    pub short_edge_px: f64,
    pub short_edge_max: f64,
    /// xy local/global iterations per frame.
    pub xy_iterations: usize,
    /// Active-set iterations allowed per depth solve.
    pub qp_iterations: usize,
    /// Use full 3D rotations in the local step instead of rotations about the view axis.
    pub full_rotations: bool,
}

impl Default for SolverParams {
    fn default() -> Self {
        SolverParams {
            proximal: 1.0e-3,
            depth_proximal: 1.0e-6,
            attachment_stiffness: 1.0e6,
            margin: 0.5,
            margin_falloff: 12.0,
            crotch_reach: 12.0,
            seam_stiffness: 2.0,
            short_edge_px: 2.0,
            short_edge_max: 8.0,
            xy_iterations: 4,
            qp_iterations: 40,
            full_rotations: false,
        }
    }
}

/// An equality row `x_v = Σ w_k x_{t_k}` tying a lying-on part's contour vertex to its host.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttachRow {
    pub vertex: u32,
    pub host: [u32; 3],
    pub weights: [f64; 3],
}

/// Rest data shared (read-only) by the xy and z solvers, e.g. through an `Arc` across threads.
#[derive(Debug, Clone)]
pub struct RestModel {
    pub model: Model,
    pub params: SolverParams,
    /// Rest positions (model space px).
    pub rest: Vec<DVec3>,
    /// Neighbour lists (CSR) with the symmetric cotangent weight w_ij ≥ 0 per neighbour.
    pub adj_ptr: Vec<u32>,
    pub adj: Vec<u32>,
    pub adj_w: Vec<f64>,
    /// Per vertex: the regulariser weight (εM)_ii, for xy and for depth.
    pub prox: Vec<f64>,
    pub prox_z: Vec<f64>,
    /// Pattern over all vertices: mesh edges plus attachment couplings.
    pub pattern: SpdPattern,
    /// L + εM + attachment penalties, lower-CSC values over `pattern` (xy, then depth).
    pub base_values: Vec<f64>,
    pub base_values_z: Vec<f64>,
    /// Per vertex: value positions of every off-diagonal entry in its row and column, with the
    /// other vertex (to zero a pinned vertex's couplings).
    pub couplings: Vec<Vec<(u32, usize)>>,
    pub attach_rows: Vec<AttachRow>,
    /// (contour vertex, part) for every drawn-contour vertex: the layering constraints' subjects.
    pub contour: Vec<(u32, u32)>,
    /// Per vertex: margin scale in [0, 1], 0 at seam ends rising over `margin_falloff` px.
    pub margin_scale: Vec<f64>,
    /// Parallel to `contour`: the child whose crotch (the inner points of a seam this vertex's
    /// part hosts: lip B, where the child's other side leaves the host) lies within
    /// `crotch_reach` px.
    ///
    /// Why: where a seam runs close to its host's outline, the host's strip between them lies
    /// under the child, and the child's other side leaves lip B towards the same side as the
    /// strip. Held against the child's *near* surface, the host's contour there pushes the
    /// child's other sheet flat onto the strip — two sheets from one edge pressed together, a
    /// fold of 170–180° (87 of the first 100 generated characters had one once settled). The
    /// paper lets the child's back half pass into its host at a joint (Fig. 4f); the mirror
    /// of that here: the host's rim next to the crotch may lie inside the child, and is only
    /// held behind (in front of) the child's far surface, which keeps it hidden in the drawn
    /// view.
    ///
    /// The same holds for every drawn contour near a crotch ([`Self::near_crotch`]) against
    /// every part drawn in front of it: its rows read that part's front surface, not its back.
    /// At a crotch the child's other side and the host's surface meet at lip B, so a third
    /// part layered between them, or over the host's rim there, has no room: held behind a
    /// back surface, a host's rim went tens of px back, its 4 px strip to lip B followed and
    /// dragged lip B with it while the child stayed, and the child's other side turned onto the
    /// strip; a third part's rim held between the child's back and the host's front squeezed
    /// the two sheets together (200 of 251 folded seam edges in 300 settled generated
    /// characters had such a row within 12 px). Behind a front surface a rim may lie inside
    /// that part, hidden by it, as the drawn order wants; rows against parts behind are as
    /// elsewhere, so nothing behind comes through. Settled generated characters folded over
    /// 150°: 314 → 282 of 1,000 with the host's rim alone, → 238 with every contour near a
    /// crotch (seen from the front: 168 → 150 → 131).
    pub crotch_partner: Vec<Option<u32>>,
    /// Parallel to `contour`: whether any part's crotch (lip B's inner points) lies within
    /// `crotch_reach` px.
    pub near_crotch: Vec<bool>,
    /// Per part: the part it is attached to by equalities (no layering against it), if any.
    pub attached_to: Vec<Option<u32>>,
    /// Per face: (part, side) of the surface it belongs to.
    pub face_owner: Vec<(u32, Side)>,
    /// Rest positions in xy (px): what the per-frame loops read (16 bytes a vertex, not 24).
    pub rest_xy: Vec<DVec2>,
    /// Per vertex: ½ Σ_j w_ij e_ij (xy): the R_i part of the ARAP right-hand side is R_i times
    /// this, for any rotation.
    pub half_edge_sum: Vec<DVec2>,
    /// Per adjacency entry (parallel to `adj`): w_ij (p_i − p_j) in xy, px. The planar local
    /// step reads this one sequential vector instead of the weight and a neighbour's rest
    /// position fetched out of order, twice per entry per iteration.
    pub weighted_edge: Vec<DVec2>,
    /// Per vertex: Σ_j w_ij (p_i − p_j)_z, the depth right-hand side with planar rotations
    /// (which leave depth differentials unchanged): constant.
    pub depth_rhs: Vec<f64>,
    /// Breathing parts' shares of the edges (adjacency index into `adj`, part, share of the
    /// edge's weight from that part's faces): an edge's rest vector is scaled by
    /// 1 + Σ share·(s_part − 1), so an edge inside a breathing part scales with it and one on a
    /// seam by the weighted mean of its two sides. Empty when no part breathes.
    pub breath_edges: Vec<(u32, u32, f64)>,
}

impl RestModel {
    pub fn new(model: Model, params: SolverParams) -> RestModel {
        let n = model.vertex_count();
        let rest = model.positions.clone();
        let half = half_cot_weights(&rest, &model.faces);
        // Per-part stiffness: each face's ARAP energy Σ w_ij ‖(p_i − p_j) − R_i e_ij‖² is
        // multiplied by its part's factor. An edge along a seam between parts of different
        // stiffness gets the sum of its two faces' scaled halves — the mean of the two factors
        // — as the energy on each side counts by its own part's factor.
        // Each face's part (index and description), looked up once for stiffness and breathing.
        let face_part: Vec<Option<(usize, &crate::mesh::ModelPart)>> = model
            .face_surface
            .iter()
            .map(|&s| {
                let part = model.surfaces.get(s as usize)?.part;
                Some((part, model.parts.get(part)?))
            })
            .collect();
        let seam_of = seam_membership(&model);
        let seam_k = params.seam_stiffness;
        let (short_ref, short_max) = (params.short_edge_px, params.short_edge_max.max(1.0));
        let face_stiffness: Vec<f64> = face_part
            .iter()
            .zip(&model.faces)
            .map(|(p, f)| {
                let k = p.map_or(1.0, |(_, p)| crate::reconstruct::stiffness_of(p.stiffness));
                if f.iter().any(|&v| seam_of[v as usize] != u32::MAX) {
                    k * seam_k
                } else {
                    k
                }
            })
            .collect();
        let corner = voronoi_corner_areas(&rest, &model.faces);
        let area = vertex_areas(n, &model.faces, &corner);
        // Symmetric weights, clamped at 0: obtuse 3D triangles near the contour would otherwise
        // make the system indefinite.
        // Per face: its part if that part breathes (u32::MAX otherwise), for the edges'
        // breathing shares below.
        let face_breathing: Vec<u32> = face_part
            .iter()
            .map(|p| match p {
                Some((i, p)) if p.breathing.is_some_and(|b| b.amplitude > 0.0) => *i as u32,
                _ => u32::MAX,
            })
            .collect();
        // Per face edge (opposite corner k): the weight scaled by the face's stiffness and,
        // below `short_edge_px`, by (short_edge_px / length)² (see `SolverParams`).
        let scaled: Vec<[f64; 3]> = model
            .faces
            .iter()
            .zip(&half)
            .zip(&face_stiffness)
            .map(|((f, w), &s)| {
                std::array::from_fn(|k| {
                    let (i, j) = (f[(k + 1) % 3] as usize, f[(k + 2) % 3] as usize);
                    let l = rest[i].truncate().distance(rest[j].truncate());
                    let short = if short_ref > 0.0 {
                        (short_ref / l.max(1e-9)).powi(2).clamp(1.0, short_max)
                    } else {
                        1.0
                    };
                    s * short * w[k]
                })
            })
            .collect();
        // Directed edges (i, j, unit weight, scaled weight, breathing part), grouped by i and
        // then ordered by j within each vertex's few: a sort of the whole list took a third of
        // this function on 10k-vertex meshes.
        let mut by_vertex = Buckets::build(n, |sink| {
            for (((f, w), ws), &b) in model
                .faces
                .iter()
                .zip(&half)
                .zip(&scaled)
                .zip(&face_breathing)
            {
                for k in 0..3 {
                    let (i, j) = (f[(k + 1) % 3], f[(k + 2) % 3]);
                    sink(i as usize, (i, j, w[k], ws[k], b));
                    sink(j as usize, (j, i, w[k], ws[k], b));
                }
            }
        });
        for v in 0..n {
            by_vertex.of_mut(v).sort_by_key(|p| p.1);
        }
        let (_, pairs) = by_vertex.into_parts();
        let mut adj_ptr = vec![0u32; n + 1];
        let mut adj = Vec::new();
        let mut adj_w = Vec::new();
        let mut breath_edges = Vec::new();
        let mut shares: Vec<(u32, f64)> = Vec::new();
        // The regulariser and the attachments scale with the mean diagonal of the Laplacian at
        // stiffness 1, so that a stiff part changes its own energy and nothing else.
        let mut unit_diag = 0.0;
        let mut k = 0;
        for v in 0..n as u32 {
            let mut row = 0.0;
            while k < pairs.len() && pairs[k].0 == v {
                let j = pairs[k].1;
                let (mut w, mut unit) = (0.0, 0.0);
                shares.clear();
                while k < pairs.len() && pairs[k].0 == v && pairs[k].1 == j {
                    unit += pairs[k].2;
                    w += pairs[k].3;
                    if pairs[k].4 != u32::MAX {
                        shares.push((pairs[k].4, pairs[k].3));
                    }
                    k += 1;
                }
                row += unit.max(0.0);
                if w > 0.0 {
                    for &(part, share) in &shares {
                        breath_edges.push((adj.len() as u32, part, share / w));
                    }
                }
                adj.push(j);
                adj_w.push(w.max(0.0));
            }
            unit_diag += row;
            adj_ptr[v as usize + 1] = adj.len() as u32;
        }
        let mut attach_rows = Vec::new();
        let mut attached_to = vec![None; model.parts.len()];
        for a in &model.attachments {
            attached_to[a.part] = Some(a.host as u32);
            for &(v, f, w) in &a.anchors {
                attach_rows.push(AttachRow {
                    vertex: v,
                    host: model.faces[f as usize],
                    weights: w,
                });
            }
        }
        let mut edges: Vec<(usize, usize)> = Vec::new();
        for v in 0..n {
            for k in adj_ptr[v]..adj_ptr[v + 1] {
                edges.push((v, adj[k as usize] as usize));
            }
        }
        for r in &attach_rows {
            let vs = [r.vertex, r.host[0], r.host[1], r.host[2]];
            for a in 0..4 {
                for b in 0..a {
                    edges.push((vs[a] as usize, vs[b] as usize));
                }
            }
        }
        let pattern = SpdPattern::from_edges(n, edges.iter().copied());
        let mut values = vec![0.0; pattern.nnz()];
        for v in 0..n {
            for k in adj_ptr[v]..adj_ptr[v + 1] {
                let (j, w) = (adj[k as usize] as usize, adj_w[k as usize]);
                values[pattern.diagonal(v)] += w;
                if j < v {
                    if let Some(e) = pattern.index(v, j) {
                        values[e] -= w;
                    }
                }
            }
        }
        let mean_diag = unit_diag / n.max(1) as f64;
        let mean_area = area.iter().sum::<f64>() / n.max(1) as f64;
        let mean_diag = if mean_diag > 0.0 { mean_diag } else { 1.0 };
        let scaled = |eps: f64| -> Vec<f64> {
            area.iter()
                .map(|a| eps * mean_diag * (a / mean_area.max(1e-12)).max(1e-3))
                .collect()
        };
        let (prox, prox_z) = (scaled(params.proximal), scaled(params.depth_proximal));
        let kappa = params.attachment_stiffness * mean_diag;
        for r in &attach_rows {
            let vs = [r.vertex, r.host[0], r.host[1], r.host[2]];
            let cs = [1.0, -r.weights[0], -r.weights[1], -r.weights[2]];
            for a in 0..4 {
                for b in 0..=a {
                    if let Some(e) = pattern.index(vs[a] as usize, vs[b] as usize) {
                        values[e] += kappa * cs[a] * cs[b];
                    }
                }
            }
        }
        let mut values_z = values.clone();
        for v in 0..n {
            values[pattern.diagonal(v)] += prox[v];
            values_z[pattern.diagonal(v)] += prox_z[v];
        }
        let couplings = pattern.couplings();
        let contour: Vec<(u32, u32)> = (0..n)
            .filter(|&v| model.vertex_role[v] == VertexRole::Contour)
            .map(|v| (v as u32, model.vertex_part[v]))
            .collect();
        let ends: Vec<DVec2> = model
            .seams
            .iter()
            .flat_map(|s| {
                [s.vertices[0], s.vertices[s.vertices.len() - 1]]
                    .map(|v| rest[v as usize].truncate())
            })
            .collect();
        let margin_scale = (0..n)
            .map(|v| {
                let p = rest[v].truncate();
                let d = ends
                    .iter()
                    .map(|e| e.distance(p))
                    .fold(f64::INFINITY, f64::min);
                (d / params.margin_falloff.max(1e-9)).clamp(0.0, 1.0)
            })
            .collect();
        let (crotch_partner, near_crotch) =
            crotch_partners(&model, &rest, &contour, params.crotch_reach);
        let face_owner = model
            .face_surface
            .iter()
            .map(|&s| {
                let surface = &model.surfaces[s as usize];
                (surface.part as u32, surface.side)
            })
            .collect();
        let rest_xy: Vec<DVec2> = rest.iter().map(|p| p.truncate()).collect();
        let mut half_edge_sum = vec![DVec2::ZERO; n];
        let mut depth_rhs = vec![0.0; n];
        let mut weighted_edge = vec![DVec2::ZERO; adj.len()];
        for v in 0..n {
            for k in adj_ptr[v] as usize..adj_ptr[v + 1] as usize {
                let e = rest[v] - rest[adj[k] as usize];
                weighted_edge[k] = adj_w[k] * e.truncate();
                half_edge_sum[v] += 0.5 * adj_w[k] * e.truncate();
                depth_rhs[v] += adj_w[k] * e.z;
            }
        }
        RestModel {
            breath_edges,
            rest_xy,
            half_edge_sum,
            weighted_edge,
            depth_rhs,
            face_owner,
            model,
            params,
            rest,
            adj_ptr,
            adj,
            adj_w,
            prox,
            prox_z,
            pattern,
            base_values: values,
            base_values_z: values_z,
            couplings,
            attach_rows,
            contour,
            margin_scale,
            crotch_partner,
            near_crotch,
            attached_to,
        }
    }

    /// Per adjacency entry, the factor on its rest edge vector when each part's rest shape is
    /// scaled by `part_scales[part]` (see [`crate::solver::breathing`]); `None` when every
    /// factor is 1 (nothing breathes, or a breath passes through its rest size).
    pub fn edge_scales(&self, part_scales: &[f64]) -> Option<Vec<f64>> {
        let factor = |p: u32| {
            part_scales
                .get(p as usize)
                .copied()
                .filter(|s| s.is_finite() && *s > 0.0)
                .unwrap_or(1.0)
        };
        if self.breath_edges.iter().all(|&(_, p, _)| factor(p) == 1.0) {
            return None;
        }
        let mut sigma = vec![1.0; self.adj.len()];
        for &(k, p, share) in &self.breath_edges {
            sigma[k as usize] += share * (factor(p) - 1.0);
        }
        Some(sigma)
    }

    /// [`Self::half_edge_sum`] and [`Self::depth_rhs`] with each rest edge vector scaled by
    /// `sigma` (per adjacency entry).
    pub fn scaled_edge_sums(&self, sigma: &[f64]) -> (Vec<DVec2>, Vec<f64>) {
        let n = self.vertex_count();
        let mut half = vec![DVec2::ZERO; n];
        let mut depth = vec![0.0; n];
        for v in 0..n {
            for k in self.adj_ptr[v] as usize..self.adj_ptr[v + 1] as usize {
                let e = (self.rest[v] - self.rest[self.adj[k] as usize]) * sigma[k];
                half[v] += 0.5 * self.adj_w[k] * e.truncate();
                depth[v] += self.adj_w[k] * e.z;
            }
        }
        (half, depth)
    }

    /// The symbolic analysis of the system pattern, shared by the xy and z factors.
    pub fn analyse(&self) -> Result<SpdFactor, SolveError> {
        SpdFactor::analyse(self.pattern.clone())
    }

    pub fn vertex_count(&self) -> usize {
        self.rest.len()
    }

    /// Neighbours of `v` with their weights.
    pub fn neighbours(&self, v: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let (a, b) = (self.adj_ptr[v] as usize, self.adj_ptr[v + 1] as usize);
        self.adj[a..b]
            .iter()
            .zip(&self.adj_w[a..b])
            .map(|(&j, &w)| (j as usize, w))
    }

    /// Per vertex: whether it is among `vertices` (out-of-range ids ignored).
    pub fn pinned_mask(&self, vertices: impl IntoIterator<Item = u32>) -> Vec<bool> {
        let mut mask = vec![false; self.vertex_count()];
        for v in vertices {
            if let Some(m) = mask.get_mut(v as usize) {
                *m = true;
            }
        }
        mask
    }

    /// System values (xy, or depth with `depth`) with `pinned` vertices eliminated (identity
    /// rows, zero couplings).
    pub fn pinned_values(&self, pinned: &[bool], depth: bool) -> Vec<f64> {
        let mut values = if depth {
            self.base_values_z.clone()
        } else {
            self.base_values.clone()
        };
        for v in 0..pinned.len() {
            if pinned[v] {
                for &(_, e) in &self.couplings[v] {
                    values[e] = 0.0;
                }
                values[self.pattern.diagonal(v)] = 1.0;
            }
        }
        values
    }

    /// Barycentric weights of a rest point in face `f` (xy).
    pub fn rest_barycentric(&self, f: u32, p: DVec2) -> Option<[f64; 3]> {
        let t = self.model.faces[f as usize].map(|i| self.rest[i as usize].truncate());
        barycentric(p, t[0], t[1], t[2])
    }
}

/// [`RestModel::crotch_partner`] and [`RestModel::near_crotch`]: the inner closed points of
/// every seam, bucketed in cells of `reach` px, are looked up from each contour vertex.
fn crotch_partners(
    model: &Model,
    rest: &[DVec3],
    contour: &[(u32, u32)],
    reach: f64,
) -> (Vec<Option<u32>>, Vec<bool>) {
    use std::collections::HashMap;
    if reach.is_nan() || reach <= 0.0 || model.seams.is_empty() {
        return (vec![None; contour.len()], vec![false; contour.len()]);
    }
    let cell = |p: DVec2| ((p.x / reach).floor() as i64, (p.y / reach).floor() as i64);
    // Cell → (point, host, child).
    type Cells = HashMap<(i64, i64), Vec<(DVec2, u32, u32)>>;
    let mut lips = Cells::new();
    for s in &model.seams {
        let inner = &s.closed[1..s.closed.len().saturating_sub(1)];
        for &b in inner {
            let p = rest[b as usize].truncate();
            lips.entry(cell(p))
                .or_default()
                .push((p, s.host as u32, s.child as u32));
        }
    }
    contour
        .iter()
        .map(|&(v, part)| {
            let p = rest[v as usize].truncate();
            let (cx, cy) = cell(p);
            let mut best: Option<(f64, u32)> = None;
            let mut near = false;
            for dx in -1..=1 {
                for dy in -1..=1 {
                    for &(q, host, child) in lips.get(&(cx + dx, cy + dy)).into_iter().flatten() {
                        let d = q.distance(p);
                        near |= d <= reach;
                        if host == part && d <= reach && best.is_none_or(|(bd, _)| d < bd) {
                            best = Some((d, child));
                        }
                    }
                }
            }
            (best.map(|(_, child)| child), near)
        })
        .unzip()
}
