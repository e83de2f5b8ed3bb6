//! Point queries against a set of closed polygons (canvas px), indexed by horizontal bands so
//! each query reads only the edges near its y.
//!
//! Why: classifying merging boundaries asks, for every closing-segment point of every part,
//! whether it lies inside each other part and how far it is from that part's boundary. Done
//! edge by edge that is (points × parts × edges) — minutes for a hostile sketch of hundreds of
//! overlapping parts. With √n bands of edges a query costs about √n instead of n.

use super::polygon::distance_to_segment;
use glam::DVec2;

/// Edges of closed polygons bucketed by the horizontal bands their y-range meets.
#[derive(Debug, Clone)]
pub struct BandIndex {
    edges: Vec<(DVec2, DVec2)>,
    lo: DVec2,
    hi: DVec2,
    band_height: f64,
    bands: Vec<Vec<u32>>,
}

impl BandIndex {
    /// Indexes the edges of `loops` (each closed: its last point joins its first).
    pub fn new<'a>(loops: impl IntoIterator<Item = &'a [DVec2]>) -> Self {
        let mut edges = Vec::new();
        for l in loops {
            let n = l.len();
            for i in 0..n {
                edges.push((l[i], l[(i + 1) % n]));
            }
        }
        let (lo, hi) = super::polygon::bounds(edges.iter().flat_map(|e| [e.0, e.1]));
        let count = ((edges.len() as f64).sqrt().ceil() as usize).clamp(1, 4096);
        let height = hi.y - lo.y;
        let band_height = if height > 0.0 && height.is_finite() {
            height / count as f64
        } else {
            1.0
        };
        let mut bands = vec![Vec::new(); count];
        let mut index = BandIndex {
            edges: Vec::new(),
            lo,
            hi,
            band_height,
            bands: Vec::new(),
        };
        for (k, e) in edges.iter().enumerate() {
            let (a, b) = index.band_range(e.0.y.min(e.1.y), e.0.y.max(e.1.y), count);
            for band in &mut bands[a..=b] {
                band.push(k as u32);
            }
        }
        index.edges = edges;
        index.bands = bands;
        index
    }

    fn band_range(&self, y0: f64, y1: f64, count: usize) -> (usize, usize) {
        let band = |y: f64| {
            let t = ((y - self.lo.y) / self.band_height).floor();
            if t.is_nan() || t < 0.0 {
                0
            } else {
                (t as usize).min(count - 1)
            }
        };
        (band(y0), band(y1))
    }

    /// The bounding box of every indexed edge: (min, max).
    pub fn bounds(&self) -> (DVec2, DVec2) {
        (self.lo, self.hi)
    }

    /// Even–odd containment (the same rule as [`super::polygon::point_in_polygon`] applied
    /// to every loop).
    pub fn contains(&self, p: DVec2) -> bool {
        if self.bands.is_empty() || p.y < self.lo.y || p.y > self.hi.y || p.x > self.hi.x {
            return false;
        }
        let (k, _) = self.band_range(p.y, p.y, self.bands.len());
        let mut inside = false;
        for &e in &self.bands[k] {
            let (a, b) = self.edges[e as usize];
            if (a.y > p.y) != (b.y > p.y) {
                let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
                if p.x < x {
                    inside = !inside;
                }
            }
        }
        inside
    }

    /// Whether some edge lies within `d` px of `p`.
    pub fn any_edge_within(&self, p: DVec2, d: f64) -> bool {
        if self.bands.is_empty() {
            return false;
        }
        let (a, b) = self.band_range(p.y - d, p.y + d, self.bands.len());
        self.bands[a..=b].iter().any(|band| {
            band.iter().any(|&e| {
                let (s, t) = self.edges[e as usize];
                s.x.min(t.x) <= p.x + d
                    && s.x.max(t.x) >= p.x - d
                    && distance_to_segment(p, s, t) <= d
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::polygon::{distance_to_boundary, point_in_polygon};

    #[test]
    fn agrees_with_the_plain_predicates() {
        // A star with a hole: many edges, concave, two loops.
        let star: Vec<DVec2> = (0..200)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / 200.0;
                let r = if i % 2 == 0 { 100.0 } else { 60.0 };
                DVec2::new(300.0 + r * a.cos(), 200.0 + r * a.sin())
            })
            .collect();
        let hole: Vec<DVec2> = (0..30)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / 30.0;
                DVec2::new(300.0 + 20.0 * a.cos(), 200.0 + 20.0 * a.sin())
            })
            .collect();
        let index = BandIndex::new([star.as_slice(), hole.as_slice()]);
        let mut state = 12345u64;
        for _ in 0..5_000 {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let x = 180.0 + 240.0 * ((state >> 11) as f64 / (1u64 << 53) as f64);
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let y = 80.0 + 240.0 * ((state >> 11) as f64 / (1u64 << 53) as f64);
            let p = DVec2::new(x, y);
            let expect = point_in_polygon(p, &star) != point_in_polygon(p, &hole);
            assert_eq!(index.contains(p), expect, "{p}");
            let d = distance_to_boundary(p, &star).min(distance_to_boundary(p, &hole));
            for margin in [0.5, 3.0, 15.0] {
                assert_eq!(
                    index.any_edge_within(p, margin),
                    d <= margin,
                    "{p} {margin}"
                );
            }
        }
    }
}
