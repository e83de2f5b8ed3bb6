//! Self-crossing strokes.
//!
//! 1. **Overshoot trimming.** The usual crossing is a stroke whose end runs past its start when
//!    the user closes a shape. If the drawn stroke crosses itself once near both of its ends, the
//!    two tails beyond that crossing are cut off and the shape is closed there.
//! 2. **Nonzero winding.** Anything else is split at its crossings into simple loops (each
//!    crossing point is dropped, so lobes of a figure eight share no vertex). A loop is kept as a
//!    boundary when the winding number just inside it is nonzero and just outside it is zero, or
//!    the other way round (a hole). Loops inside a region of the same winding sign vanish.
//!
//! 3. **Near touches.** A stroke that retraces a stretch of itself (a beak whose stroke starts
//!    along its own closing segment, a scribbled spike) encloses a zero-width sliver there; two
//!    stretches that come within a fraction of a pixel pinch the region. Neither is a crossing,
//!    and both give triangles of no area whose cotangent weights make the height-field system
//!    numerically singular. [`separate_near_touches`] cuts slivers off and splits pinches.
//!
//! spade accepts only constraint edges that meet at end points, so whatever comes out of here is
//! checked with [`loops_are_simple`].

use super::cleanup::Loop;
use crate::geometry::polygon::{
    for_each_overlapping_pair, point_in_polygon, proper_crossing, segments_touch, signed_area,
};
use glam::DVec2;

/// Most loops a stroke may be split into before it is called tangled.
const MAX_SPLITS: usize = 256;
/// An overshoot's two tails together may hold at most this share of the drawn samples.
const MAX_OVERSHOOT_SHARE: f64 = 0.3;

fn segments(points: &[DVec2]) -> Vec<(DVec2, DVec2)> {
    let n = points.len();
    (0..n).map(|i| (points[i], points[(i + 1) % n])).collect()
}

fn adjacent(i: usize, j: usize, n: usize) -> bool {
    i == j || (i + 1) % n == j || (j + 1) % n == i
}

/// Proper crossings of a closed polyline, (segment i, segment j, point) with i < j, at most
/// `limit` of them (a scribble can have millions; more than [`MAX_CROSSINGS`] is tangled).
fn crossings(points: &[DVec2], limit: usize) -> Vec<(usize, usize, DVec2)> {
    let n = points.len();
    let segs = segments(points);
    let mut out = Vec::new();
    for_each_overlapping_pair(&segs, 0.0, |i, j| {
        if !adjacent(i, j, n) {
            if let Some((_, x)) = proper_crossing(segs[i].0, segs[i].1, segs[j].0, segs[j].1) {
                out.push((i, j, x));
                return out.len() < limit;
            }
        }
        true
    });
    out
}

/// Most crossings looked at before a stroke is called tangled.
const MAX_CROSSINGS: usize = 4 * MAX_SPLITS;

/// Whether the loops are simple and pairwise disjoint, with no two non-adjacent edges closer
/// than `tol` px.
pub fn loops_are_simple(loops: &[Loop], tol: f64) -> bool {
    let mut segs = Vec::new();
    let mut owner = Vec::new();
    for (li, l) in loops.iter().enumerate() {
        let n = l.len();
        for (k, s) in segments(&l.points).into_iter().enumerate() {
            segs.push(s);
            owner.push((li, k, n));
        }
    }
    let mut ok = true;
    for_each_overlapping_pair(&segs, tol, |a, b| {
        let (la, ka, n) = owner[a];
        let (lb, kb, _) = owner[b];
        if la == lb && adjacent(ka, kb, n) {
            return true;
        }
        if segments_touch(segs[a].0, segs[a].1, segs[b].0, segs[b].1, tol) {
            ok = false;
            return false;
        }
        true
    });
    ok
}

