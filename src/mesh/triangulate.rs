//! Constrained Delaunay triangulation of one part side with spade, refined to a quality mesh.
//!
//! Input vertices keep their order: the part's own loop points first, then the points of every
//! seam cut into this side, then Steiner points. Constraint edges are never split
//! (`keep_constraint_edges`), so a side shares its boundary points exactly with the other side of
//! the same part and with the seams it hosts.

use crate::geometry::polygon::orient;
use glam::DVec2;
use spade::handles::{FixedFaceHandle, InnerTag};
use spade::{
    AngleLimit, ConstrainedDelaunayTriangulation, Point2, RefinementParameters, Triangulation,
};
use std::collections::VecDeque;

/// Mesh density, in canvas px.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Density {
    /// Target interior edge length (px): triangles are refined below the area of an
    /// equilateral triangle with this edge.
    pub interior_edge: f64,
    /// Minimum angle the refinement aims for (degrees).
    pub min_angle_deg: f64,
    /// Whether thin parts get rim rings ([`super::rim::ring_points`]); off where the vertex
    /// budget has no room for them.
    pub rim_rings: bool,
}

impl Default for Density {
    fn default() -> Self {
        Density {
            interior_edge: DEFAULT_INTERIOR_EDGE,
            min_angle_deg: 20.0,
            rim_rings: true,
        }
    }
}

/// The default interior edge length: gives the reference's density (quadruped fixture at
/// 6,000–7,500 vertices; the reference has 6,308).
pub const DEFAULT_INTERIOR_EDGE: f64 = 12.0;

impl Density {
    pub fn max_area(&self) -> f64 {
        3f64.sqrt() / 4.0 * self.interior_edge * self.interior_edge
    }
}

/// One triangulated side, in local vertex numbering.
#[derive(Debug, Clone, Default)]
pub struct SideMesh {
    pub points: Vec<DVec2>,
    /// Triangles with positive [`orient`] (counter-clockwise in raw coordinates).
    pub faces: Vec<[u32; 3]>,
    /// Number of the part's own loop points (local indices `0..own`).
    pub own: usize,
    /// Local index of the first point of each hosted seam, in the order given.
    pub seam_offsets: Vec<usize>,
    /// Number of rim ring points ([`super::rim::ring_points`]), right after the seam points:
    /// Steiner points are from `own + Σ seam lengths + rings` on.
    pub rings: usize,
}

/// Why a side could not be triangulated.
#[derive(Debug, Clone, PartialEq)]
pub enum TriangulateError {
    /// The part's own outline could not be inserted (it touches itself).
    Outline,
    /// Hosted seam number `.0` crosses the outline or another seam.
    Seam(usize),
}

type Cdt = ConstrainedDelaunayTriangulation<Point2<f64>>;

fn p2(p: DVec2) -> Point2<f64> {
    Point2::new(p.x, p.y)
}

fn add_chain(cdt: &mut Cdt, start: usize, n: usize, closed: bool) -> bool {
    let segs = if closed { n } else { n - 1 };
    for k in 0..segs {
        let a = spade::handles::FixedVertexHandle::from_index(start + k);
        let b = spade::handles::FixedVertexHandle::from_index(start + (k + 1) % n);
        let before = cdt.num_vertices();
        let made = cdt.try_add_constraint(a, b);
        if made.len() != 1 || cdt.num_vertices() != before || !cdt.exists_constraint(a, b) {
            return false;
        }
    }
    true
}

/// Triangulates the region bounded by `loops` (even–odd), with `seams` (open polylines strictly
/// inside the region) as extra constraint chains.
pub fn triangulate_side(
    loops: &[&[DVec2]],
    seams: &[&[DVec2]],
    density: &Density,
) -> Result<SideMesh, TriangulateError> {
    triangulate_side_with_rims(loops, seams, density, None)
}

/// As [`triangulate_side`]; where `rim` says so (per own loop point: a drawn contour at height
/// 0 on this side) and `density.rim_rings` allows, rings of points graded to the part's local
/// width go in before refinement ([`super::rim::ring_points`]).
pub fn triangulate_side_with_rims(
    loops: &[&[DVec2]],
    seams: &[&[DVec2]],
    density: &Density,
    rim: Option<&[bool]>,
) -> Result<SideMesh, TriangulateError> {
    triangulate_outline_side(&OutlineMesh::new(loops, density, rim)?, seams)
}

