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
//! layering against that host.

use super::face_grid::FaceGrid;
use super::rest::RestModel;
use crate::geometry::triangle_grid::barycentric;
use crate::sketch::Side;
use glam::DVec2;

/// One inequality `Σ_a coeff[a] · z[vertex[a]] ≤ bound` (px).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LayerRow {
    pub vertices: [u32; 4],
    pub coeffs: [f64; 4],
    pub bound: f64,
    /// (contour vertex, 0 = against the layer behind, 1 = against the layer in front): stable
    /// across frames, for warm starts.
    pub key: (u32, u8),
}

impl LayerRow {
    /// How far the row is violated (px; ≤ 0 when satisfied).
    pub fn violation(&self, z: &[f64]) -> f64 {
        let mut s = 0.0;
        for a in 0..4 {
            s += self.coeffs[a] * z[self.vertices[a] as usize];
        }
        s - self.bound
    }
}

/// Reusable state for the search: the face grid, updated (not rebuilt) from frame to frame.
#[derive(Debug, Default)]
pub struct LayerSearch {
    grid: FaceGrid,
    cell: f64,
}

impl LayerSearch {
    pub fn new(rest: &RestModel) -> LayerSearch {
        // Cells of about two mean edge lengths.
        let m = &rest.model;
        let mut total = 0.0;
        for f in &m.faces {
            total += rest.rest[f[0] as usize]
                .truncate()
                .distance(rest.rest[f[1] as usize].truncate());
        }
        let mean = total / m.faces.len().max(1) as f64;
        LayerSearch {
            grid: FaceGrid::default(),
            cell: (2.0 * mean).max(1.0),
        }
    }

    /// Full rebuilds of the face grid so far (the rest are updates).
    pub fn grid_rebuilds(&self) -> usize {
        self.grid.rebuilds
    }

    /// Finds the rows for positions `xy` (px) and depths `z` (used only to pick the most
    /// restrictive of several overlapping triangles of one surface; equal depths go to the
    /// lower face index, so the rows do not depend on the grid's candidate order).
    pub fn rows(&mut self, rest: &RestModel, xy: &[DVec2], z: &[f64], out: &mut Vec<LayerRow>) {
        out.clear();
        let m = &rest.model;
        self.grid.update(xy, &m.faces, self.cell);
        let margin = rest.params.margin;
        for &(v, part) in &rest.contour {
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
                let useful = (q < part && side == Side::Front) || (q > part && side == Side::Back);
                if !useful
                    || rest.attached_to[part as usize] == Some(q)
                    || rest.attached_to[q as usize] == Some(part)
                {
                    continue;
                }
                let t = m.faces[f as usize];
                let corners = t.map(|u| xy[u as usize]);
                let Some(w) = barycentric(p, corners[0], corners[1], corners[2]) else {
                    continue;
                };
                if w.iter().any(|&x| x < -1e-9) {
                    continue;
                }
                let near =
                    |u: u32| u == v || rest.neighbours(v as usize).any(|(j, _)| j as u32 == u);
                if t.iter().any(|&u| near(u)) {
                    continue;
                }
                let depth =
                    w[0] * z[t[0] as usize] + w[1] * z[t[1] as usize] + w[2] * z[t[2] as usize];
                if q < part {
                    let better = match behind {
                        None => true,
                        Some((bq, bf, _, bz)) => {
                            q > bq || (q == bq && (depth < bz || (depth == bz && f < bf)))
                        }
                    };
                    if better {
                        behind = Some((q, f, w, depth));
                    }
                } else {
                    let better = match front {
                        None => true,
                        Some((fq, ff, _, fz)) => {
                            q < fq || (q == fq && (depth > fz || (depth == fz && f < ff)))
                        }
                    };
                    if better {
                        front = Some((q, f, w, depth));
                    }
                }
            }
            let gap = margin * rest.margin_scale[v as usize];
            if let Some((_, f, w, _)) = behind {
                let t = m.faces[f as usize];
                out.push(LayerRow {
                    vertices: [v, t[0], t[1], t[2]],
                    coeffs: [1.0, -w[0], -w[1], -w[2]],
                    bound: -gap,
                    key: (v, 0),
                });
            }
            if let Some((_, f, w, _)) = front {
                let t = m.faces[f as usize];
                out.push(LayerRow {
                    vertices: [v, t[0], t[1], t[2]],
                    coeffs: [-1.0, w[0], w[1], w[2]],
                    bound: -gap,
                    key: (v, 1),
                });
            }
        }
    }
}
