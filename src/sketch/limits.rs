//! Limits that keep the cost of modelling any sketch bounded: a drawing made in a browser tab
//! never reaches them, a hostile or corrupt file always does.
//!
//! Two kinds:
//! - **refusals** ([`check`]): what is beyond reason — more parts or points than anyone draws,
//!   coordinates further than any screen reaches. The file (or the sketch handed to
//!   [`crate::reconstruct::reconstruct`]) is refused with a message naming the first offender;
//!   nothing is allocated that grows with the offending value.
//! - **budgets** ([`density_scale`]): a sketch that is merely very large (a part of radius
//!   5,000 px) is modelled at a coarser density, chosen before any sample is placed so that
//!   the boundary samples and the model's vertices stay under [`VERTEX_BUDGET`].
//!
//! All lengths are canvas px.

use super::Sketch;
use glam::DVec2;
use std::fmt;

/// Most parts a sketch may have (characters have tens; each part costs a triangulation).
pub const MAX_PARTS: usize = 256;
/// Most points one stroke may have (a minute of pen input at 1 kHz is 60,000).
pub const MAX_POINTS_PER_PART: usize = 100_000;
/// Most stroke points in the whole sketch.
pub const MAX_POINTS: usize = 1_000_000;
/// Most pins.
pub const MAX_PINS: usize = 1_024;
/// Coordinates (stroke points, pins, motion samples, canvas size) must lie within ±this (px).
/// A 16K display is 15,360 px wide; zoomed-out drawing stays far inside.
pub const MAX_COORDINATE: f64 = 1.0e6;
/// Inflation factors are brought into this range, with a warning (the app offers about
/// 0.1–4; beyond it depths lose all meaning).
pub const INFLATION_RANGE: (f64, f64) = (1.0e-3, 1.0e3);
/// Stiffness factors are brought into this range, with a note: from a soft part (0.1) to a
/// nearly rigid one (10). Beyond it the solver's weights span more than the pose needs and
/// a stiff part only slows the others' convergence.
pub const STIFFNESS_RANGE: (f64, f64) = (0.1, 10.0);
/// Largest sketch file read (bytes): more than a million points with their pressures.
pub const MAX_FILE_BYTES: usize = 64 << 20;
/// Most vertices a model may have. The quadruped at the default density has ~6,400, a
/// canvas-filling blob at 1000 × 800 px about 22,000; a model of 40,000 is built in about
/// 0.3 s natively. Sketches that would exceed it are modelled coarser (see
/// [`density_scale`]).
pub const VERTEX_BUDGET: usize = 40_000;

/// Why a sketch is refused.
#[derive(Debug, Clone, PartialEq)]
pub enum LimitError {
    TooManyParts(usize),
    TooManyPins(usize),
    TooManyPoints {
        part: usize,
        name: String,
        n: usize,
    },
    TooManyPointsInAll(usize),
    /// A coordinate beyond [`MAX_COORDINATE`]: where, and its magnitude.
    FarAway {
        at: String,
        value: f64,
    },
}

impl fmt::Display for LimitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LimitError::TooManyParts(n) => {
                write!(f, "it has {n} parts; at most {MAX_PARTS} can be modelled")
            }
            LimitError::TooManyPins(n) => write!(f, "it has {n} pins; at most {MAX_PINS} are allowed"),
            LimitError::TooManyPoints { part, name, n } => write!(
                f,
                "part {part} (\"{name}\") has {n} points; at most {MAX_POINTS_PER_PART} are allowed per stroke"
            ),
            LimitError::TooManyPointsInAll(n) => write!(
                f,
                "its strokes have {n} points in all; at most {MAX_POINTS} are allowed"
            ),
            LimitError::FarAway { at, value } => write!(
                f,
                "{at} lies {value:.3e} px from the origin; coordinates must be within ±{MAX_COORDINATE:.0} px"
            ),
        }
    }
}

impl std::error::Error for LimitError {}

fn far(p: DVec2) -> Option<f64> {
    let m = p.x.abs().max(p.y.abs());
    (m.is_nan() || m > MAX_COORDINATE).then_some(m)
}

