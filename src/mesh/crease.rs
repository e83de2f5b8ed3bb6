//! Creases: the dihedral angle at every interior edge of a model (0° = flat, 180° = the two
//! faces folded onto each other), summarised per kind of edge.
//!
//! Why per kind: a joint that looks glued on shows up on the seams where a part meets its host,
//! a folded triangle anywhere shows up in the maximum, and the silhouette (where a part's front
//! meets its back) is where a rounded profile is naturally steepest. Edges are classed by their
//! end points' roles: both on one seam → seam; both on a drawn contour → silhouette; else
//! interior.

use super::Model;
use glam::DVec3;
use serde::Serialize;
use std::collections::HashMap;

/// Which kind of edge a dihedral angle belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EdgeKind {
    Seam,
    Silhouette,
    Interior,
}

/// p99 and maximum of one set of dihedral angles (degrees).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct AngleSummary {
    pub edges: usize,
    pub p99_deg: f64,
    pub max_deg: f64,
    /// Edges sharper than 60°.
    pub over_60: usize,
}

impl AngleSummary {
    fn of(mut angles: Vec<f64>) -> Self {
        if angles.is_empty() {
            return AngleSummary::default();
        }
        angles.sort_by(f64::total_cmp);
        let n = angles.len();
        let k = ((0.99 * n as f64).ceil() as usize).clamp(1, n) - 1;
        AngleSummary {
            edges: n,
            p99_deg: angles[k],
            max_deg: angles[n - 1],
            over_60: angles.iter().filter(|&&a| a > 60.0).count(),
        }
    }
}

/// Crease statistics of a model, all edges and per kind.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct CreaseReport {
    pub all: AngleSummary,
    pub seam: AngleSummary,
    pub silhouette: AngleSummary,
    pub interior: AngleSummary,
}

/// A face's normal, unnormalised (twice its area long).
pub fn face_normal(p: &[DVec3], f: [u32; 3]) -> DVec3 {
    let [a, b, c] = f.map(|i| p[i as usize]);
    (b - a).cross(c - a)
}

/// The angle (degrees) between two faces' normals; a degenerate face counts as flat.
pub fn normals_angle_deg(n1: DVec3, n2: DVec3) -> f64 {
    let l = n1.length() * n2.length();
    if l > 0.0 && l.is_finite() {
        (n1.dot(n2) / l).clamp(-1.0, 1.0).acos().to_degrees()
    } else {
        0.0
    }
}

/// The angle (degrees) between the normals of the two faces on every edge that has exactly
/// two, with the edge's end points. Degenerate faces count as flat.
pub fn dihedral_angles(positions: &[DVec3], faces: &[[u32; 3]]) -> Vec<(u32, u32, f64)> {
    let mut by_edge: HashMap<(u32, u32), (u32, u32)> = HashMap::with_capacity(faces.len() * 2);
    for (fi, f) in faces.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (f[k], f[(k + 1) % 3]);
            let e = by_edge.entry((a.min(b), a.max(b))).or_insert((u32::MAX, 0));
            if e.0 == u32::MAX {
                e.0 = fi as u32;
            } else if e.1 == 0 {
                e.1 = fi as u32 + 1;
            } else {
                e.1 = u32::MAX; // non-manifold: no single dihedral angle
            }
        }
    }
    let normals: Vec<DVec3> = faces.iter().map(|&f| face_normal(positions, f)).collect();
    let mut out: Vec<(u32, u32, f64)> = by_edge
        .into_iter()
        .filter(|(_, (_, g))| *g != 0 && *g != u32::MAX)
        .map(|((a, b), (f, g))| {
            let angle = normals_angle_deg(normals[f as usize], normals[g as usize - 1]);
            (a, b, angle)
        })
        .collect();
    out.sort_by_key(|e| (e.0, e.1));
    out
}

/// Classes every vertex pair of the model's edges (see the module docs).
pub fn edge_kind(model: &Model, seam_of: &[u32], a: u32, b: u32) -> EdgeKind {
    let (sa, sb) = (seam_of[a as usize], seam_of[b as usize]);
    if sa != u32::MAX && sa == sb {
        return EdgeKind::Seam;
    }
    let contour = |v: u32| model.vertex_role[v as usize].is_contour();
    if contour(a) && contour(b) {
        EdgeKind::Silhouette
    } else {
        EdgeKind::Interior
    }
}

/// Per vertex, the index of a seam it lies on (either lip, end points included), or u32::MAX.
pub fn seam_membership(model: &Model) -> Vec<u32> {
    let mut seam_of = vec![u32::MAX; model.vertex_count()];
    for (s, seam) in model.seams.iter().enumerate() {
        for &v in seam.vertices.iter().chain(&seam.closed) {
            if let Some(x) = seam_of.get_mut(v as usize) {
                *x = s as u32;
            }
        }
    }
    seam_of
}

/// Dihedral statistics of a model, all edges and per kind.
pub fn crease_report(model: &Model) -> CreaseReport {
    let seam_of = seam_membership(model);
    let (mut all, mut seam, mut silhouette, mut interior) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (a, b, angle) in dihedral_angles(&model.positions, &model.faces) {
        all.push(angle);
        match edge_kind(model, &seam_of, a, b) {
            EdgeKind::Seam => seam.push(angle),
            EdgeKind::Silhouette => silhouette.push(angle),
            EdgeKind::Interior => interior.push(angle),
        }
    }
    CreaseReport {
        all: AngleSummary::of(all),
        seam: AngleSummary::of(seam),
        silhouette: AngleSummary::of(silhouette),
        interior: AngleSummary::of(interior),
    }
}
