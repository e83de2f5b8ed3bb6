//! A raster region (the reference app's filled mask and outline images) traced into a stroke whose
//! closing segment spans the region's junction pixels, so the core's merging-boundary rule finds
//! the seam the reference stitched along.
//!
//! Pixel (i, j) of a raster is centred on canvas point (i, j) (the reference's convention: a
//! sketched point lands on the pixel of its coordinates), so pixel (i, j) covers
//! [i − ½, i + ½] × [j − ½, j + ½] canvas px.
//!
//! The boundary is followed along pixel edges ("crack following") with the region on the right,
//! and each edge contributes its midpoint: the polygon through them is the 0.5 iso-line of the
//! mask (what marching squares gives), enclosing the mask's pixels to within ⅛ px² per corner, so
//! the model's silhouette matches the mask rather than a polygon through pixel centres half a
//! pixel inside it. Diagonal neighbours are not connected (4-connectivity), as in the reference's
//! boundary walk.

use glam::DVec2;

/// A traced region.
#[derive(Debug, Clone, PartialEq)]
pub struct TracedRegion {
    /// The stroke (canvas px): the region's outer boundary, starting just after its longest run of
    /// junction pixels and ending just before it, so its closing segment crosses that run.
    pub points: Vec<DVec2>,
    /// How many boundary edges the closing segment replaced (0: the region was drawn closed).
    pub junction_edges: usize,
    /// Further pieces of the region (4-connected components of 10 px or more) that were left out:
    /// a stroke is one loop.
    pub other_pieces: usize,
}

/// A grey raster: `w × h` values, row-major, top row first.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Gray {
    pub w: usize,
    pub h: usize,
    pub pixels: Vec<u8>,
}

impl Gray {
    pub fn filled(w: usize, h: usize, v: u8) -> Gray {
        Gray {
            w,
            h,
            pixels: vec![v; w * h],
        }
    }

    /// The value at (x, y), or `None` outside.
    pub fn get(&self, x: i64, y: i64) -> Option<u8> {
        if x < 0 || y < 0 || x as usize >= self.w || y as usize >= self.h {
            return None;
        }
        self.pixels.get(y as usize * self.w + x as usize).copied()
    }

    /// This raster cropped to at most `w × h`, anchored at the top-left. The reference pads a
    /// smaller region image with background; [`trace_region`] reads every pixel outside a raster
    /// as background, so cropping is all that is left to do.
    pub fn cropped(&self, w: usize, h: usize) -> Gray {
        let (cw, ch) = (w.min(self.w), h.min(self.h));
        if (cw, ch) == (self.w, self.h) && self.pixels.len() == cw * ch {
            return self.clone();
        }
        let mut out = Gray::filled(cw, ch, 255);
        for (y, row) in out.pixels.chunks_exact_mut(cw.max(1)).take(ch).enumerate() {
            if let Some(src) = self.pixels.get(y * self.w..y * self.w + cw) {
                row.copy_from_slice(src);
            }
        }
        out
    }
}

/// Smallest piece of a region counted as "left out" (px).
const MIN_PIECE_PX: usize = 10;

