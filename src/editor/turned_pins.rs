//! Pins in a turned view (Animate with the view turned by V or the middle button): where a pin
//! is shown, what a press picks and how a drag moves the pin's target, so that posing works as
//! the user sees the model — the way to pull a part out of the image plane with full 3D
//! rotations and watch it turn.
//!
//! Targets stay 2D (canvas px, what the solver holds and motions record). A pin is shown where
//! its surface point is in the turned view: its target's xy at the depth of the surface under
//! it. A drag moves the target along the pin's depth plane (z constant in model space) so the
//! point under the pointer stays under it: the pointer's ray meets that plane. Seen edge-on (a
//! turn near 90°) the plane gives no sensible point, and the drag falls back to the screen
//! motion turned back into the model's plane, as Inflate's pulls.
//!
//! Spaces: "view px" are canvas px of the screen (`View::canvas_from_screen`), which for the
//! turned view are the turned space's x and y (`View::clip_from_turned` maps them as the canvas).

use super::{Editor, Mode};
use crate::sketch::PinSpec;
use glam::{DMat4, DVec2};

/// A turn smaller than this (radians, yaw and pitch) is the front view.
const FRONT: f64 = 1e-6;
/// Below this determinant of the plane's projection the pin plane is seen nearly edge-on.
const EDGE_ON: f64 = 0.2;

impl Editor {
    /// The model's turn when pins are handled in a turned view (Animate, view turned).
    pub(super) fn pins_turn(&self) -> Option<DMat4> {
        let v = &self.view;
        (self.mode == Mode::Animate && (v.yaw.abs() > FRONT || v.pitch.abs() > FRONT))
            .then(|| v.turned_from_model())
    }

    /// The depth of the surface a pin holds (model px), on the current pose; the model's middle
    /// depth when it cannot be found (no model yet, or its part gone).
    pub(super) fn pin_depth(&self, p: &PinSpec) -> f64 {
        let Some(m) = self.model.as_ref() else {
            return 0.0;
        };
        m.depth_at_rest_point(p.at, p.side, p.part.as_deref())
            .unwrap_or_else(|| m.z.iter().sum::<f64>() / m.z.len().max(1) as f64)
    }

    /// Where a canvas point at `depth` is shown (view px) under `turn`, or itself unturned.
    pub(super) fn shown_at(turn: Option<&DMat4>, p: DVec2, depth: f64) -> DVec2 {
        match turn {
            Some(t) => t.transform_point3(p.extend(depth)).truncate(),
            None => p,
        }
    }

    /// Where pin `p` is shown (view px).
    pub(super) fn pin_shown(&self, p: &PinSpec) -> DVec2 {
        let to = p.to.unwrap_or(p.at);
        match self.pins_turn() {
            Some(t) => Self::shown_at(Some(&t), to, self.pin_depth(p)),
            None => to,
        }
    }

    /// Where every pin is shown now (view px, in document order): the tests press them there.
    pub fn pins_shown(&self) -> Vec<DVec2> {
        self.doc.pins().iter().map(|p| self.pin_shown(p)).collect()
    }

    /// A pointer movement (view px) as the movement of a pin's target (canvas px): in the front
    /// view itself, turned the pointer's ray onto the pin's depth plane.
    pub(super) fn target_delta(&self, d: DVec2) -> DVec2 {
        let Some(t) = self.pins_turn() else {
            return d;
        };
        // The plane's xy → view xy block of the turn: view = M · target (z fixed).
        let (a, b, c, e) = (t.x_axis.x, t.y_axis.x, t.x_axis.y, t.y_axis.y);
        let det = a * e - b * c;
        if det.abs() < EDGE_ON {
            return DVec2::new(a * d.x + c * d.y, b * d.x + e * d.y);
        }
        DVec2::new(e * d.x - b * d.y, a * d.y - c * d.x) / det
    }
}
