//! Folds left after inflation, relieved locally in depth.
//!
//! Why: the height field holds every drawn contour and seam end at depth 0 and lets the host's
//! lips rise to their inflated height. Where two of those fixed points lie a few px apart with
//! free vertices between or beside them (two children's seam ends side by side, the two ends
//! of one narrow child, a sliver's tip), the free vertices stand 6–30 px off the plane within
//! 1–8 px of them: a tent or a trench whose two faces meet at 150–160°, which reads as a
//! folded triangle on screen and shades as a black line. No global parameter removes these
//! without creasing everything else (earlier tries are in docs/PERFORMANCE.md), so they are
//! found and eased one by one: each free vertex round a fold steps towards its neighbours'
//! mean depth, but only while the sharpest edge of its own faces gets no sharper than it was
//! (or than the fold limit); the fixed vertices and every xy stay as they are, so the outline,
//! seams, layering and attachments do not move.

use super::crease::{face_normal, normals_angle_deg};
use super::topology::edges_with_two_faces;
use crate::linalg::buckets::Buckets;
use glam::DVec3;

/// An edge whose faces meet at more than this (degrees, 0° = flat) is a fold to ease.
pub const FOLD_DEG: f64 = 140.0;

/// Rings of free vertices round a fold that may move to ease it; rounds of moves at most (a
/// round moves each vertex of the region once).
const MAX_RINGS: usize = 4;
const MAX_ROUNDS: usize = 60;

/// Faces round each vertex, in face order.
#[derive(Debug, Clone, Default)]
struct VertexFaces(Buckets<u32>);

impl VertexFaces {
    fn new(vertex_count: usize, faces: &[[u32; 3]]) -> Self {
        VertexFaces(Buckets::build(vertex_count, |sink| {
            for (fi, f) in faces.iter().enumerate() {
                for &v in f {
                    sink(v as usize, fi as u32);
                }
            }
        }))
    }

    fn of(&self, v: u32) -> &[u32] {
        self.0.of(v as usize)
    }

    /// The other face on edge (a, b) of face `f`, if the edge has exactly one other.
    fn across(&self, faces: &[[u32; 3]], f: u32, a: u32, b: u32) -> Option<u32> {
        let mut found = None;
        for &g in self.of(a) {
            if g != f && faces[g as usize].contains(&b) {
                if found.is_some() {
                    return None;
                }
                found = Some(g);
            }
        }
        found
    }
}

struct Mesh<'a> {
    positions: &'a mut [DVec3],
    faces: &'a [[u32; 3]],
    around: &'a VertexFaces,
}

impl Mesh<'_> {
    fn normal(&self, f: u32) -> DVec3 {
        face_normal(self.positions, self.faces[f as usize])
    }

    fn angle(&self, f: u32, g: u32) -> f64 {
        normals_angle_deg(self.normal(f), self.normal(g))
    }

    /// The sharpest edge of face `f` (degrees).
    fn face_max(&self, f: u32) -> f64 {
        let t = self.faces[f as usize];
        (0..3)
            .filter_map(|k| {
                self.around
                    .across(self.faces, f, t[k], t[(k + 1) % 3])
                    .map(|g| self.angle(f, g))
            })
            .fold(0.0, f64::max)
    }

    /// The sharpest edge of the faces round `v`: every edge whose angle a move of `v` changes.
    fn around_max(&self, v: u32) -> f64 {
        self.around
            .of(v)
            .iter()
            .map(|&f| self.face_max(f))
            .fold(0.0, f64::max)
    }

    fn neighbours(&self, v: u32, out: &mut Vec<u32>) {
        out.clear();
        for &f in self.around.of(v) {
            out.extend(self.faces[f as usize].iter().copied().filter(|&u| u != v));
        }
        out.sort_unstable();
        out.dedup();
    }
}

/// Eases every fold sharper than [`FOLD_DEG`] by moving free vertices' depth (`z`) only.
///
/// - `positions`: model space (px; z into the screen), changed in z where a fold is eased;
/// - `faces`: triangles; `movable`: per vertex, whether its depth is free (not a drawn contour
///   or seam end held at 0).
///
/// Returns how many vertices moved. Folds that no such move eases are left as they are.
pub fn relieve_folds(positions: &mut [DVec3], faces: &[[u32; 3]], movable: &[bool]) -> usize {
    let n = positions.len();
    // Most models have no fold: the vertex → face table that easing needs is built only once
    // one is found (a third of this check's time on the quadruped).
    let mut relief = FoldRelief::watching(n, faces, |_| true);
    let folded = relief.folded(|v| positions[v as usize]);
    if folded.is_empty() {
        return 0;
    }
    relief.around = VertexFaces::new(n, faces);
    let limits = EaseLimits {
        trials: 8 * n + 20_000,
        rounds: MAX_ROUNDS,
        reach_edges: f64::INFINITY,
    };
    relief.ease(positions, &folded, movable, limits, None, &|_, _| true)
}