/// A part's outline triangulated alone, with the local widths its rim rings are graded to:
/// what both sides of a part start from. A part hosting seams on both sides is triangulated
/// twice (each side has its own seams); the outline is bulk-loaded once.
pub struct OutlineMesh<'a> {
    loops: &'a [&'a [DVec2]],
    /// The density both sides are refined to (it also decides whether rim rings go in).
    density: Density,
    cdt: Cdt,
    /// Per own loop point, whether it is a rim and the part's half-width there; `None` where
    /// no rim rings go in.
    rim: Option<(&'a [bool], Vec<f64>)>,
    /// Per face of `cdt`, whether it is inside the region (with `rim` only).
    inside: Vec<bool>,
}

impl<'a> OutlineMesh<'a> {
    /// The outline of `loops` (even–odd, canvas px); `rim` as for
    /// [`triangulate_side_with_rims`].
    pub fn new(
        loops: &'a [&'a [DVec2]],
        density: &Density,
        rim: Option<&'a [bool]>,
    ) -> Result<Self, TriangulateError> {
        let cdt = outline_cdt(loops)?;
        let own = cdt.num_vertices();
        let (rim, inside) = match rim {
            Some(rim) if density.rim_rings && rim.len() == own => {
                let inner = inner_faces(&cdt);
                let widths = local_half_widths(&cdt, &inner, own);
                let mut inside = vec![false; cdt.num_all_faces()];
                for f in &inner {
                    inside[f.index()] = true;
                }
                (Some((rim, widths)), inside)
            }
            _ => (None, Vec::new()),
        };
        Ok(OutlineMesh {
            loops,
            density: *density,
            cdt,
            rim,
            inside,
        })
    }
}

/// One side of `outline`'s part, with `seams` (open polylines strictly inside the region) as
/// extra constraint chains; see [`triangulate_side_with_rims`].
pub fn triangulate_outline_side(
    outline: &OutlineMesh,
    seams: &[&[DVec2]],
) -> Result<SideMesh, TriangulateError> {
    let (loops, density) = (outline.loops, &outline.density);
    let mut cdt = outline.cdt.clone();
    let mut hint = None;
    let mut insert = |cdt: &mut Cdt, p: DVec2| -> Option<usize> {
        let expected = cdt.num_vertices();
        let h = match hint {
            Some(h) => cdt.insert_with_hint(p2(p), h).ok()?,
            None => cdt.insert(p2(p)).ok()?,
        };
        hint = Some(h);
        (h.index() == expected).then_some(expected)
    };
    let own = cdt.num_vertices();
    let rings: Vec<DVec2> = match &outline.rim {
        // Only points strictly inside a triangle of the region (a ring cut short by a tight
        // bend could leave it).
        Some((rim, widths)) => super::rim::ring_points(loops, rim, widths, seams)
            .into_iter()
            .filter(|&p| match cdt.locate(p2(p)) {
                spade::PositionInTriangulation::OnFace(f) => outline.inside[f.index()],
                _ => false,
            })
            .collect(),
        None => Vec::new(),
    };
    // Seam points go in as plain vertices first: spade's outer-face detection (used to keep
    // refinement inside the region) counts constraint crossings and misreads open chains. The
    // seam edges are added after refinement, which has already shaped triangles around them.
    let mut seam_offsets = Vec::new();
    for (si, seam) in seams.iter().enumerate() {
        seam_offsets.push(cdt.num_vertices());
        for &p in seam.iter() {
            insert(&mut cdt, p).ok_or(TriangulateError::Seam(si))?;
        }
    }
    let seam_end = cdt.num_vertices();
    for &p in &rings {
        // A ring point on an existing vertex adds nothing; the count says what went in.
        let _ = insert(&mut cdt, p);
    }
    let ring_count = cdt.num_vertices() - seam_end;
    let expected_vertices = (3.0 * polygon_area(loops) / density.max_area()) as usize + 64;
    let params = RefinementParameters::<f64>::new()
        .with_max_allowed_area(density.max_area())
        .with_angle_limit(AngleLimit::from_deg(density.min_angle_deg))
        .keep_constraint_edges()
        .exclude_outer_faces(true)
        .with_max_additional_vertices(expected_vertices * 4);
    cdt.refine(params);
    if !seams.is_empty() {
        remove_steiner_near_seams(&mut cdt, seams, seam_end + ring_count);
        for (si, seam) in seams.iter().enumerate() {
            if !add_chain(&mut cdt, seam_offsets[si], seam.len(), false) {
                return Err(TriangulateError::Seam(si));
            }
        }
    }

    let mut inner = inner_faces(&cdt);
    let interior_exists = cdt.num_vertices() > seam_end || seams.iter().any(|s| s.len() > 2);
    if !interior_exists {
        // A tiny part with no interior vertex would inflate flat: add its largest triangle's
        // centroid.
        if let Some(&f) = inner
            .iter()
            .max_by(|&&a, &&b| face_area(&cdt, a).total_cmp(&face_area(&cdt, b)))
        {
            let c = centroid(&cdt, f);
            let _ = cdt.insert(p2(c));
            inner = inner_faces(&cdt);
        }
    }
    // No interior edge may join two boundary points: front and back share those points, so the
    // edge would belong to four triangles. Split such chords at their midpoints.
    for _pass in 0..8 {
        let mut splits = Vec::new();
        for &f in &inner {
            let face = cdt.face(f);
            for e in face.adjacent_edges() {
                let (a, b) = (e.from().fix().index(), e.to().fix().index());
                if a < own && b < own && a < b && !e.as_undirected().is_constraint_edge() {
                    let (pa, pb) = (e.from().position(), e.to().position());
                    splits.push(DVec2::new(0.5 * (pa.x + pb.x), 0.5 * (pa.y + pb.y)));
                }
            }
        }
        if splits.is_empty() {
            break;
        }
        for p in splits {
            let _ = cdt.insert(p2(p));
        }
        inner = inner_faces(&cdt);
    }

    let points: Vec<DVec2> = cdt
        .vertices()
        .map(|v| {
            let p = v.position();
            DVec2::new(p.x, p.y)
        })
        .collect();
    let mut faces = Vec::with_capacity(inner.len());
    for f in inner {
        let vs = cdt.face(f).vertices();
        let mut t = [
            vs[0].fix().index() as u32,
            vs[1].fix().index() as u32,
            vs[2].fix().index() as u32,
        ];
        if orient(
            points[t[0] as usize],
            points[t[1] as usize],
            points[t[2] as usize],
        ) < 0.0
        {
            t.swap(1, 2);
        }
        faces.push(t);
    }
    Ok(SideMesh {
        points,
        faces,
        own,
        seam_offsets,
        rings: ring_count,
    })
}

