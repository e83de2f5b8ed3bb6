//! The depth order of parts as the user changes it, and which parts lie under a point. Parts are
//! listed back to front; outlines are the strokes as drawn (canvas px), closed by their closing
//! segment.

use crate::geometry::polygon::{bounds, point_in_polygon};
use crate::sketch::PartStroke;
use glam::DVec2;

/// Indices of the parts whose drawn outline contains `p`, back to front.
pub fn parts_under(parts: &[PartStroke], p: DVec2) -> Vec<usize> {
    parts
        .iter()
        .enumerate()
        .filter(|(_, part)| part.points.len() > 2 && point_in_polygon(p, &part.points))
        .map(|(i, _)| i)
        .collect()
}

/// Whether two outlines overlap in the plane (a point of one inside the other, after a box test).
pub fn overlap(a: &[DVec2], b: &[DVec2]) -> bool {
    if a.len() < 3 || b.len() < 3 {
        return false;
    }
    let (alo, ahi) = bounds(a.iter().copied());
    let (blo, bhi) = bounds(b.iter().copied());
    if alo.x > bhi.x || blo.x > ahi.x || alo.y > bhi.y || blo.y > ahi.y {
        return false;
    }
    a.iter().any(|&q| point_in_polygon(q, b)) || b.iter().any(|&q| point_in_polygon(q, a))
}

/// How far selected layers move.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LayerStep {
    /// Past the next layer each one overlaps (reference §3.2: PgUp / PgDn).
    Nearer,
    Farther,
    /// To the very front or back, whatever overlaps (Home / End).
    Front,
    Back,
}

/// The new back-to-front order (as indices into `parts`) after moving the `selected` layers.
/// Selected layers keep their relative order; each one stops at another selected layer.
pub fn reorder(parts: &[PartStroke], selected: &[bool], step: LayerStep) -> Vec<usize> {
    let mut order: Vec<usize> = (0..parts.len()).collect();
    let (dir, limit): (isize, usize) = match step {
        LayerStep::Nearer => (1, 1),
        LayerStep::Farther => (-1, 1),
        LayerStep::Front => (1, usize::MAX),
        LayerStep::Back => (-1, usize::MAX),
    };
    let any_overlap = matches!(step, LayerStep::Front | LayerStep::Back);
    let mut picks: Vec<usize> = (0..parts.len())
        .filter(|&i| selected.get(i).copied().unwrap_or(false))
        .collect();
    if dir > 0 {
        picks.reverse();
    }
    let is_selected = |k: usize| selected.get(k).copied().unwrap_or(false);
    for start in picks {
        let Some(mut i) = order.iter().position(|&k| k == start) else {
            continue;
        };
        let mut passed = 0;
        while passed < limit {
            let j = i as isize + dir;
            if j < 0 || j as usize >= order.len() || is_selected(order[j as usize]) {
                break;
            }
            let j = j as usize;
            let counts = any_overlap || overlap(&parts[order[i]].points, &parts[order[j]].points);
            order.swap(i, j);
            i = j;
            if counts {
                passed += 1;
            }
        }
    }
    order
}

/// Length of an open polyline (px).
pub fn stroke_length(points: &[DVec2]) -> f64 {
    points.windows(2).map(|w| w[0].distance(w[1])).sum()
}
