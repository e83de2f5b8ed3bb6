//! Stitching (paper Fig. 4): every part side triangulated on its own, then assembled into one
//! vertex set where shared points are one vertex.
//!
//! For a seam (a child's merging run over its host's surface on side S):
//! - the run's points are constraint chains in the host side's triangulation;
//! - each inner run point becomes two vertices, *lip A* and *lip B*: host triangles on the side
//!   of the run away from the child's region use lip A, those under the child use lip B;
//! - the child's surface on side S ends on lip A, so it continues the host surface;
//! - the child's other surface ends on its own copies ("other"), paired with lip B in
//!   `closure_pairs`: inflation sees that seam open (natural boundary), and
//!   [`crate::inflate::closure`] closes it afterwards.
//!
//! The run's two end points are single vertices shared by the host and both child sides.
//!
//! The crotch at lip B: the child's other side and the host surface under the child both leave
//! lip B towards the same side in the plane (a hairpin). Held at height 0 like a drawn contour
//! (lip B and the other-side copies are Dirichlet), the two surfaces leave it in opposite depth
//! directions with the square-root profile's vertical tangent — a rounded fold like a
//! silhouette, where a seam left free and closed afterwards met at a sharp wedge that the depth
//! settle then closed into folded triangles. Both copies are 0, so the closing pairs are equal
//! by construction and only merged.
//!
//! The child's drawn contour next to each seam end is [`VertexRole::Joining`]: there the host's
//! surface is dimpled towards the end point (held at 0), and a layering row holding the contour
//! in front of that dimple dragged the child's other side through lip B.

use super::rim::{grade_towards_crotch, grade_towards_silhouette};
use super::triangulate::{
    triangulate_outline_side, Density, OutlineMesh, SideMesh, TriangulateError,
    DEFAULT_INTERIOR_EDGE,
};
use super::{Seam, Surface, VertexRole};
use crate::clock::Clock;
use crate::sketch::cleanup::Outline;
use crate::sketch::merge::Run;
use crate::sketch::Side;
use glam::DVec2;
use std::f64::consts::TAU;
use std::sync::OnceLock;

/// How far (px of drawn contour, at the default density; it scales with the interior edge) the
/// child's contour is [`VertexRole::Joining`] on each side of a seam end: about the size of the
/// host's dimple round the end point (its triangles are ~12 px). Measured on the quadruped
/// (settled max dihedral): 0 px 176°, 8 px 141°, 12 px 116°, 16 px 116°.
pub const JOINING_CONTOUR_PX: f64 = 16.0;

/// The stitched but not yet closed mesh, flat (z = 0), in canvas px.
#[derive(Debug, Clone, Default)]
pub struct Assembly {
    pub positions: Vec<DVec2>,
    /// Outward in model space: front faces have negative orientation, back faces positive.
    pub faces: Vec<[u32; 3]>,
    pub face_surface: Vec<u32>,
    pub surfaces: Vec<Surface>,
    /// Height fixed at 0 (drawn contour, seam end points).
    pub dirichlet: Vec<bool>,
    pub vertex_part: Vec<u32>,
    pub vertex_role: Vec<VertexRole>,
    /// (child's other-side seam vertex, host's lip B vertex), to be merged after inflation.
    pub closure_pairs: Vec<(u32, u32)>,
    /// Seams in unmerged ids: `vertices` = ends + lip A, `closed` = ends + other-side copies.
    pub seams: Vec<Seam>,
    /// Wall time (ms) of the part and side triangulations (spade, spread over the cores
    /// natively), for the benchmark's phase split.
    pub triangulation_ms: f64,
}

/// Why stitching failed; the caller drops the offending seam or part and tries again.
#[derive(Debug, Clone, PartialEq)]
pub enum StitchError {
    /// Run `.0` (index into the runs given) could not be cut into its host.
    Seam(usize),
    /// Part `.0`'s outline could not be triangulated.
    Part(usize),
}

/// For an inner run point: (run index, index within the run).
type RunPoint = Option<(usize, usize)>;

struct Ids {
    next: u32,
    a: Assembly,
}

