//! Small exact-enough predicates on polylines in the canvas plane (px).
//!
//! Orientation is computed with the plain formula `(b − a) × (c − a)` on the raw coordinates, so
//! with y pointing down a positive value means *clockwise on screen*. Nothing here depends on
//! which way that looks; callers only compare signs.

use glam::DVec2;

/// z-component of the 2D cross product.
#[inline]
pub fn cross(a: DVec2, b: DVec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Twice the signed area of triangle (a, b, c).
#[inline]
pub fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    cross(b - a, c - a)
}

/// Signed area of a closed polygon (the last point joins the first).
pub fn signed_area(points: &[DVec2]) -> f64 {
    let n = points.len();
    if n < 3 {
        return 0.0;
    }
    let mut s = 0.0;
    for i in 0..n {
        s += cross(points[i], points[(i + 1) % n]);
    }
    0.5 * s
}

/// Crossing-number (even–odd) point-in-polygon test.
pub fn point_in_polygon(p: DVec2, points: &[DVec2]) -> bool {
    let n = points.len();
    let mut inside = false;
    let mut j = n.wrapping_sub(1);
    for i in 0..n {
        let (a, b) = (points[i], points[j]);
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if p.x < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// Distance from `p` to the segment `a`–`b`.
pub fn distance_to_segment(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    closest_on_segment(p, a, b).distance(p)
}

/// The point of segment `ab` nearest to `p` (`a` for a segment of zero length).
pub fn closest_on_segment(p: DVec2, a: DVec2, b: DVec2) -> DVec2 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    a + ab * t
}

/// Distance from `p` to a closed polygon's boundary.
pub fn distance_to_boundary(p: DVec2, points: &[DVec2]) -> f64 {
    let n = points.len();
    let mut best = f64::INFINITY;
    for i in 0..n {
        best = best.min(distance_to_segment(p, points[i], points[(i + 1) % n]));
    }
    best
}

/// Proper crossing of segments `p0`–`p1` and `q0`–`q1`: the parameter along the first segment and
/// the crossing point. Touching and collinear overlaps are not proper crossings (see
/// [`segments_touch`]).
pub fn proper_crossing(p0: DVec2, p1: DVec2, q0: DVec2, q1: DVec2) -> Option<(f64, DVec2)> {
    let d1 = orient(q0, q1, p0);
    let d2 = orient(q0, q1, p1);
    let d3 = orient(p0, p1, q0);
    let d4 = orient(p0, p1, q1);
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        let t = d1 / (d1 - d2);
        Some((t, p0 + (p1 - p0) * t))
    } else {
        None
    }
}

/// Whether two segments come closer than `tol` (px): crossings, touches and overlaps.
pub fn segments_touch(p0: DVec2, p1: DVec2, q0: DVec2, q1: DVec2, tol: f64) -> bool {
    if proper_crossing(p0, p1, q0, q1).is_some() {
        return true;
    }
    distance_to_segment(p0, q0, q1) < tol
        || distance_to_segment(p1, q0, q1) < tol
        || distance_to_segment(q0, p0, p1) < tol
        || distance_to_segment(q1, p0, p1) < tol
}

/// Axis-aligned bounding box of a point set: (min, max).
pub fn bounds(points: impl IntoIterator<Item = DVec2>) -> (DVec2, DVec2) {
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for p in points {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    (lo, hi)
}

/// A set of segments indexed for pairwise tests by a sweep over x: every pair whose x-ranges
/// overlap is visited once. Near-linear for outlines, where a vertical line meets few segments.
pub fn for_each_overlapping_pair(
    segments: &[(DVec2, DVec2)],
    pad: f64,
    mut visit: impl FnMut(usize, usize) -> bool,
) {
    let mut order: Vec<usize> = (0..segments.len()).collect();
    let xmin = |s: &(DVec2, DVec2)| s.0.x.min(s.1.x) - pad;
    let xmax = |s: &(DVec2, DVec2)| s.0.x.max(s.1.x) + pad;
    order.sort_by(|&a, &b| xmin(&segments[a]).total_cmp(&xmin(&segments[b])));
    for (k, &i) in order.iter().enumerate() {
        let si = &segments[i];
        let (hi_x, lo_y, hi_y) = (xmax(si), si.0.y.min(si.1.y) - pad, si.0.y.max(si.1.y) + pad);
        for &j in &order[k + 1..] {
            let sj = &segments[j];
            if xmin(sj) > hi_x {
                break;
            }
            if sj.0.y.max(sj.1.y) < lo_y || sj.0.y.min(sj.1.y) > hi_y {
                continue;
            }
            if !visit(i.min(j), i.max(j)) {
                return;
            }
        }
    }
}
