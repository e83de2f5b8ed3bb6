//! Which stretches of each part's closing segment will merge into another part, shown while
//! drawing. Taken from the core's own merge plan (clean-up, then classification), so the preview
//! is exactly what the model will be built from.

use crate::sketch::cleanup::{clean_stroke, CleanupParams, Outline};
use crate::sketch::merge::{classify, MergeParams};
use crate::sketch::PartStroke;
use glam::DVec2;

/// Per part (back to front), the merging stretches of its closing segment as polylines (canvas
/// px). A part with none, or one the modeling rejects, has an empty list.
pub fn merging_stretches(parts: &[PartStroke]) -> Vec<Vec<Vec<DVec2>>> {
    let params = CleanupParams::default();
    let mut outlines: Vec<Option<Outline>> = parts
        .iter()
        .map(|p| clean_stroke(&p.points, &params).ok().map(|c| c.outline))
        .collect();
    let plan = classify(&mut outlines, &MergeParams::default());
    let mut out = vec![Vec::new(); parts.len()];
    for run in &plan.runs {
        let points = run.points(&outlines);
        if points.len() >= 2 {
            out[run.child].push(points.to_vec());
        }
    }
    out
}
