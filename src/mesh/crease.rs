//! Creases: the dihedral angle at every interior edge of a model (0° = flat, 180° = the two
//! faces folded onto each other), summarised per kind of edge.
//!
//! Why per kind: a joint that looks glued on shows up on the seams where a part meets its host,
//! a folded triangle anywhere shows up in the maximum, and the silhouette (where a part's front
//! meets its back) is where a rounded profile is naturally steepest. Edges are classed by their
//! end points' roles: both on one seam → seam; both on a drawn contour → silhouette; else
//! interior.
//!
//! `front_view` is every edge seen in the drawn view: not covered by another face more than
//! [`COVER_PX`] in front of its midpoint. Most of a settled model's folds are not: they lie where
//! a child's other side meets its host's covered sheet at lip B, inside the child's or the host's
//! volume (of 210 folded edges in 300 settled generated characters, 147 were covered from the
//! front and 126 from the back too), so the figure a user sees is a different one from the figure
//! of every edge.

use super::topology::edges_with_two_faces;
use super::Model;
use crate::geometry::triangle_grid::{cell_of_two_mean_edges, TriangleGrid};
use glam::{DVec2, DVec3};
use serde::Serialize;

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
    /// The edges seen from the front, the view the parts were drawn in (module docs).
    pub front_view: AngleSummary,
}

/// How far in front of an edge's midpoint (px, model z) another face must lie to hide it.
pub const COVER_PX: f64 = 0.5;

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
    let normals: Vec<DVec3> = faces.iter().map(|&f| face_normal(positions, f)).collect();
    let mut out: Vec<(u32, u32, f64)> = edges_with_two_faces(positions.len(), faces, |_, _| true)
        .into_iter()
        .map(|(a, b, f, g)| {
            let angle = normals_angle_deg(normals[f as usize], normals[g as usize]);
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
    let (mut all, mut seam, mut silhouette, mut interior, mut front_view) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let covered = FrontCover::new(model);
    for (a, b, angle) in dihedral_angles(&model.positions, &model.faces) {
        all.push(angle);
        if !covered.hides(a, b) {
            front_view.push(angle);
        }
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
        front_view: AngleSummary::of(front_view),
    }
}

/// "Is this edge hidden in the front view": the model's faces in a grid over their xy.
struct FrontCover<'a> {
    model: &'a Model,
    xy: Vec<DVec2>,
    grid: TriangleGrid,
}

impl<'a> FrontCover<'a> {
    fn new(model: &'a Model) -> Self {
        let xy: Vec<DVec2> = model.positions.iter().map(|p| p.truncate()).collect();
        let cell = cell_of_two_mean_edges(&model.faces, |v| xy[v]);
        let grid = TriangleGrid::build(&xy, &model.faces, cell);
        FrontCover { model, xy, grid }
    }

    /// Whether a face not touching edge (a, b) lies more than [`COVER_PX`] in front of (smaller
    /// model z than) its midpoint.
    fn hides(&self, a: u32, b: u32) -> bool {
        let (pa, pb) = (
            self.model.positions[a as usize],
            self.model.positions[b as usize],
        );
        let mid = 0.5 * (pa + pb);
        if !mid.is_finite() {
            return false;
        }
        let faces = &self.model.faces;
        self.grid
            .locate_all(mid.truncate(), &self.xy, faces, 1e-9)
            .any(|(f, w)| {
                let t = faces[f as usize];
                if t.contains(&a) || t.contains(&b) {
                    return false;
                }
                let z: f64 = (0..3)
                    .map(|k| w[k] * self.model.positions[t[k] as usize].z)
                    .sum();
                z < mid.z - COVER_PX
            })
    }
}
