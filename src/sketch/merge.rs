//! Merging boundaries: which stretches of a part's closing segment lie over another part, and
//! which part each stretch joins (its host). See `docs/ARCHITECTURE.md` and the modeling notes.
//!
//! Rules:
//! - a closing-segment point is on a merging boundary when it lies inside another part's region
//!   by more than `inside_margin` px;
//! - its host is the nearest part *behind* that contains it (the part was drawn on top of its
//!   host), else the nearest part *in front* that contains it (drawn behind its host);
//! - a run of consecutive points with one host is a seam; runs shorter than `min_run_len` px or
//!   with fewer than three points stay contour (a nearly closed stroke is a closed part).

use super::cleanup::Outline;
use super::Side;
use crate::geometry::band_index::BandIndex;
use crate::geometry::polygon::{for_each_overlapping_pair, segments_touch};
use glam::DVec2;
use std::collections::HashSet;

/// Classification settings (px).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MergeParams {
    pub inside_margin: f64,
    pub min_run_len: f64,
}

impl Default for MergeParams {
    fn default() -> Self {
        MergeParams {
            inside_margin: 1.0,
            min_run_len: 5.0,
        }
    }
}

/// A seam: points `start..=end` of loop `loop_index` of the child part join `host`'s surface on
/// `side` (the host surface facing the child). The child's surface on the same side continues
/// the host surface; its other surface is closed onto the host's other lip.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    pub child: usize,
    pub loop_index: usize,
    pub start: usize,
    pub end: usize,
    pub host: usize,
    pub side: Side,
    /// The child's region lies to the left of the run's direction (positive cross product of
    /// the run direction and the offset toward the region).
    pub interior_left: bool,
}

impl Run {
    pub fn points<'a>(&self, outlines: &'a [Option<Outline>]) -> &'a [DVec2] {
        match &outlines[self.child] {
            Some(o) => &o.loops[self.loop_index].points[self.start..=self.end],
            None => &[],
        }
    }
}

/// A closed part (no seam) lying on another part: it is kept as its own closed component and
/// attached to the host surface facing it by the solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LyingOn {
    pub part: usize,
    pub host: usize,
    pub side: Side,
}

/// The result of classification over the whole sketch.
#[derive(Debug, Clone, Default)]
pub struct MergePlan {
    pub runs: Vec<Run>,
    pub lying_on: Vec<LyingOn>,
    /// (part, message) for seams that had to be given up.
    pub notes: Vec<(usize, String)>,
}

fn host_of(index: &[Option<BandIndex>], p: usize, q: DVec2, margin: f64) -> Option<usize> {
    let inside = |h: usize| {
        index[h].as_ref().is_some_and(|o| {
            let (lo, hi) = o.bounds();
            q.x > lo.x
                && q.y > lo.y
                && q.x < hi.x
                && q.y < hi.y
                && o.contains(q)
                && !o.any_edge_within(q, margin)
        })
    };
    (0..p)
        .rev()
        .find(|&h| inside(h))
        .or_else(|| (p + 1..index.len()).find(|&h| inside(h)))
}

fn index_of(outlines: &[Option<Outline>]) -> Vec<Option<BandIndex>> {
    outlines
        .iter()
        .map(|o| {
            o.as_ref()
                .map(|o| BandIndex::new(o.loops.iter().map(|l| l.points.as_slice())))
        })
        .collect()
}

/// Classifies every part's closing segments, rotating loops so no seam wraps past index 0.
/// `outlines[i]` is `None` for parts that were rejected.
pub fn classify(outlines: &mut [Option<Outline>], params: &MergeParams) -> MergePlan {
    let mut plan = MergePlan::default();
    let index = index_of(outlines);
    for p in 0..outlines.len() {
        let Some(outline) = &outlines[p] else {
            continue;
        };
        let mut per_loop = Vec::new();
        for l in &outline.loops {
            let hosts: Vec<Option<usize>> = (0..l.len())
                .map(|k| {
                    if l.closing[k] {
                        host_of(&index, p, l.points[k], params.inside_margin)
                    } else {
                        None
                    }
                })
                .collect();
            per_loop.push(hosts);
        }
        let Some(outline) = outlines[p].as_mut() else {
            continue;
        };
        for (li, mut hosts) in per_loop.into_iter().enumerate() {
            let Some(free) = hosts.iter().position(|h| h.is_none()) else {
                continue; // unreachable: drawn points are never merging
            };
            outline.loops[li].rotate(free);
            hosts.rotate_left(free);
            let l = &outline.loops[li];
            let n = l.len();
            let mut k = 0;
            while k < n {
                let Some(h) = hosts[k] else {
                    k += 1;
                    continue;
                };
                let start = k;
                while k + 1 < n && hosts[k + 1] == Some(h) {
                    k += 1;
                }
                let end = k;
                k += 1;
                let len: f64 = l.points[start..=end]
                    .windows(2)
                    .map(|w| w[0].distance(w[1]))
                    .sum();
                if end - start < 2 || len < params.min_run_len {
                    continue;
                }
                let dir = l.points[start + 1] - l.points[start];
                let mid = 0.5 * (l.points[start + 1] + l.points[start]);
                // A point a hair to the left of the run's first edge (cross(dir, left) > 0).
                let left = DVec2::new(-dir.y, dir.x).normalize_or_zero() * 1e-3;
                let side = if h < p { Side::Front } else { Side::Back };
                plan.runs.push(Run {
                    child: p,
                    loop_index: li,
                    start,
                    end,
                    host: h,
                    side,
                    interior_left: outline_contains(&outline.loops, mid + left),
                });
            }
        }
    }
    drop_conflicting_runs(outlines, &mut plan);
    find_lying_on(outlines, &index, &mut plan);
    plan
}