/// How much one easing may do.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EaseLimits {
    /// Depths tried at most: a bound on the time a mesh folded everywhere may take.
    pub trials: usize,
    /// Rounds at most (a round moves each vertex of the region once).
    pub rounds: usize,
    /// How far a vertex may end up from its depth before easing, in its mean edge length.
    pub reach_edges: f64,
}

/// [`relieve_folds`] for one mesh posed frame after frame: the vertex → face table and the
/// edges to look at are built once, so a frame with no fold costs a normal per watched face
/// and a dot product per watched edge.
///
/// Why per frame: the depth QP holds each drawn contour in front of (or behind) the part it
/// overlaps, and nothing holds the free vertices next to it, so where the held contour moves
/// further than its rim is thick the rim's front and back faces fold onto each other (of 200
/// settled generated characters, 45 had an edge over 150°, every one of them on a drawn
/// contour, a crotch line or a seam end).
#[derive(Debug, Clone, Default)]
pub struct FoldRelief {
    faces: Vec<[u32; 3]>,
    around: VertexFaces,
    /// The watched edges' two faces, each edge once.
    pairs: Vec<(u32, u32)>,
    /// Faces of the watched edges, sorted.
    watched_faces: Vec<u32>,
    /// Normals (unnormalised) of the watched faces, indexed by face.
    normal: Vec<DVec3>,
}

impl FoldRelief {
    /// Watches every edge both of whose end points `watch` admits.
    pub fn new(vertex_count: usize, faces: &[[u32; 3]], watch: impl Fn(u32) -> bool) -> Self {
        FoldRelief {
            around: VertexFaces::new(vertex_count, faces),
            ..Self::watching(vertex_count, faces, watch)
        }
    }

    /// [`Self::new`] without the vertex → face table: enough for [`Self::folded`], not for
    /// [`Self::ease`] (which then eases nothing).
    fn watching(vertex_count: usize, faces: &[[u32; 3]], watch: impl Fn(u32) -> bool) -> Self {
        let pairs: Vec<(u32, u32)> =
            edges_with_two_faces(vertex_count, faces, |a, b| watch(a) && watch(b))
                .into_iter()
                .map(|(_, _, f, g)| (f, g))
                .collect();
        // Sorted and without repeats by a mark per face (sorting the pairs' faces cost a third
        // of the check).
        let mut watched = vec![false; faces.len()];
        for &(f, g) in &pairs {
            watched[f as usize] = true;
            watched[g as usize] = true;
        }
        let watched_faces: Vec<u32> = (0..faces.len() as u32)
            .filter(|&f| watched[f as usize])
            .collect();
        FoldRelief {
            faces: faces.to_vec(),
            around: VertexFaces::default(),
            pairs,
            watched_faces,
            normal: vec![DVec3::ZERO; faces.len()],
        }
    }

    /// The faces of the watched edges folded past [`FOLD_DEG`] at `position(v)` (model
    /// space px), sorted; empty in most frames. No square root or division: a fold's two
    /// normals point apart (negative dot product), and then the test is on squares.
    pub fn folded(&mut self, position: impl Fn(u32) -> DVec3) -> Vec<u32> {
        for &f in &self.watched_faces {
            let [a, b, c] = self.faces[f as usize].map(&position);
            self.normal[f as usize] = (b - a).cross(c - a);
        }
        let cos2 = FOLD_DEG.to_radians().cos().powi(2);
        let normal = &self.normal;
        let mut folded: Vec<u32> = self
            .pairs
            .iter()
            .filter(|&&(f, g)| {
                let (m, n) = (normal[f as usize], normal[g as usize]);
                let d = m.dot(n);
                d < 0.0 && d * d > cos2 * m.length_squared() * n.length_squared()
            })
            .flat_map(|&(f, g)| [f, g])
            .collect();
        folded.sort_unstable();
        folded.dedup();
        folded
    }