/// The outline alone: every loop point (in order, so local index = position in the concatenated
/// loops) and every loop segment as a constraint, bulk-loaded. Inserting an outline point by point
/// puts nearly every point outside the hull of the ones before it, spade's slowest insertion
/// (an eighth of the reconstruction's time when it was done that way).
fn outline_cdt(loops: &[&[DVec2]]) -> Result<Cdt, TriangulateError> {
    let total: usize = loops.iter().map(|l| l.len()).sum();
    let mut points = Vec::with_capacity(total);
    let mut edges = Vec::with_capacity(total);
    for l in loops {
        let start = points.len();
        points.extend(l.iter().map(|&p| p2(p)));
        for k in 0..l.len() {
            edges.push([start + k, start + (k + 1) % l.len()]);
        }
    }
    let mut crossed = false;
    let cdt = Cdt::try_bulk_load_cdt(points, edges, |_| crossed = true)
        .map_err(|_| TriangulateError::Outline)?;
    // A repeated point is merged away (the count drops); a segment through another loop point
    // is split there (its own edge is missing); a crossing is reported.
    if crossed || cdt.num_vertices() != total || cdt.num_constraints() != total {
        return Err(TriangulateError::Outline);
    }
    let mut start = 0;
    for l in loops {
        for k in 0..l.len() {
            let a = spade::handles::FixedVertexHandle::from_index(start + k);
            let b = spade::handles::FixedVertexHandle::from_index(start + (k + 1) % l.len());
            if !cdt.exists_constraint(a, b) {
                return Err(TriangulateError::Outline);
            }
        }
        start += l.len();
    }
    Ok(cdt)
}

/// Per own loop point, an estimate of the part's half-width there (px): the largest
/// circumradius of the region's triangles at that point in the triangulation of the outline
/// alone. Those triangles' circumcircles are near-medial disks: across a thin part they span it
/// (radius ≈ half its width), in a wide one they reach far.
fn local_half_widths(cdt: &Cdt, inner: &[FixedFaceHandle<InnerTag>], own: usize) -> Vec<f64> {
    let mut w = vec![0.0f64; own];
    for &f in inner {
        let v = cdt.face(f).vertices();
        let p = v.map(|v| {
            let q = v.position();
            DVec2::new(q.x, q.y)
        });
        let (a, b, c) = (
            p[1].distance(p[2]),
            p[0].distance(p[2]),
            p[0].distance(p[1]),
        );
        let twice_area = orient(p[0], p[1], p[2]).abs();
        let r = if twice_area > 0.0 {
            a * b * c / (2.0 * twice_area)
        } else {
            f64::INFINITY
        };
        for h in v {
            let i = h.fix().index();
            if i < own {
                w[i] = w[i].max(r);
            }
        }
    }
    w
}

