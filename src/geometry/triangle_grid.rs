//! A uniform grid over triangles projected to the canvas plane, for "which triangle lies under
//! this point" queries with exact point-in-triangle tests (not bounding boxes, not a fixed
//! raster). The grid is sized to the triangles it holds, so geometry anywhere is found.

use super::polygon::orient;
use glam::DVec2;

/// Barycentric coordinates of `p` in triangle (a, b, c), or `None` for a degenerate triangle.
pub fn barycentric(p: DVec2, a: DVec2, b: DVec2, c: DVec2) -> Option<[f64; 3]> {
    let area = orient(a, b, c);
    if area.abs() < 1e-12 {
        return None;
    }
    let wa = orient(p, b, c) / area;
    let wb = orient(a, p, c) / area;
    Some([wa, wb, 1.0 - wa - wb])
}

/// A grid cell for `faces` (px): about two mean edge lengths in the canvas plane (each face's
/// first edge stands for it), at least 1 px. A cell holds a handful of faces, so a query reads
/// few candidates and a face spans few cells. `xy` gives a vertex's canvas position.
pub fn cell_of_two_mean_edges(faces: &[[u32; 3]], xy: impl Fn(usize) -> DVec2) -> f64 {
    let total: f64 = faces
        .iter()
        .map(|f| xy(f[0] as usize).distance(xy(f[1] as usize)))
        .sum();
    (2.0 * total / faces.len().max(1) as f64).max(1.0)
}

/// Triangles bucketed by the grid cells their bounding boxes overlap.
#[derive(Debug, Clone, Default)]
pub struct TriangleGrid {
    origin: DVec2,
    cell: f64,
    cols: usize,
    rows: usize,
    /// CSR layout: `starts[c]..starts[c + 1]` indexes `items` for cell `c`.
    starts: Vec<u32>,
    items: Vec<u32>,
}

impl TriangleGrid {
    /// Builds the grid over `triangles` (each an index triple into `points`, positions in px).
    /// `cell` is the cell size in px; about twice the typical edge length works well.
    pub fn build(points: &[DVec2], triangles: &[[u32; 3]], cell: f64) -> Self {
        let mut grid = TriangleGrid::default();
        grid.rebuild(points, triangles, cell);
        grid
    }

    /// Rebuilds in place, reusing allocations (the solver calls this every frame).
    pub fn rebuild(&mut self, points: &[DVec2], triangles: &[[u32; 3]], cell: f64) {
        let cell = if cell.is_finite() && cell > 0.0 {
            cell
        } else {
            8.0
        };
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        for t in triangles {
            for &v in t {
                let p = points[v as usize];
                if p.is_finite() {
                    lo = lo.min(p);
                    hi = hi.max(p);
                }
            }
        }
        self.starts.clear();
        self.items.clear();
        if triangles.is_empty() || lo.x > hi.x || !lo.is_finite() {
            self.cols = 0;
            self.rows = 0;
            self.starts.push(0);
            return;
        }
        // Keep the grid bounded even for absurd extents: at most ~1M cells.
        let extent = hi - lo;
        let mut cell = cell;
        while (extent.x / cell + 1.0) * (extent.y / cell + 1.0) > 1.0e6 {
            cell *= 2.0;
        }
        self.origin = lo;
        self.cell = cell;
        self.cols = (extent.x / cell) as usize + 1;
        self.rows = (extent.y / cell) as usize + 1;
        let ncells = self.cols * self.rows;
        let mut counts = vec![0u32; ncells + 1];
        let range = |g: &Self, t: &[u32; 3]| -> Option<(usize, usize, usize, usize)> {
            let (a, b, c) = (
                points[t[0] as usize],
                points[t[1] as usize],
                points[t[2] as usize],
            );
            if !(a.is_finite() && b.is_finite() && c.is_finite()) {
                return None;
            }
            let mn = a.min(b).min(c);
            let mx = a.max(b).max(c);
            let (c0, r0) = g.cell_of(mn);
            let (c1, r1) = g.cell_of(mx);
            Some((c0, r0, c1, r1))
        };
        for t in triangles {
            if let Some((c0, r0, c1, r1)) = range(self, t) {
                for r in r0..=r1 {
                    for c in c0..=c1 {
                        counts[r * self.cols + c + 1] += 1;
                    }
                }
            }
        }
        for i in 0..ncells {
            counts[i + 1] += counts[i];
        }
        self.items.resize(counts[ncells] as usize, 0);
        let mut fill = counts.clone();
        for (ti, t) in triangles.iter().enumerate() {
            if let Some((c0, r0, c1, r1)) = range(self, t) {
                for r in r0..=r1 {
                    for c in c0..=c1 {
                        let cell = r * self.cols + c;
                        self.items[fill[cell] as usize] = ti as u32;
                        fill[cell] += 1;
                    }
                }
            }
        }
        self.starts = counts;
    }

    fn cell_of(&self, p: DVec2) -> (usize, usize) {
        let q = (p - self.origin) / self.cell;
        let c = (q.x.max(0.0) as usize).min(self.cols.saturating_sub(1));
        let r = (q.y.max(0.0) as usize).min(self.rows.saturating_sub(1));
        (c, r)
    }

    /// Indices of the triangles whose bounding boxes share `p`'s cell (candidates only).
    pub fn candidates(&self, p: DVec2) -> &[u32] {
        if self.cols == 0 || !p.is_finite() {
            return &[];
        }
        let q = (p - self.origin) / self.cell;
        if q.x < 0.0 || q.y < 0.0 || q.x >= self.cols as f64 || q.y >= self.rows as f64 {
            return &[];
        }
        let cell = q.y as usize * self.cols + q.x as usize;
        &self.items[self.starts[cell] as usize..self.starts[cell + 1] as usize]
    }

    /// Every triangle whose projection contains `p` (boundary included, within `eps` in
    /// barycentric terms), with `p`'s barycentric coordinates in it.
    pub fn locate_all<'a>(
        &'a self,
        p: DVec2,
        points: &'a [DVec2],
        triangles: &'a [[u32; 3]],
        eps: f64,
    ) -> impl Iterator<Item = (u32, [f64; 3])> + 'a {
        self.candidates(p).iter().filter_map(move |&ti| {
            let t = triangles[ti as usize];
            let w = barycentric(
                p,
                points[t[0] as usize],
                points[t[1] as usize],
                points[t[2] as usize],
            )?;
            (w[0] >= -eps && w[1] >= -eps && w[2] >= -eps).then_some((ti, w))
        })
    }
}