/// Resolves self-crossings of a closed, resampled stroke into boundary loops.
pub fn resolve(ring: Loop, notes: &mut Vec<String>) -> Result<Vec<Loop>, String> {
    let found = crossings(&ring.points, MAX_CROSSINGS + 1);
    if found.is_empty() {
        return Ok(vec![ring]);
    }
    if found.len() > MAX_CROSSINGS {
        return Err(format!("more than {MAX_CROSSINGS} self-crossings"));
    }
    let ring = match trim_overshoot(&ring, &found) {
        Some(trimmed) => {
            notes.push("the stroke overshot its start; the overshoot was trimmed".into());
            if crossings(&trimmed.points, 1).is_empty() {
                return Ok(vec![trimmed]);
            }
            trimmed
        }
        None => ring,
    };
    let mut pieces = Vec::new();
    let mut budget = MAX_SPLITS;
    split(ring, &mut pieces, &mut budget);
    if budget == 0 {
        return Err(format!("more than {MAX_SPLITS} self-crossings"));
    }
    pieces.retain(|l| l.len() >= 3 && signed_area(&l.points).abs() > 0.0);
    let kept = keep_nonzero_boundaries(pieces);
    if kept.is_empty() {
        return Err("its loops cancel out (zero winding everywhere)".into());
    }
    if !loops_are_simple(&kept, 0.0) {
        // The loops touch each other (a stretch drawn twice): rather than lose the whole part,
        // keep its largest loop when that one is simple on its own.
        let largest = kept
            .iter()
            .max_by(|a, b| {
                signed_area(&a.points)
                    .abs()
                    .total_cmp(&signed_area(&b.points).abs())
            })
            .cloned();
        return match largest {
            Some(l) if kept.len() > 1 && loops_are_simple(std::slice::from_ref(&l), 0.0) => {
                notes.push(format!(
                    "the stroke retraces itself where its loops meet; its largest loop was kept \
                     and {} smaller one{} left out",
                    kept.len() - 1,
                    if kept.len() == 2 { "" } else { "s" }
                ));
                Ok(vec![l])
            }
            _ => Err("it retraces itself along a line".into()),
        };
    }
    if kept.len() > 1 {
        notes.push(format!(
            "the self-crossing stroke was split into {} loops (nonzero winding)",
            kept.len()
        ));
    }
    Ok(kept)
}

/// The loops to keep when separating pinches left some touching each other: largest first,
/// each kept when it is simple and clear of those kept before it (by `tol` px). Returns them
/// with how many were left out. Losing a small lobe is better than losing the whole part.
pub fn largest_simple_subset(loops: Vec<Loop>, tol: f64) -> (Vec<Loop>, usize) {
    let mut by_area = loops;
    by_area.sort_by(|a, b| {
        signed_area(&b.points)
            .abs()
            .total_cmp(&signed_area(&a.points).abs())
    });
    let total = by_area.len();
    let mut kept: Vec<Loop> = Vec::new();
    for l in by_area {
        kept.push(l);
        if !loops_are_simple(&kept, tol) {
            kept.pop();
        }
    }
    let left_out = total - kept.len();
    (kept, left_out)
}

/// Most slivers and pinches one stroke may have removed before it is called tangled.
const MAX_NEAR_TOUCHES: usize = 64;

/// The first pair of non-adjacent segments closer than `tol` (px), as (i, j) with i < j.
fn first_near_touch(points: &[DVec2], tol: f64) -> Option<(usize, usize)> {
    let n = points.len();
    let segs = segments(points);
    let mut found = None;
    for_each_overlapping_pair(&segs, tol, |i, j| {
        if !adjacent(i, j, n) && segments_touch(segs[i].0, segs[i].1, segs[j].0, segs[j].1, tol) {
            found = Some((i, j));
            return false;
        }
        true
    });
    found
}

