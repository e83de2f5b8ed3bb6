//! Grading a side's mesh towards its silhouette, before inflation: in thin parts, rings of
//! points parallel to the drawn contour go in before refinement ([`ring_points`]); after it, the
//! interior vertices next to a drawn contour are moved closer to it
//! ([`grade_towards_silhouette`]).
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
use crate::geometry::band_index::BandIndex;
use crate::geometry::polygon::{closest_on_segment, orient, point_in_polygon, signed_area};
use crate::linalg::buckets::Buckets;
use glam::DVec2;

/// The first ring's distance from the contour as a share of the local half-width w. The rim's
/// dihedral angle is `2·atan(sqrt(d₁ / 2w))` for a square-root profile, 30° at d₁ = 0.144·w;
/// rings at k²·d₁ then turn the profile by less than that at each ring.
pub const RING_SHARE: f64 = 0.12;

/// Parts narrower than this half-width (px) get rings. Measured (200 generated characters at
/// rest; the quadruped settled): no rings p99 median 87.3°, quadruped 6,364 vertices, settled
/// max 116.0°; under 12 px 61.1°, 6,410, 116.0°; under 16 px 59.7°, 6,441, 106.1°; under 24 px
/// 57.4°, 6,786, 115.9° — wider parts gain little for their vertices.
pub const RING_MAX_HALF_WIDTH: f64 = 16.0;

/// Most ring points per contour sample, both sides together: ring k (k²·RING_SHARE ≤
/// RING_REACH) takes every k-th sample, on front and back — 3 with today's constants.
pub const RING_POINTS_PER_SAMPLE: f64 = ring_points_per_sample();

const fn ring_points_per_sample() -> f64 {
    let (mut k, mut per_side) = (1u32, 0.0);
    while (k * k) as f64 * RING_SHARE <= RING_REACH {
        per_side += 1.0 / k as f64;
        k += 1;
    }
    2.0 * per_side
}

/// Rings stop short of this share of the half-width: refinement fills the middle.
const RING_REACH: f64 = 0.55;

