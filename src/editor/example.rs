//! The character a newcomer sees on first load: a body, a head and four legs, two drawn behind
//! (canvas px on the 1000 × 800 drawing area).

use crate::sketch::format::DEFAULT_CANVAS;
use crate::sketch::{PartStroke, Sketch};
use glam::DVec2;
use std::f64::consts::{PI, TAU};

/// `p` rounded to 1/10 px (what a drawn point keeps).
pub(super) fn round1(p: DVec2) -> DVec2 {
    (p * 10.0).round() / 10.0
}

/// `n` points round an ellipse of radii `r` about `c` (canvas px).
pub(super) fn ellipse(c: DVec2, r: DVec2, n: usize) -> Vec<DVec2> {
    (0..n)
        .map(|i| {
            let a = i as f64 / n as f64 * TAU;
            round1(c + DVec2::new(r.x * a.cos(), r.y * a.sin()))
        })
        .collect()
}

/// An open U hanging from (x, top), `w` wide and `len` long: its closing segment lies across
/// the top, over the body.
fn leg(x: f64, top: f64, w: f64, len: f64) -> Vec<DVec2> {
    let mut pts = Vec::new();
    let mut y = top;
    while y <= top + len {
        pts.push(DVec2::new(x, y));
        y += 4.0;
    }
    for i in 1..10 {
        let a = PI - PI * i as f64 / 10.0;
        pts.push(DVec2::new(
            x + w / 2.0 + w / 2.0 * a.cos(),
            top + len + w / 2.0 * a.sin(),
        ));
    }
    let mut y = top + len;
    while y >= top {
        pts.push(DVec2::new(x + w, y));
        y -= 4.0;
    }
    pts
}

/// An open stroke round a circle leaving a gap of ±`gap_deg` facing the body, so the head is
/// stitched to it along the gap.
fn arc(c: DVec2, r: f64, gap_deg: f64, n: usize) -> Vec<DVec2> {
    let a0 = gap_deg.to_radians();
    let a1 = TAU - a0;
    (0..=n)
        .map(|i| {
            let a = a0 + (a1 - a0) * i as f64 / n as f64;
            round1(c + DVec2::new(r * a.cos(), r * a.sin()))
        })
        .collect()
}

pub fn example_sketch() -> Sketch {
    Sketch {
        canvas: DEFAULT_CANVAS,
        parts: vec![
            PartStroke::new("farBackLeg", leg(545.0, 395.0, 40.0, 150.0)),
            PartStroke::new("farFrontLeg", leg(375.0, 395.0, 40.0, 150.0)),
            PartStroke::new(
                "body",
                ellipse(DVec2::new(500.0, 350.0), DVec2::new(190.0, 95.0), 90),
            ),
            PartStroke::new("backLeg", leg(585.0, 400.0, 40.0, 160.0)),
            PartStroke::new("frontLeg", leg(410.0, 400.0, 40.0, 160.0)),
            PartStroke::new("head", arc(DVec2::new(340.0, 285.0), 62.0, 25.0, 80)),
        ],
        pins: Vec::new(),
        loop_s: None,
        layer_keys: Vec::new(),
    }
}
