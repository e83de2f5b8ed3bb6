//! Grading a side's mesh towards its silhouette: the interior vertices next to a drawn contour
//! are moved closer to it, before inflation.
//!
//! Why: the inflated profile is a square root of the height field, so its slope is vertical at
//! the contour and turns fastest there (for a part of half-width w the profile near the rim is
//! `z ≈ sqrt(2·w·d)` at distance d). The dihedral angle between the front and the back triangle
//! on a contour edge is `180° − 2·atan(sqrt(2w/d₁))`, d₁ being how far the first interior
//! vertex lies from the contour. Refinement puts that vertex 3–6 px in (the triangle on a 2 px
//! boundary edge is shaped for the angle limit, not for the profile), which gives the rim its
//! ~30° creases, the most common sharp edge of a model. Pulling the first ring in spreads the
//! profile's turn over the rim edge and the next ring evenly, with no vertex added, so the
//! solver's cost is unchanged.
//!
//! Only Steiner points move, and only along the line to their nearest contour point; a move is
//! taken back to a shorter one (or not made) when it would leave any triangle of the vertex's
//! star inverted or sharper than [`MIN_ANGLE_DEG`].

use super::triangulate::SideMesh;
use crate::geometry::polygon::{closest_on_segment, orient};
use glam::DVec2;

/// Where the first interior ring ends up, as a share of its distance to the contour. Measured
/// (p99 dihedral at rest, all edges; 1.0 = no pull): an ellipse of 180 × 120 px 20.9° at 1.0,
/// 19.0° at 0.7, 22.4° at 0.5 (the next ring's turn grows); a 40 × 25 px one 48.0°, 40.3°,
/// 37.4°; the quadruped 40.8°, 37.5°, 38.1°.
pub const RIM_PULL: f64 = 0.7;

/// The smallest angle (degrees) a triangle of a moved vertex's star may be left with.
pub const MIN_ANGLE_DEG: f64 = 12.0;

/// Moves the Steiner points next to the contour towards it (module docs).
///
/// - `mesh`: one side, in canvas px (its own loop points first, then hosted seam points, then
///   Steiner points);
/// - `loop_lengths`: the number of points of each of the part's loops, in order;
/// - `silhouette`: per own loop point, whether it is a drawn contour at height 0 on this side
///   (not a point of a seam run);
/// - `first_steiner`: the local index of the first Steiner point.
pub fn grade_towards_silhouette(
    mesh: &mut SideMesh,
    loop_lengths: &[usize],
    silhouette: &[bool],
    first_steiner: usize,
) {
    let n = mesh.points.len();
    let own = mesh.own;
    if first_steiner >= n || silhouette.len() != own {
        return;
    }
    // Loop neighbours of each own point (previous, next).
    let mut prev_next = vec![(0usize, 0usize); own];
    let mut start = 0;
    for &len in loop_lengths {
        for k in 0..len {
            prev_next[start + k] = (start + (k + len - 1) % len, start + (k + 1) % len);
        }
        start += len;
    }
    if start != own {
        return;
    }
    let mut star: Vec<Vec<u32>> = vec![Vec::new(); n];
    for (fi, f) in mesh.faces.iter().enumerate() {
        for &v in f {
            star[v as usize].push(fi as u32);
        }
    }
    let min_sin = MIN_ANGLE_DEG.to_radians().sin();
    for v in first_steiner..n {
        let mut touches_silhouette = false;
        let mut touches_other = false;
        for &fi in &star[v] {
            for &w in &mesh.faces[fi as usize] {
                let w = w as usize;
                if w == v {
                    continue;
                }
                if w < own && silhouette[w] {
                    touches_silhouette = true;
                } else if w < first_steiner {
                    touches_other = true;
                }
            }
        }
        if !touches_silhouette || touches_other {
            continue;
        }
        let p = mesh.points[v];
        let mut nearest: Option<(f64, DVec2)> = None;
        for &fi in &star[v] {
            for &w in &mesh.faces[fi as usize] {
                let w = w as usize;
                if w >= own || !silhouette[w] {
                    continue;
                }
                let (a, b) = prev_next[w];
                for u in [a, b] {
                    if !silhouette[u] {
                        continue;
                    }
                    let q = closest_on_segment(p, mesh.points[w], mesh.points[u]);
                    let d = p.distance_squared(q);
                    if nearest.is_none_or(|(best, _)| d < best) {
                        nearest = Some((d, q));
                    }
                }
            }
        }
        let Some((_, q)) = nearest else { continue };
        for share in [RIM_PULL, 0.5 * (1.0 + RIM_PULL)] {
            let moved = q + share * (p - q);
            if star[v]
                .iter()
                .all(|&fi| well_shaped(mesh, mesh.faces[fi as usize], v, moved, min_sin))
            {
                mesh.points[v] = moved;
                break;
            }
        }
    }
}