impl Ids {
    fn new_vertex(&mut self, p: DVec2, part: usize, role: VertexRole) -> u32 {
        let id = self.next;
        self.next += 1;
        self.a.positions.push(p);
        self.a.dirichlet.push(role.is_contour());
        self.a.vertex_part.push(part as u32);
        self.a.vertex_role.push(role);
        id
    }
}

/// Below this many outline points in all (see [`triangulation_cost`]), a character's parts
/// are triangulated on the calling thread: a small sketch takes well under a millisecond.
const TRIANGULATION_WORTH_THREADS: f64 = 600.0;

/// A triangulated side, or why the part or one of its seams could not be.
type SideResult = Result<SideMesh, StitchError>;

/// One side of part `p` (whose cleaned outline is `own`), from its triangulated `outline`, with
/// the runs `rs` (indices into `runs`) it hosts cut in as seams and its interior graded towards
/// the drawn contour (`silhouette`, per own loop point).
fn triangulate_side(
    outline: &OutlineMesh,
    own: &Outline,
    outlines: &[Option<Outline>],
    runs: &[Run],
    rs: &[usize],
    p: usize,
    silhouette: &[bool],
) -> SideResult {
    let seams: Vec<&[DVec2]> = rs.iter().map(|&r| runs[r].points(outlines)).collect();
    let mut mesh = triangulate_outline_side(outline, &seams).map_err(|e| match e {
        TriangulateError::Outline => StitchError::Part(p),
        TriangulateError::Seam(i) => StitchError::Seam(rs[i]),
    })?;
    let loop_lengths: Vec<usize> = own.loops.iter().map(|l| l.len()).collect();
    // Rim rings are fixed points to the grading, like the seams.
    let first_steiner = mesh.own + seams.iter().map(|s| s.len()).sum::<usize>() + mesh.rings;
    grade_towards_silhouette(&mut mesh, &loop_lengths, silhouette, first_steiner);
    Ok(mesh)
}

fn angle(v: DVec2) -> f64 {
    v.y.atan2(v.x)
}

/// Whether direction `d` lies in the wedge swept counter-clockwise (raw coordinates) from `from`
/// to `to`.
fn in_ccw_wedge(d: DVec2, from: DVec2, to: DVec2) -> bool {
    let a = (angle(d) - angle(from)).rem_euclid(TAU);
    let w = (angle(to) - angle(from)).rem_euclid(TAU);
    a < w
}

