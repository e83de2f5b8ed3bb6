//! Breathing in the solver: each breathing part's rest shape scaled about itself at a time.
//!
//! ARAP keeps rest *edge vectors* (up to rotation), so scaling a part's rest shape is scaling
//! the rest edge vectors of its faces — in xy (the xy half's local step and right-hand side)
//! and in depth (the depth half's differentials), so the part thickens as it widens and its
//! volume follows (see [`crate::sketch::breathing`]). Edge vectors carry no position, so
//! "about the part's centroid" needs no centroid: where the scaled part sits is decided by the
//! solve — by the seam to its host, the pins and the layering — as for any pose. An edge on a
//! seam is scaled by the weighted mean of its two sides ([`RestModel::breath_edges`]), so the
//! joint blends from the host's size to the part's.
//!
//! Units: times and beats in seconds of motion time; factors are pure numbers (1 = as built).

use super::rest::RestModel;
use crate::mesh::Model;

/// The factor on each part's rest shape (one per model part, 1 for a part that does not
/// breathe) at motion time `time_s`, with beats of `beat_s` seconds.
pub fn part_scales(model: &Model, time_s: f64, beat_s: f64) -> Vec<f64> {
    model
        .parts
        .iter()
        .map(|p| p.breathing.map_or(1.0, |b| b.scale_at(time_s, beat_s)))
        .collect()
}

/// Whether any part of the model breathes (with an amplitude above 0).
pub fn breathes(model: &Model) -> bool {
    model
        .parts
        .iter()
        .any(|p| p.breathing.is_some_and(|b| b.amplitude > 0.0))
}

/// The loop the model's breathing makes on its own (s), at beats of `beat_s`; `None` when
/// nothing breathes.
pub fn loop_s(model: &Model, beat_s: f64) -> Option<f64> {
    crate::sketch::breathing::loop_s(
        model.parts.iter().filter_map(|p| p.breathing.as_ref()),
        beat_s,
    )
}

/// Whether the rest model has any edge a breathing part scales.
pub fn rest_breathes(rest: &RestModel) -> bool {
    !rest.breath_edges.is_empty()
}