/// Points of rings inside a thin part, parallel to its drawn contour, at `k²·RING_SHARE·w` from
/// it (k = 1, 2, …; every k-th contour point on ring k), where the local half-width `w` is under
/// [`RING_MAX_HALF_WIDTH`].
///
/// Why: a part a few pixels wide is meshed by refinement with its first interior vertex about a
/// third of the way across, so its rim (where front meets back) is a 60–100° crease however
/// the rest of the model is meshed; the grading of [`grade_towards_silhouette`] cannot move a
/// vertex that refinement did not make. Rings spaced quadratically follow the square-root
/// profile, which turns fastest at the contour.
///
/// - `loops`: the part's outline loops (px), even–odd;
/// - `rim`: per own loop point (loops concatenated), whether it is a drawn contour at height 0;
/// - `half_width`: per own loop point, the local half-width estimate (px);
/// - `seams`: seam chains on this side: no ring comes within two contour spacings of them.
pub fn ring_points(
    loops: &[&[DVec2]],
    rim: &[bool],
    half_width: &[f64],
    seams: &[&[DVec2]],
) -> Vec<DVec2> {
    let mut out = Vec::new();
    let mut start = 0;
    // Built at the first thin point: most parts have none.
    let mut outline: Option<BandIndex> = None;
    for (li, l) in loops.iter().enumerate() {
        let n = l.len();
        if n < 3 || start + n > rim.len() || start + n > half_width.len() {
            start += n;
            continue;
        }
        // Inward is to the left of a counter-clockwise loop at even depth, to the right inside a
        // hole.
        let depth = loops
            .iter()
            .enumerate()
            .filter(|&(lj, o)| lj != li && point_in_polygon(l[0], o))
            .count();
        let left = (signed_area(l) > 0.0) == (depth % 2 == 0);
        let mut last_on_ring: Vec<Option<DVec2>> = Vec::new();
        for i in 0..n {
            let w = half_width[start + i];
            let thin = w.is_finite() && w > 0.0 && w < RING_MAX_HALF_WIDTH;
            if !rim[start + i] || !thin {
                continue;
            }
            let (prev, next) = (l[(i + n - 1) % n], l[(i + 1) % n]);
            let spacing = 0.5 * (prev.distance(l[i]) + next.distance(l[i]));
            let t = (next - prev).normalize_or_zero();
            if t == DVec2::ZERO || spacing <= 0.0 {
                continue;
            }
            let normal = if left {
                DVec2::new(-t.y, t.x)
            } else {
                DVec2::new(t.y, -t.x)
            };
            let keep_off = 2.0 * spacing;
            let near_seam = seams.iter().any(|s| {
                s.iter()
                    .any(|&q| q.distance_squared(l[i]) < keep_off * keep_off)
            });
            if near_seam {
                continue;
            }
            let d1 = RING_SHARE * w;
            for k in 1usize.. {
                let d = (k * k) as f64 * d1;
                if d > RING_REACH * w {
                    break;
                }
                if i % k != 0 {
                    continue;
                }
                let p = l[i] + d * normal;
                // Near a tip the width estimate can exceed the true distance across, and a
                // point a tenth of a pixel from the other side makes a sliver triangle whose
                // normal is noise (a 166° knife-edge at rest). Each ring point keeps at least
                // half its own distance from every contour.
                let index = outline.get_or_insert_with(|| BandIndex::new(loops.iter().copied()));
                if index.any_edge_within(p, 0.5 * d) {
                    continue;
                }
                if last_on_ring.len() < k {
                    last_on_ring.resize(k, None);
                }
                // Where rings converge (a concave bend) keep them apart.
                let min_gap = 0.5 * k as f64 * spacing;
                if last_on_ring[k - 1].is_some_and(|q| q.distance(p) < min_gap) {
                    continue;
                }
                last_on_ring[k - 1] = Some(p);
                out.push(p);
            }
        }
        start += n;
    }
    out
}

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
    let star = Buckets::build(n, |sink| {
        for (fi, f) in mesh.faces.iter().enumerate() {
            for &v in f {
                sink(v as usize, fi as u32);
            }
        }
    });
    for v in first_steiner..n {
        let mut touches_silhouette = false;
        let mut touches_other = false;
        for &fi in star.of(v) {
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
        for &fi in star.of(v) {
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
        // A side's faces are all counter-clockwise.
        pull_towards(&mut mesh.points, &mesh.faces, star.of(v), v, q, Some(1.0));
    }
}

/// Moves vertex `v` towards `q` to [`RIM_PULL`] of its distance, or halfway to that, or not at
/// all: the first that leaves every face of its star (`star`, indices into `faces`) with
/// orientation sign `sign` (`None`: the sign each face has before the move) and no angle under
/// [`MIN_ANGLE_DEG`].
fn pull_towards(
    points: &mut [DVec2],
    faces: &[[u32; 3]],
    star: &[u32],
    v: usize,
    q: DVec2,
    sign: Option<f64>,
) {
    let min_sin = MIN_ANGLE_DEG.to_radians().sin();
    let p = points[v];
    for share in [RIM_PULL, 0.5 * (1.0 + RIM_PULL)] {
        let moved = q + share * (p - q);
        let shaped = star.iter().all(|&fi| {
            let f = faces[fi as usize];
            let sign = sign.unwrap_or_else(|| {
                let [a, b, c] = f.map(|i| points[i as usize]);
                orient(a, b, c).signum()
            });
            well_shaped(points, f, v, moved, min_sin, sign)
        });
        if shaped {
            points[v] = moved;
            return;
        }
    }
}

/// Whether face `f`, with vertex `v` at `at`, keeps orientation sign `sign` (+1 for
/// counter-clockwise in raw coordinates) and every angle's sine above `min_sin`.
fn well_shaped(
    points: &[DVec2],
    f: [u32; 3],
    v: usize,
    at: DVec2,
    min_sin: f64,
    sign: f64,
) -> bool {
    let p = f.map(|i| {
        if i as usize == v {
            at
        } else {
            points[i as usize]
        }
    });
    let twice_area = sign * orient(p[0], p[1], p[2]);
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

/// Moves the free vertices next to a crotch line towards it, as [`grade_towards_silhouette`]
/// does next to a drawn contour.
///
/// Why: lip B and the child's other-side seam are held at height 0 (see
/// [`super::stitch`]), so the host's surface under the child and the child's other side leave
/// them with the square-root profile's vertical tangent, a rounded fold inside the volume
/// exactly like a silhouette. Refinement leaves the first vertex next to that line 3–5 px away,
/// which gave the quadruped's lip-B edges 33–49° creases, the largest group of its sharp edges
/// after the rims. The lines are only known once the sides are stitched, so this works on the
/// assembly rather than per side.
///
/// - `positions`: every vertex (canvas px), moved in place;
/// - `faces`: the assembly's faces (front faces clockwise in raw coordinates, back faces
///   counter-clockwise: each keeps the sign it has);
/// - `free`: per vertex, whether it may move (interior vertices of one surface);
/// - `lines`: each crotch line's vertices in order (seam end, lip B or the other-side copies,
///   seam end). A vertex moves only when every fixed vertex of its star lies on these lines.
pub fn grade_towards_crotch(
    positions: &mut [DVec2],
    faces: &[[u32; 3]],
    free: &[bool],
    lines: &[Vec<u32>],
) {
    let n = positions.len();
    if free.len() != n || lines.is_empty() {
        return;
    }
    // Per inner line vertex: its two neighbours along the line (line ends are not inner: a
    // vertex next to one does not move).
    let mut along: Vec<Option<[u32; 2]>> = vec![None; n];
    for line in lines {
        if line.iter().any(|&v| v as usize >= n) {
            return;
        }
        for w in line.windows(3) {
            along[w[1] as usize] = Some([w[0], w[2]]);
        }
    }
    // Only the free vertices of faces on a line can move: number them, and gather their stars
    // in one pass over the faces (a star per vertex of the whole model cost more than the
    // grading itself).
    let mut slot = vec![u32::MAX; n];
    let mut candidates: Vec<u32> = Vec::new();
    for f in faces {
        if f.iter().any(|&w| along[w as usize].is_some()) {
            for &v in f {
                if free[v as usize] && slot[v as usize] == u32::MAX {
                    slot[v as usize] = candidates.len() as u32;
                    candidates.push(v);
                }
            }
        }
    }
    if candidates.is_empty() {
        return;
    }
    // In vertex order: each move sees the moves before it.
    candidates.sort_unstable();
    for (c, &v) in candidates.iter().enumerate() {
        slot[v as usize] = c as u32;
    }
    let star = Buckets::build(candidates.len(), |sink| {
        for (fi, f) in faces.iter().enumerate() {
            for &v in f {
                sink(slot[v as usize] as usize, fi as u32);
            }
        }
    });
    for (c, &v) in candidates.iter().enumerate() {
        let v = v as usize;
        let star = star.of(c);
        let mut touches_line = false;
        let mut touches_other = false;
        for &fi in star {
            for &w in &faces[fi as usize] {
                let w = w as usize;
                if w == v || free[w] {
                    continue;
                }
                // A seam end is a point pin where four surfaces meet: its dimple is the
                // model's sharpest edge, and moving a vertex of it sharpens it further.
                if along[w].is_some() {
                    touches_line = true;
                } else {
                    touches_other = true;
                }
            }
        }
        if !touches_line || touches_other {
            continue;
        }
        let p = positions[v];
        let mut nearest: Option<(f64, DVec2)> = None;
        for &fi in star {
            for &w in &faces[fi as usize] {
                let Some(ends) = along[w as usize] else {
                    continue;
                };
                for u in ends {
                    let q = closest_on_segment(p, positions[w as usize], positions[u as usize]);
                    let d = p.distance_squared(q);
                    if nearest.is_none_or(|(best, _)| d < best) {
                        nearest = Some((d, q));
                    }
                }
            }
        }
        let Some((_, q)) = nearest else { continue };
        // Front faces are clockwise, back faces counter-clockwise: each keeps the sign it has.
        pull_towards(positions, faces, star, v, q, None);
    }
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
                    well_shaped(&mesh.points, *f, usize::MAX, DVec2::ZERO, min_sin, 1.0),
                    "{f:?}"
                );
            }
        }
    }

    #[test]
    fn rings_lie_inside_at_their_graded_distances_and_keep_off_seams() {
        let outline = ellipse(60.0, 6.0, 160);
        let n = outline.len();
        let w = 6.0;
        let rings = ring_points(&[&outline], &vec![true; n], &vec![w; n], &[]);
        assert!(
            rings.len() > n,
            "{} ring points for {n} samples",
            rings.len()
        );
        let dist = |p: DVec2| {
            (0..n)
                .map(|k| p.distance(closest_on_segment(p, outline[k], outline[(k + 1) % n])))
                .fold(f64::INFINITY, f64::min)
        };
        for &p in &rings {
            assert!(point_in_polygon(p, &outline), "{p} outside");
            let d = dist(p);
            assert!(
                d <= 4.0 * RING_SHARE * w + 0.05,
                "{p} at {d} px: past the last ring"
            );
            // Along the flat middle (not the tips, where the sides close in) each point is on
            // its ring: k²·RING_SHARE·w from the contour.
            if p.x.abs() < 30.0 {
                let on_ring = [1.0, 4.0]
                    .iter()
                    .any(|k| (d - k * RING_SHARE * w).abs() < 0.1 * k * RING_SHARE * w + 0.05);
                assert!(on_ring, "{p} at {d} px from the contour");
            }
        }
        // No ring where the contour is not a silhouette, nor next to a seam.
        assert!(ring_points(&[&outline], &vec![false; n], &vec![w; n], &[]).is_empty());
        let seam: Vec<DVec2> = outline.clone();
        assert!(ring_points(&[&outline], &vec![true; n], &vec![w; n], &[&seam]).is_empty());
        // Wide parts get none.
        let wide = vec![RING_MAX_HALF_WIDTH + 1.0; n];
        assert!(ring_points(&[&outline], &vec![true; n], &wide, &[]).is_empty());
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