/// Removes zero-width slivers from each loop and splits loops where two stretches pinch
/// together (non-adjacent edges closer than `tol` px).
///
/// For a near touch between edges i and j, the shorter of the two arcs between them is a
/// sliver when its mean width (area over half its length) is under `2·tol`: those points are
/// dropped. Otherwise the loop is split there into two loops (a pinched waist becomes two
/// lobes; a nearly closed bay becomes a hole, as even–odd containment reads it).
pub fn separate_near_touches(loops: Vec<Loop>, tol: f64) -> Result<Vec<Loop>, String> {
    let mut todo = loops;
    let mut done = Vec::new();
    let mut budget = MAX_NEAR_TOUCHES;
    while let Some(l) = todo.pop() {
        if l.len() < 3 {
            continue;
        }
        let Some((i, j)) = first_near_touch(&l.points, tol) else {
            done.push(l);
            continue;
        };
        if budget == 0 {
            return Err(format!(
                "it touches itself in more than {MAX_NEAR_TOUCHES} places"
            ));
        }
        budget -= 1;
        let n = l.len();
        // Inner arc: points i+1..=j; outer arc: j+1..n, 0..=i.
        let take = |range: &mut dyn Iterator<Item = usize>| -> Loop {
            let idx: Vec<usize> = range.collect();
            Loop {
                points: idx.iter().map(|&k| l.points[k]).collect(),
                closing: idx.iter().map(|&k| l.closing[k]).collect(),
            }
        };
        let inner = take(&mut (i + 1..=j));
        let outer = take(&mut (j + 1..n).chain(0..=i));
        let (small, large) = if inner.len() <= outer.len() {
            (inner, outer)
        } else {
            (outer, inner)
        };
        let length: f64 = small.points.windows(2).map(|w| w[0].distance(w[1])).sum();
        if signed_area(&small.points).abs() < tol * length {
            todo.push(large);
        } else {
            todo.push(small);
            todo.push(large);
        }
    }
    Ok(done)
}

/// Cuts both tails at the crossing nearest the ends of the drawn stroke, if that crossing is
/// between a segment near the start and one near the end.
fn trim_overshoot(ring: &Loop, found: &[(usize, usize, DVec2)]) -> Option<Loop> {
    let n = ring.len();
    // Drawn samples are 0..=last_drawn; with a closing segment both stroke ends are flagged
    // `closing`, so the stroke's last point is the first flagged sample after 0.
    let last_drawn = if ring.closing[0] {
        (1..n).find(|&i| ring.closing[i]).unwrap_or(n - 1)
    } else {
        n - 1
    };
    let best = found
        .iter()
        .filter(|(i, j, _)| *i < last_drawn && *j < last_drawn)
        .min_by_key(|(i, j, _)| i + (last_drawn - 1 - j))?;
    let (i, j, x) = *best;
    let tails = i + (last_drawn - 1 - j);
    if tails as f64 > MAX_OVERSHOOT_SHARE * last_drawn as f64 {
        return None;
    }
    let mut points = vec![x];
    points.extend_from_slice(&ring.points[i + 1..=j]);
    let closing = vec![false; points.len()];
    Some(Loop { points, closing })
}

/// Splits at any crossing, dropping the crossing point so the two loops share no vertex.
fn split(l: Loop, out: &mut Vec<Loop>, budget: &mut usize) {
    if *budget == 0 {
        out.push(l);
        return;
    }
    let Some(&(i, j, _)) = crossings(&l.points, 1).first() else {
        out.push(l);
        return;
    };
    *budget -= 1;
    let a = Loop {
        points: l.points[i + 1..=j].to_vec(),
        closing: l.closing[i + 1..=j].to_vec(),
    };
    let mut b_points = l.points[j + 1..].to_vec();
    b_points.extend_from_slice(&l.points[..=i]);
    let mut b_closing = l.closing[j + 1..].to_vec();
    b_closing.extend_from_slice(&l.closing[..=i]);
    split(a, out, budget);
    split(
        Loop {
            points: b_points,
            closing: b_closing,
        },
        out,
        budget,
    );
}

/// Keeps the loops across which the nonzero-winding region begins or ends.
fn keep_nonzero_boundaries(pieces: Vec<Loop>) -> Vec<Loop> {
    let orient: Vec<i32> = pieces
        .iter()
        .map(|l| signed_area(&l.points).signum() as i32)
        .collect();
    let mut kept = Vec::new();
    for (i, l) in pieces.iter().enumerate() {
        let probe = l.points[0];
        let outside: i32 = pieces
            .iter()
            .enumerate()
            .filter(|(j, o)| *j != i && point_in_polygon(probe, &o.points))
            .map(|(j, _)| orient[j])
            .sum();
        let inside = outside + orient[i];
        if (inside != 0) != (outside != 0) {
            kept.push(l.clone());
        }
    }
    kept
}
