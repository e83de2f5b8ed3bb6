//! Inflate mode: pulling the model about in the turned view. A pull grabs the surface the user
//! sees under the pointer and lasts until release (nothing is kept).

use super::input::{Button, PointerDown};
use super::{Editor, Effect};
use glam::DVec2;

#[derive(Debug, Clone)]
pub(super) struct Pull {
    pub pointer: i32,
    pub face: u32,
    pub weights: [f64; 3],
    /// The face's corners (xy px) and the grabbed point when pressed.
    pub corners: [DVec2; 3],
    pub point: DVec2,
    pub to: DVec2,
    /// Where the pointer pressed (canvas px of the screen).
    pub start: DVec2,
}

impl Editor {
    pub(super) fn pull_down(&mut self, d: &PointerDown, at: DVec2) {
        let turned = self.view.turned_from_model();
        let Some(m) = self.model.as_ref() else { return };
        let Some(hit) = m.pick_in_view(at, d.button == Button::Secondary, turned) else {
            return;
        };
        let corners = m.corners_now(hit.face);
        let point = m.current_point(&hit);
        self.pulls.push(Pull {
            pointer: d.id,
            face: hit.face,
            weights: hit.weights,
            corners,
            point,
            to: point,
            start: at,
        });
        self.send_pins();
    }

    /// The pointer's movement on the screen, turned back into the model's plane.
    pub(super) fn pull_move(&mut self, pointer: i32, at: DVec2) {
        let r = self.view.turned_from_model();
        let Some(p) = self.pulls.iter_mut().find(|p| p.pointer == pointer) else {
            return;
        };
        let d = at - p.start;
        p.to = p.point
            + DVec2::new(
                r.x_axis.x * d.x + r.x_axis.y * d.y,
                r.y_axis.x * d.x + r.y_axis.y * d.y,
            );
        self.send_pins();
        self.effects.push(Effect::Redraw);
    }
}