/// Refinement may drop a Steiner point on or right next to a seam line; the seam's constraint
/// edges would then pass through it. Such points are removed (they are all after `first`, and
/// spade's removal only renumbers vertices at or after the removed one).
fn remove_steiner_near_seams(cdt: &mut Cdt, seams: &[&[DVec2]], first: usize) {
    use crate::geometry::polygon::distance_to_segment;
    let boxes: Vec<(DVec2, DVec2, f64)> = seams
        .iter()
        .map(|s| {
            let (lo, hi) = crate::geometry::polygon::bounds(s.iter().copied());
            let spacing = s
                .windows(2)
                .map(|w| w[0].distance(w[1]))
                .fold(0.0, f64::max);
            (lo, hi, 0.35 * spacing)
        })
        .collect();
    let mut i = first;
    while i < cdt.num_vertices() {
        let p = cdt
            .vertex(spade::handles::FixedVertexHandle::from_index(i))
            .position();
        let q = DVec2::new(p.x, p.y);
        let near = seams.iter().zip(&boxes).any(|(s, &(lo, hi, tol))| {
            q.x >= lo.x - tol
                && q.y >= lo.y - tol
                && q.x <= hi.x + tol
                && q.y <= hi.y + tol
                && s.windows(2)
                    .any(|w| distance_to_segment(q, w[0], w[1]) < tol)
        });
        if near {
            cdt.remove(spade::handles::FixedVertexHandle::from_index(i));
        } else {
            i += 1;
        }
    }
}

fn polygon_area(loops: &[&[DVec2]]) -> f64 {
    loops
        .iter()
        .map(|l| crate::geometry::polygon::signed_area(l).abs())
        .sum()
}

fn face_area(cdt: &Cdt, f: FixedFaceHandle<InnerTag>) -> f64 {
    let v = cdt.face(f).positions();
    orient(
        DVec2::new(v[0].x, v[0].y),
        DVec2::new(v[1].x, v[1].y),
        DVec2::new(v[2].x, v[2].y),
    )
    .abs()
}

fn centroid(cdt: &Cdt, f: FixedFaceHandle<InnerTag>) -> DVec2 {
    let v = cdt.face(f).positions();
    DVec2::new(v[0].x + v[1].x + v[2].x, v[0].y + v[1].y + v[2].y) / 3.0
}

/// Faces inside the region: reached from the outside by crossing an odd number of constraint
/// edges (0-1 breadth-first search, so each face gets its fewest crossings). Open seam chains
/// do not separate anything: the search goes round their ends.
fn inner_faces(cdt: &Cdt) -> Vec<FixedFaceHandle<InnerTag>> {
    let n = cdt.num_all_faces();
    let mut layer = vec![u32::MAX; n];
    let mut queue = VecDeque::new();
    for face in cdt.inner_faces() {
        for e in face.adjacent_edges() {
            if e.rev().face().is_outer() {
                let d = u32::from(e.as_undirected().is_constraint_edge());
                let i = face.fix().index();
                if d < layer[i] {
                    layer[i] = d;
                    if d == 0 {
                        queue.push_front(face.fix());
                    } else {
                        queue.push_back(face.fix());
                    }
                }
            }
        }
    }
    while let Some(f) = queue.pop_front() {
        let here = layer[f.index()];
        for e in cdt.face(f).adjacent_edges() {
            let Some(next) = e.rev().face().as_inner() else {
                continue;
            };
            let step = u32::from(e.as_undirected().is_constraint_edge());
            let d = here + step;
            let i = next.fix().index();
            if d < layer[i] {
                layer[i] = d;
                if step == 0 {
                    queue.push_front(next.fix());
                } else {
                    queue.push_back(next.fix());
                }
            }
        }
    }
    cdt.inner_faces()
        .filter(|f| layer[f.fix().index()] % 2 == 1 && layer[f.fix().index()] != u32::MAX)
        .map(|f| f.fix())
        .collect()
}
