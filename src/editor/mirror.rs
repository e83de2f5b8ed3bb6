//! The mirrored duplicate (`Shift+D`): the selected parts copied, flipped about the selection's
//! vertical axis and set beside it, so one drawn arm, ear or leg gives its mirror twin without
//! being drawn again.
//!
//! Space: canvas px (x right, y down). The flip is x → 2·cx − x about the centre `cx` of the
//! selection's bounding box; the copy is then moved sideways by the box's width and a gap, to
//! the right when that stays on the drawing area and to the left otherwise, so it never lands
//! on the original.

use super::{Editor, Mode, HINT_MS};
use crate::sketch::PartStroke;
use glam::DVec2;

/// The gap between the selection and its mirrored copy (canvas px).
pub const MIRROR_GAP_PX: f64 = 24.0;

/// `part` reflected about the vertical line x = `axis_x` and moved by `shift_x` (canvas px).
///
/// A reflection turns a stroke's winding round (anticlockwise becomes clockwise), so the points
/// are reversed after the flip: the copy winds the way the original did, which the modeling
/// expects of every part (outlines, stitching and face orientation all follow the stroke's
/// order). Pen pressures are carried point for point, reversed with them.
pub fn mirrored(part: &PartStroke, axis_x: f64, shift_x: f64) -> PartStroke {
    let points = part
        .points
        .iter()
        .rev()
        .map(|p| DVec2::new(2.0 * axis_x - p.x + shift_x, p.y))
        .collect();
    let pressures = part
        .pressures
        .as_ref()
        .map(|v| v.iter().rev().copied().collect());
    PartStroke {
        points,
        pressures,
        ..part.clone()
    }
}

/// The horizontal extent (min x, max x) of the parts' points, canvas px; `None` when they have
/// no finite point.
pub fn x_extent<'a>(parts: impl IntoIterator<Item = &'a PartStroke>) -> Option<(f64, f64)> {
    let (lo, hi) = parts
        .into_iter()
        .flat_map(|p| &p.points)
        .filter(|p| p.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.x), hi.max(p.x))
        });
    (lo <= hi).then_some((lo, hi))
}

/// How far the mirrored copy of a selection spanning `lo..hi` moves (canvas px): right by its
/// width and the gap when it still ends on a drawing area `canvas_w` wide, else left when it
/// fits there, else right (points may lie off the drawing area; the view can pan to them).
pub fn beside_shift(lo: f64, hi: f64, canvas_w: f64) -> f64 {
    let step = (hi - lo) + MIRROR_GAP_PX;
    if hi + step > canvas_w && lo - step >= 0.0 {
        -step
    } else {
        step
    }
}

impl Editor {
    /// `Shift+D`: mirrored copies of the selected parts beside them, in front of everything (in
    /// the originals' depth order among themselves) and selected. One undo step.
    pub(super) fn mirror_selected(&mut self) {
        if self.mode != Mode::Draw {
            self.message(
                "Mirrored copies are made in Draw mode (1): select parts and press Shift+D.".into(),
                HINT_MS,
            );
            return;
        }
        let idx = self.selected_parts();
        if idx.is_empty() {
            self.message(
                "Select the parts to mirror first (a tap; Shift+tap for more).".into(),
                HINT_MS,
            );
            return;
        }
        let parts = self.doc.parts();
        let Some((lo, hi)) = x_extent(idx.iter().filter_map(|&i| parts.get(i))) else {
            return;
        };
        let axis = 0.5 * (lo + hi);
        let shift = beside_shift(lo, hi, self.doc.project.sketch.canvas.x);
        let copies: Vec<PartStroke> = idx
            .iter()
            .filter_map(|&i| parts.get(i))
            .map(|p| mirrored(p, axis, shift))
            .collect();
        self.begin_edit(false);
        self.selected_parts.clear();
        for mut c in copies {
            c.name = self.doc.unique_part_name(&c.name);
            let id = self.new_id();
            let at = self.doc.parts().len();
            self.doc.insert_part(at, c, id);
            self.selected_parts.push(id);
        }
        self.after_edit();
    }
}