/// Traces the largest 4-connected piece of `mask` (non-zero = inside). Boundary edges whose
/// inside pixel is not stroke ink in `outline` (value ≠ 0: the reference's junction grey 64, or
/// background) are junction edges. `None` when the mask is empty.
pub fn trace_region(mask: &Gray, outline: &Gray) -> Option<TracedRegion> {
    // Work inside the mask's bounding box (a region is usually a small part of the canvas):
    // pixel (x, y) of the box is pixel (x0 + x, y0 + y) of the rasters.
    let rows = || mask.pixels.chunks_exact(mask.w.max(1)).take(mask.h);
    let y0 = rows().position(|r| r.iter().any(|&v| v != 0))?;
    let y1 = mask.h - rows().rev().position(|r| r.iter().any(|&v| v != 0))?;
    let x0 = rows()
        .filter_map(|r| r.iter().position(|&v| v != 0))
        .min()?;
    let x1 = mask.w
        - rows()
            .filter_map(|r| r.iter().rev().position(|&v| v != 0))
            .min()?;
    let (w, h) = (x1 - x0, y1 - y0);
    let (ox, oy) = (x0 as i64, y0 as i64);
    let inside = |x: i64, y: i64| {
        x >= 0
            && y >= 0
            && (x as usize) < w
            && (y as usize) < h
            && mask.get(ox + x, oy + y).is_some_and(|v| v != 0)
    };
    // Label the 4-connected pieces; keep the largest.
    let mut label = vec![u32::MAX; w * h];
    let mut sizes: Vec<usize> = Vec::new();
    let mut stack = Vec::new();
    for start in 0..w * h {
        if label[start] != u32::MAX || !inside((start % w) as i64, (start / w) as i64) {
            continue;
        }
        let id = sizes.len() as u32;
        let mut size = 0;
        label[start] = id;
        stack.push(start);
        while let Some(i) = stack.pop() {
            size += 1;
            let (x, y) = ((i % w) as i64, (i / w) as i64);
            for (nx, ny) in [(x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)] {
                if inside(nx, ny) {
                    let j = ny as usize * w + nx as usize;
                    if label[j] == u32::MAX {
                        label[j] = id;
                        stack.push(j);
                    }
                }
            }
        }
        sizes.push(size);
    }
    let (keep, _) = sizes.iter().enumerate().max_by_key(|(_, s)| **s)?;
    let other_pieces = sizes
        .iter()
        .enumerate()
        .filter(|(i, s)| *i != keep && **s >= MIN_PIECE_PX)
        .count();
    let keep = keep as u32;
    let ours = |x: i64, y: i64| {
        x >= 0
            && y >= 0
            && (x as usize) < w
            && (y as usize) < h
            && label[y as usize * w + x as usize] == keep
    };
    // The first pixel in scan order has its top edge on the outer boundary.
    let first = label.iter().position(|&l| l == keep)?;
    let start = ((first % w) as i64, (first / w) as i64);
    // Corner (cx, cy) is the top-left corner of pixel (cx, cy). Walking direction d with the
    // region on the right (y down), the right-hand normal is n = (−d.y, d.x); the pixel right of
    // the edge from corner c is ((2c + d + n − 1) / 2) and the one left of it ((2c + d − n − 1) / 2).
    let right_of = |c: (i64, i64), d: (i64, i64)| {
        let n = (-d.1, d.0);
        (
            (2 * c.0 + d.0 + n.0 - 1).div_euclid(2),
            (2 * c.1 + d.1 + n.1 - 1).div_euclid(2),
        )
    };
    let left_of = |c: (i64, i64), d: (i64, i64)| {
        let n = (-d.1, d.0);
        (
            (2 * c.0 + d.0 - n.0 - 1).div_euclid(2),
            (2 * c.1 + d.1 - n.1 - 1).div_euclid(2),
        )
    };
    let mut points = Vec::new();
    let mut junction = Vec::new();
    let (mut c, mut d) = (start, (1i64, 0i64));
    let limit = 4 * w * h + 4;
    loop {
        let p = right_of(c, d);
        points.push(DVec2::new(
            (ox + c.0) as f64 + d.0 as f64 / 2.0 - 0.5,
            (oy + c.1) as f64 + d.1 as f64 / 2.0 - 0.5,
        ));
        junction.push(outline.get(ox + p.0, oy + p.1).unwrap_or(255) != 0);
        c = (c.0 + d.0, c.1 + d.1);
        let (ahead_right, ahead_left) = (right_of(c, d), left_of(c, d));
        let n = (-d.1, d.0);
        d = if !ours(ahead_right.0, ahead_right.1) {
            n
        } else if ours(ahead_left.0, ahead_left.1) {
            (-n.0, -n.1)
        } else {
            d
        };
        if (c, d) == (start, (1, 0)) || points.len() > limit {
            break;
        }
    }
    let n = points.len();
    let (run_start, run_len) = longest_cyclic_run(&junction);
    let junction_edges = if run_len == n { 0 } else { run_len };
    let first_drawn = (run_start + junction_edges) % n;
    let points = (0..n - junction_edges)
        .map(|k| points[(first_drawn + k) % n])
        .collect();
    Some(TracedRegion {
        points,
        junction_edges,
        other_pieces,
    })
}

/// The longest run of `true` in a cyclic sequence: (start, length).
fn longest_cyclic_run(flags: &[bool]) -> (usize, usize) {
    let n = flags.len();
    if flags.iter().all(|&f| f) {
        return (0, n);
    }
    // Start scanning just after a `false`, so no run wraps past the scan's start.
    let origin = flags.iter().position(|&f| !f).unwrap_or(0) + 1;
    let (mut best, mut cur_start, mut cur_len) = ((0, 0), 0, 0);
    for k in 0..n {
        let i = (origin + k) % n;
        if flags[i] {
            if cur_len == 0 {
                cur_start = i;
            }
            cur_len += 1;
            if cur_len > best.1 {
                best = (cur_start, cur_len);
            }
        } else {
            cur_len = 0;
        }
    }
    best
}