    /// Eases the folds found by [`Self::folded`] at `positions` as [`relieve_folds`] does:
    /// free vertices in rings round the `folded` faces step in depth, within `limits`, the
    /// reach measured from `origin` (per vertex depth, px; the depth before easing when
    /// `None`); a depth tried for vertex `v` is taken only if `admit(v, positions)` holds.
    /// Returns how many vertices moved.
    pub fn ease(
        &self,
        positions: &mut [DVec3],
        folded: &[u32],
        movable: &[bool],
        limits: EaseLimits,
        origin: Option<&[f64]>,
        admit: &dyn Fn(u32, &[DVec3]) -> bool,
    ) -> usize {
        let n = positions.len();
        if folded.is_empty()
            || n != self.around.0.keys()
            || movable.len() != n
            || origin.is_some_and(|o| o.len() != n)
        {
            return 0;
        }
        let mesh = Mesh {
            positions,
            faces: &self.faces,
            around: &self.around,
        };
        let faces = mesh.faces;
        // Rings of free vertices round the folds, each vertex with its ring number.
        let mut ring = vec![usize::MAX; n];
        let mut frontier: Vec<u32> = Vec::new();
        for &f in folded {
            for &v in &faces[f as usize] {
                if ring[v as usize] == usize::MAX {
                    ring[v as usize] = 0;
                    frontier.push(v);
                }
            }
        }
        let mut region = frontier.clone();
        let mut nb = Vec::new();
        for r in 1..=MAX_RINGS {
            let mut next = Vec::new();
            for &v in &frontier {
                mesh.neighbours(v, &mut nb);
                for &u in &nb {
                    if ring[u as usize] == usize::MAX {
                        ring[u as usize] = r;
                        next.push(u);
                    }
                }
            }
            region.extend_from_slice(&next);
            frontier = next;
        }
        region.retain(|&v| movable[v as usize]);
        region.sort_unstable();

        let mut moved = vec![false; n];
        let mut reach = 0;
        // Trial moves at most: a hostile sketch folded everywhere costs about as much as a few
        // more passes over the mesh, not rounds × region.
        let mut budget = limits.trials;
        let start: Vec<f64> = region
            .iter()
            .map(|&v| origin.map_or(mesh.positions[v as usize].z, |o| o[v as usize]))
            .collect();
        for _ in 0..limits.rounds {
            let mut any = false;
            let mut worst: f64 = 0.0;
            for (&v, &z_start) in region
                .iter()
                .zip(&start)
                .filter(|&(&v, _)| ring[v as usize] <= reach)
            {
                let before = mesh.around_max(v);
                worst = worst.max(before);
                mesh.neighbours(v, &mut nb);
                if nb.is_empty() {
                    continue;
                }
                let mean = nb
                    .iter()
                    .map(|&u| mesh.positions[u as usize].z)
                    .sum::<f64>()
                    / nb.len() as f64;
                let p = mesh.positions[v as usize];
                if !mean.is_finite() {
                    continue;
                }
                let z = p.z;
                // Towards the neighbours' mean depth eases a tent or a trench; a fold whose two
                // faces lie on one side of their edge (a knife-edge tip, a child's back face on its
                // host's front face at the host's rim) opens only by going the other way, so a
                // fold's own vertices also try steps of up to about their edge length either way.
                let step_px = nb
                    .iter()
                    .map(|&u| (mesh.positions[u as usize].truncate() - p.truncate()).length())
                    .sum::<f64>()
                    / nb.len() as f64;
                let fold_here = before > FOLD_DEG;
                let allowed = if fold_here { before - 1e-6 } else { FOLD_DEG };
                let mut best = (allowed, z);
                for t in [1.0, 0.5, 0.25] {
                    let towards = z + t * (mean - z);
                    let tries = [towards, z + t * step_px, z - t * step_px];
                    let count = if fold_here { 3 } else { 1 };
                    for c in tries.iter().take(count) {
                        if (*c - z).abs() < 1e-9
                            || (*c - z_start).abs() > limits.reach_edges * step_px
                        {
                            continue;
                        }
                        mesh.positions[v as usize].z = *c;
                        budget = budget.saturating_sub(1);
                        if !admit(v, mesh.positions) {
                            continue;
                        }
                        let after = mesh.around_max(v);
                        if after <= best.0 && (after < best.0 || best.1 == z) {
                            best = (after, *c);
                        }
                    }
                    if !fold_here && best.1 != z {
                        break;
                    }
                }
                mesh.positions[v as usize].z = best.1;
                if best.1 != z {
                    any = true;
                    moved[v as usize] = true;
                }
            }
            let still =
                folded.iter().any(|&f| mesh.face_max(f) > FOLD_DEG) || (worst > FOLD_DEG && any);
            if !still || budget == 0 {
                break;
            }
            if !any {
                if reach == MAX_RINGS {
                    break;
                }
                reach += 1;
            }
        }
        moved.iter().filter(|&&m| m).count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_edge_with_two_faces_is_watched_once_and_others_not_at_all() {
        // A tetrahedron: six edges, each between two faces.
        let tet = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]];
        let r = FoldRelief::new(4, &tet, |_| true);
        assert_eq!(r.pairs.len(), 6);
        let mut edges: Vec<(u32, u32)> = r
            .pairs
            .iter()
            .map(|&(f, g)| {
                let shared: Vec<u32> = tet[f as usize]
                    .iter()
                    .copied()
                    .filter(|v| tet[g as usize].contains(v))
                    .collect();
                assert_eq!(shared.len(), 2, "{f} and {g} share an edge");
                (shared[0].min(shared[1]), shared[0].max(shared[1]))
            })
            .collect();
        edges.sort_unstable();
        edges.dedup();
        assert_eq!(edges.len(), 6);
        assert_eq!(r.watched_faces, vec![0, 1, 2, 3]);
        // Three faces on edge (0, 1), one face alone on each other edge: nothing to pair.
        let fin = [[0, 1, 2], [1, 0, 3], [0, 1, 4]];
        assert!(FoldRelief::new(5, &fin, |_| true).pairs.is_empty());
        // Edges with an unwatched end are left out.
        let r = FoldRelief::new(4, &tet, |v| v != 3);
        assert_eq!(r.pairs.len(), 3);
        assert_eq!(r.watched_faces, vec![0, 1, 2, 3]);
    }

    /// A tent: a ridge of two free vertices 6 px high between two fixed ones 1 px to either
    /// side, inside a flat ring of fixed vertices — the shape two seam ends side by side leave.
    #[test]
    fn a_tent_between_two_fixed_points_is_eased_below_the_fold_limit() {
        let mut p = vec![
            DVec3::new(0.0, -1.0, -6.0), // 0 ridge
            DVec3::new(0.0, 1.0, -6.0),  // 1 ridge
            DVec3::new(-1.0, 0.0, 0.0),  // 2 fixed end
            DVec3::new(1.0, 0.0, 0.0),   // 3 fixed end
            DVec3::new(0.0, -4.0, -5.0), // 4 free, beyond the ridge
            DVec3::new(0.0, 4.0, -5.0),  // 5 free
            DVec3::new(-4.0, -4.0, 0.0), // 6.. fixed ring
            DVec3::new(4.0, -4.0, 0.0),
            DVec3::new(4.0, 4.0, 0.0),
            DVec3::new(-4.0, 4.0, 0.0),
        ];
        let faces = vec![
            [0, 1, 2],
            [1, 0, 3],
            [2, 4, 0],
            [0, 4, 3],
            [1, 5, 2],
            [3, 5, 1],
            [6, 4, 2],
            [4, 7, 3],
            [2, 5, 9],
            [5, 3, 8],
        ];
        let before = crate::mesh::crease::dihedral_angles(&p, &faces)
            .iter()
            .map(|e| e.2)
            .fold(0.0, f64::max);
        assert!(before > 150.0, "the tent is folded: {before}");
        let movable = [
            true, true, false, false, true, true, false, false, false, false,
        ];
        let xy: Vec<_> = p.iter().map(|q| q.truncate()).collect();
        let moved = relieve_folds(&mut p, &faces, &movable);
        let after = crate::mesh::crease::dihedral_angles(&p, &faces)
            .iter()
            .map(|e| e.2)
            .fold(0.0, f64::max);
        assert!(
            moved >= 2 && after <= FOLD_DEG,
            "moved {moved}, max {after}"
        );
        for (q, (a, m)) in p.iter().zip(xy.iter().zip(movable)) {
            assert_eq!(q.truncate(), *a, "xy kept");
            assert!(m || q.z == 0.0, "fixed depth kept");
            assert!(q.z.is_finite());
        }
    }

    /// The squared test finds exactly the faces on edges sharper than the limit, as angles
    /// taken with `acos` do, over a tent bent through a range of heights; an edge not watched
    /// is not looked at.
    #[test]
    fn folds_found_without_roots_are_the_edges_past_the_limit() {
        let faces = vec![[0, 1, 2], [1, 0, 3]];
        for step in 0..40 {
            // Two triangles on the edge 0–1, the second's apex lifted: 0° (flat) to ~180°.
            let t = step as f64 / 39.0 * std::f64::consts::PI * 0.999;
            let p = vec![
                DVec3::new(0.0, 0.0, 0.0),
                DVec3::new(1.0, 0.0, 0.0),
                DVec3::new(0.5, 1.0, 0.0),
                DVec3::new(0.5, -t.cos(), -t.sin()),
            ];
            let angle = crate::mesh::crease::dihedral_angles(&p, &faces)[0].2;
            let mut all = FoldRelief::new(4, &faces, |_| true);
            let found = all.folded(|v| p[v as usize]);
            assert_eq!(
                !found.is_empty(),
                angle > FOLD_DEG,
                "at {angle}°: {found:?}"
            );
            let mut none = FoldRelief::new(4, &faces, |v| v >= 2);
            assert!(
                none.folded(|v| p[v as usize]).is_empty(),
                "edge 0–1 is not watched"
            );
        }
    }
}
