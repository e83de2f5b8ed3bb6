//! Stroke clean-up: from the points a pointer delivered to an [`Outline`] — evenly spaced, the
//! drawn contour smoothed, closed by its closing segment, free of self-crossings.
//!
//! Order matters: resample first (so every later step sees ~`spacing` px edges), then resolve
//! self-crossings ([`super::crossing`]), then smooth the drawn contour only — the closing segment
//! stays straight because it may become a seam whose points are inserted, unchanged, into the
//! host's triangulation.

use super::crossing;
use crate::geometry::polygon::{self, bounds, signed_area};
use glam::DVec2;
use std::fmt;

/// One closed boundary loop of a part's region (canvas px). The last point joins the first.
#[derive(Debug, Clone, PartialEq)]
pub struct Loop {
    pub points: Vec<DVec2>,
    /// Per point: it lies on the stroke's closing segment (its two ends included), so it may
    /// become a merging boundary.
    pub closing: Vec<bool>,
}

impl Loop {
    pub fn len(&self) -> usize {
        self.points.len()
    }
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
    /// Rotates the loop so that point `k` becomes point 0.
    pub fn rotate(&mut self, k: usize) {
        self.points.rotate_left(k);
        self.closing.rotate_left(k);
    }
}

/// A part's region: the points where the winding number of the cleaned stroke is nonzero,
/// bounded by non-crossing loops. Crossing any loop toggles inside/outside.
#[derive(Debug, Clone, PartialEq)]
pub struct Outline {
    pub loops: Vec<Loop>,
}

impl Outline {
    /// Whether `p` lies in the region (even–odd over the loops, which equals nonzero winding
    /// for the loops [`super::crossing`] keeps).
    pub fn contains(&self, p: DVec2) -> bool {
        self.loops
            .iter()
            .filter(|l| polygon::point_in_polygon(p, &l.points))
            .count()
            % 2
            == 1
    }

    /// Distance from `p` to the nearest boundary (px).
    pub fn distance_to_boundary(&self, p: DVec2) -> f64 {
        self.loops
            .iter()
            .map(|l| polygon::distance_to_boundary(p, &l.points))
            .fold(f64::INFINITY, f64::min)
    }

    /// Region area (px²).
    pub fn area(&self) -> f64 {
        // Loops alternate inside/outside, so the region area is the alternating sum of loop
        // areas ordered by nesting; for non-nested loops it is the plain sum.
        let mut total = 0.0;
        for (i, l) in self.loops.iter().enumerate() {
            let depth = self
                .loops
                .iter()
                .enumerate()
                .filter(|(j, o)| *j != i && polygon::point_in_polygon(l.points[0], &o.points))
                .count();
            let a = signed_area(&l.points).abs();
            total += if depth % 2 == 0 { a } else { -a };
        }
        total
    }

    pub fn bounds(&self) -> (DVec2, DVec2) {
        bounds(self.loops.iter().flat_map(|l| l.points.iter().copied()))
    }

    pub fn point_count(&self) -> usize {
        self.loops.iter().map(|l| l.len()).sum()
    }
}

/// Clean-up settings, in canvas px.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CleanupParams {
    /// Boundary sample spacing (the reference traces at ~2 px).
    pub spacing: f64,
    /// Passes of 1-2-1 smoothing over the drawn contour.
    pub smoothing_passes: usize,
    /// Loops (lobes) with less area are dropped (px²).
    pub min_area: f64,
}

impl Default for CleanupParams {
    fn default() -> Self {
        CleanupParams {
            spacing: 2.0,
            smoothing_passes: 4,
            min_area: 12.0,
        }
    }
}

impl CleanupParams {
    /// The same settings for a sketch scaled by `s` (lengths × s, areas × s²).
    pub fn scaled(&self, s: f64) -> Self {
        CleanupParams {
            spacing: self.spacing * s,
            smoothing_passes: self.smoothing_passes,
            min_area: self.min_area * s * s,
        }
    }
}

/// Why a part could not be modelled. The message names the problem in the user's terms.
#[derive(Debug, Clone, PartialEq)]
pub enum PartProblem {
    TooFewPoints(usize),
    ZeroArea,
    TooSmall {
        area: f64,
        min: f64,
    },
    Tangled(String),
    /// The outline would need more than [`MAX_SAMPLES`] boundary samples at this spacing.
    TooLong {
        length: f64,
        spacing: f64,
    },
}