/// Builds every side of every modelled part and stitches the seams in `runs`.
pub fn assemble(
    outlines: &[Option<Outline>],
    runs: &[Run],
    density: &Density,
    clock: &dyn Clock,
) -> Result<Assembly, StitchError> {
    let mut ids = Ids {
        next: 0,
        a: Assembly::default(),
    };
    // Per part, loop, point: the shared id (None for inner run points).
    let mut shared: Vec<Vec<Vec<Option<u32>>>> = Vec::with_capacity(outlines.len());
    // Per part, loop, point: (run, index in run) for inner run points.
    let mut run_at: Vec<Vec<Vec<RunPoint>>> = Vec::with_capacity(outlines.len());
    for (p, o) in outlines.iter().enumerate() {
        let Some(o) = o else {
            shared.push(Vec::new());
            run_at.push(Vec::new());
            continue;
        };
        let mut at: Vec<Vec<RunPoint>> = o.loops.iter().map(|l| vec![None; l.len()]).collect();
        for (r, run) in runs.iter().enumerate().filter(|(_, r)| r.child == p) {
            for k in run.start + 1..run.end {
                at[run.loop_index][k] = Some((r, k - run.start));
            }
        }
        let ids_here = o
            .loops
            .iter()
            .zip(&at)
            .map(|(l, at)| {
                l.points
                    .iter()
                    .zip(at)
                    .map(|(&q, a)| {
                        a.is_none()
                            .then(|| ids.new_vertex(q, p, VertexRole::Contour))
                    })
                    .collect()
            })
            .collect();
        shared.push(ids_here);
        run_at.push(at);
    }
    let joining = JOINING_CONTOUR_PX * density.interior_edge / DEFAULT_INTERIOR_EDGE;
    for run in runs {
        let Some(o) = &outlines[run.child] else {
            continue;
        };
        let l = &o.loops[run.loop_index].points;
        let n = l.len();
        for (from, step) in [(run.start, n - 1), (run.end, 1)] {
            let (mut k, mut walked) = (from, 0.0);
            for _ in 0..n {
                match shared[run.child][run.loop_index][k] {
                    Some(v) => ids.a.vertex_role[v as usize] = VertexRole::Joining,
                    None => break,
                }
                let next = (k + step) % n;
                walked += l[k].distance(l[next]);
                if walked > joining + 1e-9 {
                    break;
                }
                k = next;
            }
        }
    }
    // Per run: lip A, lip B, other-side copies for the inner points (index i − 1).
    let mut lips: Vec<[Vec<u32>; 3]> = Vec::with_capacity(runs.len());
    for run in runs {
        let pts = run.points(outlines);
        let mut l = [Vec::new(), Vec::new(), Vec::new()];
        for &q in &pts[1..pts.len() - 1] {
            l[0].push(ids.new_vertex(q, run.host, VertexRole::Seam));
            l[1].push(ids.new_vertex(q, run.host, VertexRole::Seam));
            l[2].push(ids.new_vertex(q, run.child, VertexRole::Seam));
        }
        for (&o, &b) in l[2].iter().zip(&l[1]) {
            ids.a.closure_pairs.push((o, b));
            // The crotch is rooted at 0 like a silhouette (module docs).
            ids.a.dirichlet[o as usize] = true;
            ids.a.dirichlet[b as usize] = true;
        }
        lips.push(l);
    }

    // Every part's sides are triangulated on their own (spread over the cores natively), then
    // numbered into the assembly in part order.
    let modelled: Vec<(usize, &Outline)> = outlines
        .iter()
        .enumerate()
        .filter_map(|(p, o)| o.as_ref().map(|o| (p, o)))
        .collect();
    let silhouettes: Vec<Vec<bool>> = modelled
        .iter()
        .map(|&(p, _)| {
            // Not the joining contour next to a seam end: that is where the part grows out of
            // its host.
            shared[p]
                .iter()
                .flatten()
                .map(|id| {
                    id.is_some_and(|id| ids.a.vertex_role[id as usize] == VertexRole::Contour)
                })
                .collect()
        })
        .collect();
    let loops: Vec<Vec<&[DVec2]>> = modelled
        .iter()
        .map(|(_, o)| o.loops.iter().map(|l| l.points.as_slice()).collect())
        .collect();
    let own_points = |m: usize| loops[m].iter().map(|l| l.len()).sum::<usize>();
    let t0 = clock.now_ms();
    // Each side of each part (a part hosting no seam is triangulated once, for both), as
    // (index into `modelled`, the runs the side hosts, whether it is the part's first), in one
    // map: a part's outline is triangulated by the first of its sides to start, and a second
    // side started meanwhile waits for it. Two maps, outlines then sides, left a core idle
    // between them. A first side's cost counts the outline too, so a part's second side tends
    // to start after a smaller part's first, not beside its own first waiting for the outline.
    let hosted = |p: usize, side: Side| -> Vec<usize> {
        runs.iter()
            .enumerate()
            .filter(|(_, r)| r.host == p && r.side == side)
            .map(|(i, _)| i)
            .collect()
    };
    let mut side_jobs: Vec<(usize, Vec<usize>, bool)> = Vec::new();
    for (m, &(p, _)) in modelled.iter().enumerate() {
        let (front_runs, back_runs) = (hosted(p, Side::Front), hosted(p, Side::Back));
        let both = front_runs.is_empty() && back_runs.is_empty();
        side_jobs.push((m, front_runs, true));
        if !both {
            side_jobs.push((m, back_runs, false));
        }
    }
    let outline_cells: Vec<OnceLock<_>> = std::iter::repeat_with(Default::default)
        .take(modelled.len())
        .collect();
    let side_meshes = crate::parallel::ordered_map(
        &side_jobs,
        |&(m, ref rs, first)| {
            let seam_points: usize = rs.iter().map(|&r| runs[r].points(outlines).len()).sum();
            let outline = if first { own_points(m) } else { 0 };
            (own_points(m) + outline + seam_points) as f64
        },
        TRIANGULATION_WORTH_THREADS,
        |&(m, ref rs, _)| {
            let (p, o) = modelled[m];
            let outline = outline_cells[m]
                .get_or_init(|| OutlineMesh::new(&loops[m], density, Some(&silhouettes[m])));
            match outline {
                Ok(outline) => triangulate_side(outline, o, outlines, runs, rs, p, &silhouettes[m]),
                Err(_) => Err(StitchError::Part(p)),
            }
        },
    );
    // Every part has a side job, so every cell is set (an unset one would read as a failed
    // outline).
    let outline_meshes: Vec<_> = outline_cells
        .into_iter()
        .map(|c| {
            c.into_inner()
                .ok_or(TriangulateError::Outline)
                .and_then(|r| r)
        })
        .collect();
    // Wall time of the map, spade's share of the stitching.
    ids.a.triangulation_ms += clock.now_ms() - t0;
    let mut per_part: Vec<Vec<(SideResult, Vec<usize>)>> = std::iter::repeat_with(Vec::new)
        .take(modelled.len())
        .collect();
    for ((m, rs, _), mesh) in side_jobs.into_iter().zip(side_meshes) {
        per_part[m].push((mesh, rs));
    }
    // In part order, the first failure first, as when the parts were triangulated in turn.
    for ((&(p, o), outline), sides) in modelled.iter().zip(&outline_meshes).zip(per_part) {
        let mut sides = sides.into_iter();
        let (front, front_runs) = match (outline, sides.next()) {
            (Ok(_), Some((mesh, rs))) => (mesh?, rs),
            _ => return Err(StitchError::Part(p)),
        };
        let (back, back_runs) = match sides.next() {
            Some((mesh, rs)) => (mesh?, rs),
            None => (front.clone(), Vec::new()),
        };
        for (side, mesh, rs) in [
            (Side::Front, &front, &front_runs),
            (Side::Back, &back, &back_runs),
        ] {
            let surface = ids.a.surfaces.len() as u32;
            ids.a.surfaces.push(Surface { part: p, side });
            // Local → global for own points and Steiner points; seam points are per face.
            let mut global = vec![u32::MAX; mesh.points.len()];
            let mut k0 = 0;
            for (li, l) in o.loops.iter().enumerate() {
                for k in 0..l.len() {
                    global[k0 + k] = match run_at[p][li][k] {
                        None => shared[p][li][k].unwrap_or(u32::MAX),
                        Some((r, i)) => {
                            let which = if runs[r].side == side { 0 } else { 2 };
                            lips[r][which][i - 1]
                        }
                    };
                }
                k0 += l.len();
            }
            let seam_end = mesh.own
                + rs.iter()
                    .map(|&r| runs[r].end - runs[r].start + 1)
                    .sum::<usize>();
            for (s, &r) in rs.iter().enumerate() {
                let run = &runs[r];
                let off = mesh.seam_offsets[s];
                let n = run.end - run.start + 1;
                global[off] = shared[run.child][run.loop_index][run.start].unwrap_or(u32::MAX);
                global[off + n - 1] =
                    shared[run.child][run.loop_index][run.end].unwrap_or(u32::MAX);
            }
            for (li, g) in global.iter_mut().enumerate().skip(seam_end) {
                *g = ids.new_vertex(mesh.points[li], p, VertexRole::Interior);
            }
            for f in &mesh.faces {
                let c = (mesh.points[f[0] as usize]
                    + mesh.points[f[1] as usize]
                    + mesh.points[f[2] as usize])
                    / 3.0;
                let mut t = [0u32; 3];
                for (corner, &lv) in f.iter().enumerate() {
                    let lv = lv as usize;
                    t[corner] = if global[lv] != u32::MAX {
                        global[lv]
                    } else {
                        // An inner seam point hosted here: which lip?
                        let s = mesh
                            .seam_offsets
                            .iter()
                            .rposition(|&off| off <= lv)
                            .unwrap_or(0);
                        let r = rs[s];
                        let i = lv - mesh.seam_offsets[s];
                        let pts = runs[r].points(outlines);
                        let v = pts[i];
                        let left = in_ccw_wedge(c - v, pts[i + 1] - v, pts[i - 1] - v);
                        let covered = left == runs[r].interior_left;
                        lips[r][if covered { 1 } else { 0 }][i - 1]
                    };
                }
                if t.contains(&u32::MAX) {
                    return Err(StitchError::Part(p));
                }
                if side == Side::Front {
                    t.swap(1, 2);
                }
                ids.a.faces.push(t);
                ids.a.face_surface.push(surface);
            }
        }
    }
    // The crotch lines (seam end, lip B or the other-side copies, seam end), for the grading.
    let mut lines: Vec<Vec<u32>> = Vec::with_capacity(2 * runs.len());
    for (r, run) in runs.iter().enumerate() {
        let ends = [
            shared[run.child][run.loop_index][run.start].unwrap_or(u32::MAX),
            shared[run.child][run.loop_index][run.end].unwrap_or(u32::MAX),
        ];
        let with = |inner: &[u32]| {
            let mut v = vec![ends[0]];
            v.extend_from_slice(inner);
            v.push(ends[1]);
            v
        };
        let closed = with(&lips[r][2]);
        lines.push(with(&lips[r][1]));
        lines.push(closed.clone());
        ids.a.seams.push(Seam {
            child: run.child,
            host: run.host,
            side: run.side,
            vertices: with(&lips[r][0]),
            closed,
        });
    }
    let free: Vec<bool> = ids
        .a
        .vertex_role
        .iter()
        .map(|&r| r == VertexRole::Interior)
        .collect();
    grade_towards_crotch(&mut ids.a.positions, &ids.a.faces, &free, &lines);
    split_fins(&mut ids.a);
    Ok(ids.a)
}

