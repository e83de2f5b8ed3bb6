//! Which gesture a pointer starts, moves and ends: the view's own drags (pan, turn, two-finger
//! turn) first, then the mode's (a stroke, a pin drag or rubber band, a pull).

use super::input::{Button, PointerDown, PointerKind, PointerSample};
use super::view::TURN_PER_PX;
use super::{Editor, Effect, Mode, Pan, TwoFinger};
use glam::DVec2;

impl Editor {
    fn centroid(&self) -> DVec2 {
        let n = self.touches.len().max(1) as f64;
        self.touches.values().copied().sum::<DVec2>() / n
    }

    pub(super) fn pointer_down(&mut self, d: PointerDown) {
        if !d.at.is_finite() {
            return;
        }
        if d.kind == PointerKind::Touch {
            self.touches.insert(d.id, d.at);
        }
        if self.mode == Mode::Inflate && d.kind == PointerKind::Touch && self.touches.len() == 2 {
            // Two fingers turn the view: the pull the first finger started is dropped.
            let touches = &self.touches;
            self.pulls.retain(|p| !touches.contains_key(&p.pointer));
            self.send_pins();
            self.view.stop_turning();
            self.two_finger = Some(TwoFinger {
                start: self.centroid(),
                yaw: self.view.yaw,
                pitch: self.view.pitch,
            });
            return;
        }
        let space = self.space_down && d.button == Button::Primary;
        if d.button == Button::Middle || self.rotate_tool || space {
            self.space_used |= space;
            self.view.stop_turning();
            self.pan = Some(Pan {
                pointer: d.id,
                from: d.at,
                rotate: self.mode != Mode::Draw && !d.modifiers.shift && !space,
                offset: self.view.offset,
                yaw: self.view.yaw,
                pitch: self.view.pitch,
            });
            return;
        }
        let at = self.view.canvas_from_screen(d.at);
        if self.viewer {
            // A shared animation: drags turn it; nothing is placed or drawn.
            self.view.stop_turning();
            self.pan = Some(Pan {
                pointer: d.id,
                from: d.at,
                rotate: !d.modifiers.shift,
                offset: self.view.offset,
                yaw: self.view.yaw,
                pitch: self.view.pitch,
            });
            return;
        }
        match self.mode {
            Mode::Draw => self.stroke_down(&d, at),
            Mode::Animate => self.pin_down(&d, at),
            Mode::Inflate => self.pull_down(&d, at),
        }
        self.effects.push(Effect::Redraw);
    }

    pub(super) fn pointer_move(&mut self, id: i32, samples: &[PointerSample]) {
        let samples: Vec<PointerSample> = samples
            .iter()
            .copied()
            .filter(|s| s.at.is_finite())
            .collect();
        let Some(last) = samples.last().copied() else {
            return;
        };
        if let Some(t) = self.touches.get_mut(&id) {
            *t = last.at;
        }
        if let Some(tf) = &self.two_finger {
            if self.touches.contains_key(&id) {
                let (start, yaw, pitch) = (tf.start, tf.yaw, tf.pitch);
                let d = self.centroid() - start;
                self.view.yaw = yaw + d.x * TURN_PER_PX;
                self.view.pitch = pitch - d.y * TURN_PER_PX;
                self.effects.push(Effect::Redraw);
                return;
            }
        }
        if let Some(p) = self.pan.as_ref().filter(|p| p.pointer == id) {
            let d = last.at - p.from;
            if p.rotate {
                self.view.yaw = p.yaw + d.x * TURN_PER_PX;
                self.view.pitch = p.pitch - d.y * TURN_PER_PX;
            } else {
                self.view.offset = p.offset + d;
            }
            self.effects.push(Effect::Redraw);
            return;
        }
        if self.stroke.as_ref().is_some_and(|s| s.pointer == id) {
            self.stroke_move(&samples);
            return;
        }
        let at = self.view.canvas_from_screen(last.at);
        if let Some(b) = self.band.as_mut().filter(|b| b.pointer == id) {
            b.to = at;
            self.effects.push(Effect::Redraw);
            return;
        }
        if self.drags.iter().any(|d| d.pointer == id) {
            self.pin_move(id, at);
            return;
        }
        if self.pulls.iter().any(|p| p.pointer == id) {
            self.pull_move(id, at);
        }
    }

    pub(super) fn pointer_end(&mut self, id: i32, cancelled: bool) {
        self.touches.remove(&id);
        if self.two_finger.is_some() {
            if self.touches.len() < 2 {
                self.two_finger = None;
            }
            return;
        }
        if self.pan.as_ref().is_some_and(|p| p.pointer == id) {
            self.pan = None;
            return;
        }
        if self.stroke.as_ref().is_some_and(|s| s.pointer == id) {
            let s = self.stroke.take();
            if let (Some(s), false) = (s, cancelled) {
                self.finish_stroke(s);
            }
            self.effects.push(Effect::Redraw);
            return;
        }
        if self.band.as_ref().is_some_and(|b| b.pointer == id) {
            self.band_end();
            return;
        }
        if let Some(k) = self.drags.iter().position(|d| d.pointer == id) {
            let d = self.drags.remove(k);
            // A cancelled pointer (the system took it: a palm, a gesture) drops the drag; a
            // release keeps it.
            if cancelled && d.recording {
                self.message("The recording was interrupted and discarded.".into(), 4000);
            }
            self.finish_drag(d, !cancelled);
            self.after_edit();
            return;
        }
        if let Some(k) = self.pulls.iter().position(|p| p.pointer == id) {
            self.pulls.remove(k);
            self.send_pins();
            self.effects.push(Effect::Redraw);
        }
    }
}