impl fmt::Display for PartProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PartProblem::TooFewPoints(n) => write!(
                f,
                "the stroke has {n} distinct point(s); at least three are needed"
            ),
            PartProblem::ZeroArea => write!(f, "the stroke encloses no area"),
            PartProblem::TooSmall { area, min } => write!(
                f,
                "the part is too small to inflate ({area:.1} px², the minimum is {min:.1} px²)"
            ),
            PartProblem::Tangled(m) => write!(f, "the stroke crosses itself too much: {m}"),
            PartProblem::TooLong { length, spacing } => write!(
                f,
                "the stroke is {length:.3e} px long, too long to sample every {spacing} px"
            ),
        }
    }
}

/// A cleaned part: its outline and what clean-up had to say about it.
#[derive(Debug, Clone)]
pub struct Cleaned {
    pub outline: Outline,
    pub notes: Vec<String>,
}

/// Stretches of an outline closer than this share of the sample spacing are treated as
/// touching (see [`crossing::separate_near_touches`]).
const NEAR_TOUCH: f64 = 0.25;

/// Most boundary samples one stroke may get. [`crate::reconstruct::reconstruct`] chooses the
/// spacing so a sketch stays far below it; this is the guard against an allocation that
/// grows with the stroke's length for any other caller.
pub const MAX_SAMPLES: f64 = 1.0e6;

/// Cleans one stroke (canvas px) into an outline.
pub fn clean_stroke(raw: &[DVec2], params: &CleanupParams) -> Result<Cleaned, PartProblem> {
    let spacing = params.spacing.max(1e-6);
    let mut pts: Vec<DVec2> = Vec::with_capacity(raw.len());
    for &p in raw {
        if pts
            .last()
            .is_none_or(|q: &DVec2| q.distance(p) > 1e-6 * spacing)
        {
            pts.push(p);
        }
    }
    while pts.len() > 1 && pts[0].distance(pts[pts.len() - 1]) <= 1e-6 * spacing {
        pts.pop();
    }
    if pts.len() < 3 {
        return Err(PartProblem::TooFewPoints(pts.len()));
    }
    // Collinear strokes enclose nothing (a figure eight's signed area may cancel, so use the
    // absolute fan area).
    let fan: f64 = pts
        .windows(2)
        .map(|w| polygon::orient(pts[0], w[0], w[1]).abs())
        .sum();
    if fan < 1e-9 * spacing * spacing {
        return Err(PartProblem::ZeroArea);
    }
    let length = crate::sketch::limits::stroke_extent(&pts).0;
    let samples = length / spacing;
    if samples.is_nan() || samples > MAX_SAMPLES {
        return Err(PartProblem::TooLong { length, spacing });
    }
    let ring = resample(&pts, spacing);
    if ring.points.len() < 3 {
        return Err(PartProblem::TooSmall {
            area: signed_area(&pts).abs(),
            min: params.min_area,
        });
    }
    let mut notes = Vec::new();
    let mut loops = crossing::resolve(ring, &mut notes).map_err(PartProblem::Tangled)?;
    for l in &mut loops {
        smooth(l, params.smoothing_passes);
    }
    if !crossing::loops_are_simple(&loops, 1e-7 * spacing) {
        // Smoothing pulled a tight spot across itself; keep the unsmoothed loops instead.
        loops = crossing::resolve(resample(&pts, spacing), &mut Vec::new())
            .map_err(PartProblem::Tangled)?;
    }
    loops = crossing::separate_near_touches(loops, NEAR_TOUCH * spacing)
        .map_err(PartProblem::Tangled)?;
    if !crossing::loops_are_simple(&loops, 1e-7 * spacing) {
        // Separated pinches can leave pieces lying across each other (a stretch drawn back
        // over another lobe): keep what is simple, largest first (mm fuzz found 11 bodies in
        // 100,000 generated characters lost whole to this).
        let (kept, left_out) = crossing::largest_simple_subset(loops, 1e-7 * spacing);
        if kept.is_empty() {
            return Err(PartProblem::Tangled(
                "it runs back along itself and could not be separated".into(),
            ));
        }
        notes.push(format!(
            "the stroke runs back along itself; {left_out} piece{} lying across the rest {} left out",
            if left_out == 1 { "" } else { "s" },
            if left_out == 1 { "was" } else { "were" }
        ));
        loops = kept;
    }
    let before = loops.len();
    let total: f64 = loops.iter().map(|l| signed_area(&l.points).abs()).sum();
    loops.retain(|l| l.len() >= 3 && signed_area(&l.points).abs() >= params.min_area);
    if loops.is_empty() {
        return Err(PartProblem::TooSmall {
            area: total,
            min: params.min_area,
        });
    }
    if loops.len() < before {
        notes.push(format!(
            "{} small lobe(s) of a self-crossing stroke were dropped",
            before - loops.len()
        ));
    }
    let outline = Outline { loops };
    if outline.area() < params.min_area {
        return Err(PartProblem::TooSmall {
            area: outline.area(),
            min: params.min_area,
        });
    }
    Ok(Cleaned { outline, notes })
}