fn outline_contains(loops: &[super::cleanup::Loop], p: DVec2) -> bool {
    loops
        .iter()
        .filter(|l| crate::geometry::polygon::point_in_polygon(p, &l.points))
        .count()
        % 2
        == 1
}

/// Two seams cut into the same host surface must not touch: spade cannot insert crossing
/// constraints, and two children sharing one lip would make the surface non-manifold. The later
/// part (nearer the viewer) gives its seam up and keeps that stretch as drawn contour.
///
/// Touching pairs are found in one sweep over every seam's edges, so hundreds of seams cost
/// little more than a few.
fn drop_conflicting_runs(outlines: &[Option<Outline>], plan: &mut MergePlan) {
    const TOUCH: f64 = 0.5;
    let runs = &plan.runs;
    let mut segs = Vec::new();
    let mut owner = Vec::new();
    for (r, run) in runs.iter().enumerate() {
        for w in run.points(outlines).windows(2) {
            segs.push((w[0], w[1]));
            owner.push(r);
        }
    }
    // conflicts[b]: earlier runs a that b conflicts with.
    let mut conflicts: Vec<HashSet<usize>> = vec![HashSet::new(); runs.len()];
    for_each_overlapping_pair(&segs, TOUCH, |i, j| {
        let (a, b) = (owner[i].min(owner[j]), owner[i].max(owner[j]));
        let (ra, rb) = (&runs[a], &runs[b]);
        if a != b
            && ra.host == rb.host
            && ra.side == rb.side
            && !conflicts[b].contains(&a)
            && segments_touch(segs[i].0, segs[i].1, segs[j].0, segs[j].1, TOUCH)
        {
            conflicts[b].insert(a);
        }
        true
    });
    // Two parts each stitched into the other: their seam ends would be joined by an edge of
    // both hosts (four triangles on one edge). Keep one of the two seams.
    let mut by_pair: std::collections::HashMap<(usize, usize), Vec<usize>> = Default::default();
    for (r, run) in runs.iter().enumerate() {
        by_pair.entry((run.child, run.host)).or_default().push(r);
    }
    for (b, rb) in runs.iter().enumerate() {
        if let Some(others) = by_pair.get(&(rb.host, rb.child)) {
            conflicts[b].extend(others.iter().copied().filter(|&a| a < b));
        }
    }
    let mut keep = vec![true; runs.len()];
    for b in 0..runs.len() {
        keep[b] = !conflicts[b].iter().any(|&a| keep[a]);
    }
    let mut i = 0;
    plan.runs.retain(|r| {
        let k = keep[i];
        i += 1;
        if !k {
            plan.notes.push((
                r.child,
                "its merging boundary conflicts with another part's seam (they cross, or each \
                 part is stitched into the other); that stretch is kept as a drawn contour"
                    .to_string(),
            ));
        }
        k
    });
}

/// Closed parts (no seam) whose region lies inside another part's region.
fn find_lying_on(outlines: &[Option<Outline>], index: &[Option<BandIndex>], plan: &mut MergePlan) {
    for p in 0..outlines.len() {
        let Some(o) = &outlines[p] else { continue };
        if plan.runs.iter().any(|r| r.child == p) {
            continue;
        }
        let pts: Vec<DVec2> = o
            .loops
            .iter()
            .flat_map(|l| l.points.iter().copied())
            .collect();
        let (plo, phi) = o.bounds();
        let need = (0.9 * pts.len() as f64).ceil() as usize;
        let covers = |h: usize| {
            index[h].as_ref().is_some_and(|oh| {
                let (lo, hi) = oh.bounds();
                if phi.x < lo.x || plo.x > hi.x || phi.y < lo.y || plo.y > hi.y {
                    return false;
                }
                let mut inside = 0;
                for (k, &q) in pts.iter().enumerate() {
                    inside += usize::from(oh.contains(q));
                    if inside + (pts.len() - k - 1) < need {
                        return false;
                    }
                }
                inside >= need
            })
        };
        let host = (0..p)
            .rev()
            .find(|&h| covers(h))
            .map(|h| (h, Side::Front))
            .or_else(|| {
                (p + 1..outlines.len())
                    .find(|&h| covers(h))
                    .map(|h| (h, Side::Back))
            });
        if let Some((host, side)) = host {
            plan.lying_on.push(LyingOn {
                part: p,
                host,
                side,
            });
        }
    }
}