/// Two triangles held flat at height 0 that meet on the same side of their common edge — one on
/// either sheet of a crotch (the host's under the child and the child's other side), or a front
/// and a back strip between a contour and a seam that runs within a triangle of it — lie on
/// each other once inflated: a fin folded through 180°. Each gets a free vertex at its
/// centroid, so inflation lifts the two apart like a rim.
fn split_fins(a: &mut Assembly) {
    use crate::geometry::polygon::orient;
    use std::collections::HashMap;
    let mut canon: Vec<u32> = (0..a.positions.len() as u32).collect();
    for &(o, b) in &a.closure_pairs {
        canon[o as usize] = b;
    }
    let flat = |f: &[u32; 3]| f.iter().all(|&v| a.dirichlet[v as usize]);
    // Canonical edge → (face, its third corner).
    let mut by_edge: HashMap<(u32, u32), Vec<(usize, u32)>> = HashMap::new();
    for (fi, f) in a.faces.iter().enumerate() {
        if !flat(f) {
            continue;
        }
        for k in 0..3 {
            let (x, y) = (canon[f[k] as usize], canon[f[(k + 1) % 3] as usize]);
            by_edge
                .entry((x.min(y), x.max(y)))
                .or_default()
                .push((fi, f[(k + 2) % 3]));
        }
    }
    let mut split = Vec::new();
    for ((x, y), fs) in by_edge {
        let (px, py) = (a.positions[x as usize], a.positions[y as usize]);
        for (i, &(f, p)) in fs.iter().enumerate() {
            for &(g, q) in &fs[i + 1..] {
                let side = |v: u32| orient(px, py, a.positions[v as usize]);
                if side(p) * side(q) > 0.0 {
                    split.push(f);
                    split.push(g);
                }
            }
        }
    }
    split.sort_unstable();
    split.dedup();
    for fi in split {
        let f = a.faces[fi];
        let c =
            (a.positions[f[0] as usize] + a.positions[f[1] as usize] + a.positions[f[2] as usize])
                / 3.0;
        let surface = a.face_surface[fi];
        let part = a.surfaces[surface as usize].part;
        let v = a.positions.len() as u32;
        a.positions.push(c);
        a.dirichlet.push(false);
        a.vertex_part.push(part as u32);
        a.vertex_role.push(VertexRole::Interior);
        a.faces[fi] = [f[0], f[1], v];
        a.faces.push([f[1], f[2], v]);
        a.faces.push([f[2], f[0], v]);
        a.face_surface.push(surface);
        a.face_surface.push(surface);
    }
}