/// Resamples the drawn stroke and its closing segment at even arc-length spacing. The stroke's
/// two end points are kept exactly and flagged `closing` with the closing segment's samples.
fn resample(pts: &[DVec2], spacing: f64) -> Loop {
    let drawn_len: f64 = pts.windows(2).map(|w| w[0].distance(w[1])).sum();
    let n_drawn = ((drawn_len / spacing).round() as usize).max(1);
    let step = drawn_len / n_drawn as f64;
    let mut points = Vec::with_capacity(n_drawn + 8);
    points.push(pts[0]);
    let (mut seg, mut seg_start) = (0usize, 0.0f64);
    for k in 1..n_drawn {
        let s = k as f64 * step;
        while seg + 1 < pts.len() - 1 && seg_start + pts[seg].distance(pts[seg + 1]) < s {
            seg_start += pts[seg].distance(pts[seg + 1]);
            seg += 1;
        }
        let len = pts[seg].distance(pts[seg + 1]);
        let t = if len > 0.0 {
            ((s - seg_start) / len).clamp(0.0, 1.0)
        } else {
            0.0
        };
        points.push(pts[seg].lerp(pts[seg + 1], t));
    }
    let last = pts[pts.len() - 1];
    points.push(last);
    let mut closing = vec![false; points.len()];
    closing[0] = true;
    *closing.last_mut().unwrap_or(&mut false) = true;
    let close_len = last.distance(pts[0]);
    let n_close = (close_len / spacing).round() as usize;
    if n_close < 1 {
        // The user closed the stroke: no closing segment. Drop a last sample that would sit on
        // top of the first.
        if points.len() > 3 && points[points.len() - 1].distance(points[0]) < 0.5 * spacing {
            points.pop();
            closing.pop();
        }
        closing.iter_mut().for_each(|c| *c = false);
    } else {
        for k in 1..n_close {
            points.push(last.lerp(pts[0], k as f64 / n_close as f64));
            closing.push(true);
        }
    }
    Loop { points, closing }
}

/// Taubin λ|μ smoothing of the drawn contour: each pass is a 1-2-1 step (λ = ½) that takes out
/// pen jitter, then a slightly larger negative step (μ = −0.53) that puts back what the first
/// took from smooth curves. Plain 1-2-1 passes shrink every curve by about h²/(4r) per pass
/// (h the spacing, r the radius): on a stroke 6 px wide that is a pixel off each round tip
/// after four passes, and the part visibly loses its width; the λ|μ pair leaves curves down
/// to a few samples' radius nearly in place (gain ≥ 0.99) and still damps sample-to-sample
/// noise to nothing. Closing-segment points stay put, so seams stay straight and exactly where
/// they were classified.
fn smooth(l: &mut Loop, passes: usize) {
    const LAMBDA: f64 = 0.5;
    const MU: f64 = -0.53;
    let n = l.len();
    if n < 5 {
        return;
    }
    let mut next = l.points.clone();
    for _ in 0..passes {
        for step in [LAMBDA, MU] {
            for i in 0..n {
                if l.closing[i] {
                    continue;
                }
                let (a, b) = (l.points[(i + n - 1) % n], l.points[(i + 1) % n]);
                let p = l.points[i];
                next[i] = p + step * (0.5 * (a + b) - p);
            }
            std::mem::swap(&mut l.points, &mut next);
            next.copy_from_slice(&l.points);
        }
    }
}
