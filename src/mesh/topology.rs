//! Topology checks on triangle meshes: what "closed, oriented, manifold" means, measured.

use crate::linalg::buckets::Buckets;
use glam::DVec3;
use serde::Serialize;
use std::collections::HashMap;

/// Every edge (a, b) with exactly two faces, as `(a, b, f, g)` with `a < b` and `f < g`, for
/// the edges whose ends `keep` admits; by `a`, then by where the edge first appears.
///
/// Faces' edges are grouped by their lower end (a counting sort, no hash map), so an edge's
/// faces lie in one short list: on 12,800 faces a few tenths of a millisecond, which the fold
/// check of every reconstruction and every model load pays.
pub fn edges_with_two_faces(
    vertex_count: usize,
    faces: &[[u32; 3]],
    keep: impl Fn(u32, u32) -> bool,
) -> Vec<(u32, u32, u32, u32)> {
    let by_low_end = Buckets::build(vertex_count, |sink| {
        for (f, t) in faces.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                if a != b && keep(a, b) {
                    sink(a.min(b) as usize, (a.max(b), f as u32));
                }
            }
        }
    });
    // About one pair per two half-edges on a closed mesh.
    let mut out = Vec::with_capacity(faces.len() * 3 / 2);
    // Per other end b of the current lower end's edges: its first face, and how many faces
    // the edge has (reset as each edge is written out, so every entry starts each list
    // clear). A per-list sort or a scan for each entry's other half spent most of its time on
    // mispredicted branches.
    // Sized by the largest index in `faces`: an upper end past `vertex_count` still pairs.
    let ends = faces
        .iter()
        .flatten()
        .map(|&v| v as usize + 1)
        .max()
        .unwrap_or(0)
        .max(vertex_count);
    let mut first = vec![u32::MAX; ends];
    let mut second = vec![u32::MAX; ends];
    let mut count = vec![0u8; ends];
    for a in 0..vertex_count {
        let edges = by_low_end.of(a);
        for &(b, f) in edges {
            let b = b as usize;
            match count[b] {
                0 => first[b] = f,
                1 => second[b] = f,
                _ => {}
            }
            count[b] = count[b].saturating_add(1);
        }
        for &(b, _) in edges {
            let bi = b as usize;
            if count[bi] == 2 {
                out.push((a as u32, b, first[bi], second[bi]));
            }
            count[bi] = 0;
        }
    }
    out
}

/// Counts that say whether a mesh is a set of clean closed surfaces.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize)]
pub struct TopologyReport {
    pub vertices: usize,
    pub faces: usize,
    pub edges: usize,
    /// Connected components (over faces; unreferenced vertices not counted).
    pub components: usize,
    /// Edges in exactly one face.
    pub boundary_edges: usize,
    /// Edges in three or more faces.
    pub nonmanifold_edges: usize,
    /// Edges whose two faces traverse them in the same direction (inconsistent orientation).
    pub misoriented_edges: usize,
    /// Vertices whose incident faces do not form a single fan.
    pub nonmanifold_vertices: usize,
    /// Vertices referenced by no face.
    pub unreferenced_vertices: usize,
    /// Faces with a repeated vertex index.
    pub degenerate_faces: usize,
    /// V − E + F over the referenced vertices.
    pub euler_characteristic: i64,
}

impl TopologyReport {
    /// Closed, consistently oriented, manifold (edges and vertices).
    pub fn is_clean(&self) -> bool {
        self.boundary_edges == 0
            && self.nonmanifold_edges == 0
            && self.misoriented_edges == 0
            && self.nonmanifold_vertices == 0
            && self.degenerate_faces == 0
    }
}

/// Signed volume Σ p0·(p1×p2)/6 of a triangle set.
pub fn signed_volume(positions: &[DVec3], faces: &[[u32; 3]]) -> f64 {
    faces
        .iter()
        .map(|f| {
            let [a, b, c] = f.map(|i| positions[i as usize]);
            a.dot(b.cross(c))
        })
        .sum::<f64>()
        / 6.0
}

/// The root of `x` in a union-find forest (`parent[r] == r` at a root), halving the path.
pub(crate) fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        parent[x as usize] = parent[parent[x as usize] as usize];
        x = parent[x as usize];
    }
    x
}

/// Labels each face with its connected component (faces sharing a vertex are connected).
pub fn face_components(vertex_count: usize, faces: &[[u32; 3]]) -> (usize, Vec<u32>) {
    let mut parent: Vec<u32> = (0..vertex_count as u32).collect();
    for f in faces {
        let a = find(&mut parent, f[0]);
        for &v in &f[1..] {
            let b = find(&mut parent, v);
            if a != b {
                parent[b as usize] = a;
            }
        }
    }
    let mut label = HashMap::new();
    let comps: Vec<u32> = faces
        .iter()
        .map(|f| {
            let r = find(&mut parent, f[0]);
            let n = label.len() as u32;
            *label.entry(r).or_insert(n)
        })
        .collect();
    (label.len(), comps)
}