/// Refuses what is beyond reason (see the module docs). Cost: one pass over the points.
pub fn check(sketch: &Sketch) -> Result<(), LimitError> {
    if sketch.parts.len() > MAX_PARTS {
        return Err(LimitError::TooManyParts(sketch.parts.len()));
    }
    if sketch.pins.len() > MAX_PINS {
        return Err(LimitError::TooManyPins(sketch.pins.len()));
    }
    if let Some(v) = far(sketch.canvas) {
        return Err(LimitError::FarAway {
            at: "the canvas size".into(),
            value: v,
        });
    }
    let mut total = 0usize;
    for (i, p) in sketch.parts.iter().enumerate() {
        if p.points.len() > MAX_POINTS_PER_PART {
            return Err(LimitError::TooManyPoints {
                part: i,
                name: p.name.clone(),
                n: p.points.len(),
            });
        }
        total += p.points.len();
        if let Some((k, v)) = p
            .points
            .iter()
            .enumerate()
            .find_map(|(k, &q)| far(q).map(|v| (k, v)))
        {
            return Err(LimitError::FarAway {
                at: format!("point {k} of part {i} (\"{}\")", p.name),
                value: v,
            });
        }
    }
    if total > MAX_POINTS {
        return Err(LimitError::TooManyPointsInAll(total));
    }
    for (i, pin) in sketch.pins.iter().enumerate() {
        let samples = pin
            .motion
            .iter()
            .flat_map(|m| m.samples.iter().map(|s| DVec2::new(s[0], s[1])));
        let keyed = pin.keys.iter().map(|k| k.at());
        let all = std::iter::once(pin.at)
            .chain(pin.to)
            .chain(samples)
            .chain(keyed);
        for q in all {
            if let Some(v) = far(q) {
                return Err(LimitError::FarAway {
                    at: format!("pin {i}"),
                    value: v,
                });
            }
        }
    }
    Ok(())
}

/// What a stroke will cost before it is resampled: its length with the closing segment (px)
/// and an upper bound on the area it encloses (px²; the absolute fan area from its first
/// point covers every point of nonzero winding).
pub fn stroke_extent(points: &[DVec2]) -> (f64, f64) {
    let Some(&p0) = points.first() else {
        return (0.0, 0.0);
    };
    let mut length = 0.0;
    let mut fan = 0.0;
    for w in points.windows(2) {
        length += w[0].distance(w[1]);
        fan += crate::geometry::polygon::orient(p0, w[0], w[1]).abs();
    }
    if let Some(&last) = points.last() {
        length += last.distance(p0);
    }
    (length, 0.5 * fan)
}

/// (interior, boundary) terms of the vertex estimate of [`density_scale`].
fn vertex_estimate(total_length: f64, total_area: f64, spacing: f64, edge: f64) -> (f64, f64) {
    const GRADING: f64 = 2.0;
    const AREA_PER_VERTEX: f64 = 0.56;
    let b = GRADING * total_length / spacing.max(1e-9);
    let a = 2.0 * total_area / (AREA_PER_VERTEX * edge.max(1e-9).powi(2));
    (a, b)
}

/// Whether the rim rings of thin parts fit the vertex budget beside the estimate of
/// [`density_scale`] at these (already scaled) lengths: at most `per_sample` ring points per
/// boundary sample (all of it thin, the worst case).
pub fn rings_fit(
    total_length: f64,
    total_area: f64,
    spacing: f64,
    edge: f64,
    per_sample: f64,
) -> bool {
    let (a, b) = vertex_estimate(total_length, total_area, spacing, edge);
    let rings = per_sample * total_length / spacing.max(1e-9);
    (a + b + rings).is_finite() && a + b + rings <= VERTEX_BUDGET as f64
}

/// The factor `s ≥ 1` by which every length of the modelling parameters is to be scaled so
/// that a sketch with this total stroke length and area (px, px²) stays under
/// [`VERTEX_BUDGET`] when sampled at `spacing` px on its boundary with interior edges of
/// `edge` px. 1 for every drawing of ordinary size.
///
/// Estimate, fitted to the quadruped, generated characters and disks (within 10 %):
/// `2·L/spacing` for the boundary samples and the grading rows they seed on both sides, plus
/// `2·A / (0.56·edge²)` interior vertices on both sides (refinement leaves triangles somewhat
/// smaller than its area limit). Both terms shrink with `s` (as `1/s` and `1/s²`), so `s` is
/// the positive root of a quadratic.
pub fn density_scale(total_length: f64, total_area: f64, spacing: f64, edge: f64) -> f64 {
    let budget = VERTEX_BUDGET as f64;
    let (a, b) = vertex_estimate(total_length, total_area, spacing, edge);
    if !(a.is_finite() && b.is_finite()) {
        return f64::MAX;
    }
    if a + b <= budget {
        return 1.0;
    }
    // budget·s² − b·s − a = 0.
    let s = (b + (b * b + 4.0 * budget * a).sqrt()) / (2.0 * budget);
    s.max(1.0)
}