/// Whether face `f`, with vertex `v` at `at`, keeps its orientation and every angle's sine
/// above `min_sin` (faces are counter-clockwise in raw coordinates).
fn well_shaped(mesh: &SideMesh, f: [u32; 3], v: usize, at: DVec2, min_sin: f64) -> bool {
    let p = f.map(|i| {
        if i as usize == v {
            at
        } else {
            mesh.points[i as usize]
        }
    });
    let twice_area = orient(p[0], p[1], p[2]);
    if twice_area <= 0.0 {
        return false;
    }
    (0..3).all(|k| {
        let (a, b, c) = (p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
        // sin of the angle at a = 2·area / (|ab|·|ac|)
        let l = (b - a).length() * (c - a).length();
        l > 0.0 && twice_area / l >= min_sin
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::triangulate::{triangulate_side, Density};

    fn ellipse(a: f64, b: f64, n: usize) -> Vec<DVec2> {
        (0..n)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / n as f64;
                DVec2::new(a * t.cos(), b * t.sin())
            })
            .collect()
    }

    /// Distance from each Steiner point next to the contour to the nearest contour point.
    fn first_ring(mesh: &SideMesh) -> Vec<(usize, f64)> {
        let own = mesh.own;
        let mut ring: Vec<usize> = mesh
            .faces
            .iter()
            .filter(|f| f.iter().any(|&v| (v as usize) < own))
            .flat_map(|f| f.iter().map(|&v| v as usize).filter(|&v| v >= own))
            .collect();
        ring.sort_unstable();
        ring.dedup();
        ring.into_iter()
            .map(|v| {
                let p = mesh.points[v];
                let d = (0..own)
                    .map(|k| {
                        let q = closest_on_segment(p, mesh.points[k], mesh.points[(k + 1) % own]);
                        p.distance(q)
                    })
                    .fold(f64::INFINITY, f64::min);
                (v, d)
            })
            .collect()
    }

    #[test]
    fn the_first_ring_moves_towards_the_contour_and_no_triangle_turns_over() {
        let outline = ellipse(90.0, 60.0, 280);
        let mut mesh = triangulate_side(&[&outline], &[], &Density::default()).unwrap();
        let before = first_ring(&mesh);
        let untouched: Vec<DVec2> = mesh.points.clone();
        let own = mesh.own;
        grade_towards_silhouette(&mut mesh, &[outline.len()], &vec![true; own], own);
        let after = first_ring(&mesh);
        assert_eq!(before.len(), after.len());
        let moved = before
            .iter()
            .zip(&after)
            .filter(|((_, d0), (_, d1))| (d1 - RIM_PULL * d0).abs() < 1e-9 * d0.max(1.0))
            .count();
        // Most of the ring takes the full pull; the rest a shorter one or none, never further.
        assert!(
            moved * 10 >= before.len() * 8,
            "{moved} of {}",
            before.len()
        );
        assert!(before
            .iter()
            .zip(&after)
            .all(|((_, d0), (_, d1))| *d1 <= d0 + 1e-12));
        // Contour points and points off the first ring stay where they were.
        let ring: std::collections::HashSet<usize> = before.iter().map(|&(v, _)| v).collect();
        for (v, (p, q)) in untouched.iter().zip(&mesh.points).enumerate() {
            if !ring.contains(&v) {
                assert_eq!(p, q, "vertex {v} moved");
            }
        }
        let min_sin = MIN_ANGLE_DEG.to_radians().sin() * (1.0 - 1e-9);
        for f in &mesh.faces {
            let [a, b, c] = f.map(|i| mesh.points[i as usize]);
            assert!(orient(a, b, c) > 0.0, "face {f:?} turned over");
            // Every triangle of a moved point keeps its shape (the others are refinement's).
            if f.iter()
                .any(|&v| untouched[v as usize] != mesh.points[v as usize])
            {
                assert!(
                    well_shaped(&mesh, *f, usize::MAX, DVec2::ZERO, min_sin),
                    "{f:?}"
                );
            }
        }
    }

    #[test]
    fn a_point_next_to_a_seam_or_a_joining_contour_stays() {
        let outline = ellipse(60.0, 40.0, 190);
        let mut mesh = triangulate_side(&[&outline], &[], &Density::default()).unwrap();
        let before = mesh.points.clone();
        let own = mesh.own;
        grade_towards_silhouette(&mut mesh, &[outline.len()], &vec![false; own], own);
        assert_eq!(before, mesh.points);
    }
}