/// Measures a triangle mesh.
pub fn analyze(vertex_count: usize, faces: &[[u32; 3]]) -> TopologyReport {
    let mut report = TopologyReport {
        vertices: vertex_count,
        faces: faces.len(),
        ..Default::default()
    };
    // Undirected edge → (uses, forward uses).
    let mut edges: HashMap<(u32, u32), (u32, i32)> = HashMap::with_capacity(faces.len() * 2);
    let mut referenced = vec![false; vertex_count];
    for f in faces {
        if f[0] == f[1] || f[1] == f[2] || f[0] == f[2] {
            report.degenerate_faces += 1;
        }
        for k in 0..3 {
            let (a, b) = (f[k], f[(k + 1) % 3]);
            referenced[a as usize] = true;
            let key = (a.min(b), a.max(b));
            let e = edges.entry(key).or_insert((0, 0));
            e.0 += 1;
            e.1 += if a < b { 1 } else { -1 };
        }
    }
    report.edges = edges.len();
    for &(uses, dir) in edges.values() {
        match uses {
            1 => report.boundary_edges += 1,
            2 if dir != 0 => report.misoriented_edges += 1,
            2 => {}
            _ => report.nonmanifold_edges += 1,
        }
    }
    report.unreferenced_vertices = referenced.iter().filter(|r| !**r).count();
    let used = vertex_count - report.unreferenced_vertices;
    report.euler_characteristic = used as i64 - edges.len() as i64 + faces.len() as i64;
    report.components = face_components(vertex_count, faces).0;
    report.nonmanifold_vertices = count_nonmanifold_vertices(vertex_count, faces);
    report
}

/// A vertex is manifold when its incident faces form one fan: walking across shared edges
/// around the vertex visits all of them.
fn count_nonmanifold_vertices(vertex_count: usize, faces: &[[u32; 3]]) -> usize {
    let mut incident: Vec<Vec<u32>> = vec![Vec::new(); vertex_count];
    for (fi, f) in faces.iter().enumerate() {
        for &v in f {
            incident[v as usize].push(fi as u32);
        }
    }
    let mut bad = 0;
    for (v, fs) in incident.iter().enumerate() {
        if fs.len() <= 1 {
            continue;
        }
        // Union faces around v that share an edge through v.
        let mut parent: Vec<u32> = (0..fs.len() as u32).collect();
        let mut seen: HashMap<u32, u32> = HashMap::new();
        for (k, &fi) in fs.iter().enumerate() {
            for &w in &faces[fi as usize] {
                if w as usize == v {
                    continue;
                }
                if let Some(&other) = seen.get(&w) {
                    let a = find(&mut parent, other);
                    let b = find(&mut parent, k as u32);
                    if a != b {
                        parent[b as usize] = a;
                    }
                } else {
                    seen.insert(w, k as u32);
                }
            }
        }
        let root = find(&mut parent, 0);
        if (1..fs.len() as u32).any(|k| find(&mut parent, k) != root) {
            bad += 1;
        }
    }
    bad
}

#[cfg(test)]
mod tests {
    use super::edges_with_two_faces;

    #[test]
    fn only_edges_with_exactly_two_faces_are_paired_in_first_appearance_order() {
        // A tetrahedron (every edge has two faces) plus a fin on edge (0, 1) (three faces
        // there) and a lone triangle (edges with one face).
        let faces = [
            [0, 2, 1],
            [0, 1, 3],
            [1, 2, 3],
            [0, 3, 2],
            [0, 1, 4],
            [5, 6, 7],
        ];
        let e = edges_with_two_faces(8, &faces, |_, _| true);
        assert_eq!(
            e,
            vec![
                (0, 2, 0, 3),
                (0, 3, 1, 3),
                (1, 2, 0, 2),
                (1, 3, 1, 2),
                (2, 3, 2, 3)
            ]
        );
        // `keep` drops edges by their ends.
        let without_3 = edges_with_two_faces(8, &faces, |a, b| a != 3 && b != 3);
        assert_eq!(without_3, vec![(0, 2, 0, 3), (1, 2, 0, 2)]);
        // A vertex shared by many faces (a fan of 200 round vertex 0) is linear, not quadratic,
        // and every spoke but the open ends pairs.
        let fan: Vec<[u32; 3]> = (0..200u32).map(|k| [0, k + 1, k + 2]).collect();
        let spokes = edges_with_two_faces(202, &fan, |_, _| true);
        assert_eq!(spokes.len(), 199);
        assert!(spokes
            .iter()
            .all(|&(a, b, f, g)| a == 0 && g == f + 1 && b == g + 1));
        // A face naming a vertex past `vertex_count` (bad input) does not panic, and its
        // edges still pair by their lower end.
        let beyond = edges_with_two_faces(2, &[[0, 1, 5], [1, 0, 5]], |_, _| true);
        assert_eq!(beyond, vec![(0, 1, 0, 1), (0, 5, 0, 1), (1, 5, 0, 1)]);
    }
}
