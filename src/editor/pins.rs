//! Animate mode: placing, selecting and dragging pins (several at once with several fingers),
//! the rubber band, recording takes, and the edits of recorded motions. Also what the xy solver
//! is sent: the pins as pressed (it binds them on the settled model) and the pulls.

use super::document::Document;
use super::input::{Button, PointerDown};
use super::motion::Motion;
use super::overlay::{self, Overlay};
use super::{Editor, Effect, Id, Mode, HINT_MS};
use crate::sketch::{PinSpec, Side};
use crate::solver::pin_set::{PinRequest, PinsMessage, PullRequest};
use glam::DVec2;
use std::collections::HashMap;

/// A pin this close to the pointer (screen px) is picked rather than a new one made.
const PIN_PICK_PX: f64 = 20.0;

#[derive(Debug, Clone)]
pub(super) struct Drag {
    pub pointer: i32,
    pub pin: Id,
    /// Where the pointer pressed (canvas px).
    pub start: DVec2,
    /// Every pin's target when the drag began.
    pub from: HashMap<Id, DVec2>,
    /// Armed: the first move starts a take.
    pub record: bool,
    pub recording: bool,
    /// The document before the drag, for its one undo step.
    pub before: Document,
}

#[derive(Debug, Clone)]
pub(super) struct Band {
    pub pointer: i32,
    pub from: DVec2,
    pub to: DVec2,
    pub add: bool,
}

impl Editor {
    fn pin_near(&self, at: DVec2) -> Option<Id> {
        let r = self.view.canvas_px(PIN_PICK_PX);
        self.doc
            .pins()
            .iter()
            .zip(&self.doc.pin_ids)
            .map(|(p, &id)| (self.pin_shown(p).distance(at), id))
            .filter(|(d, _)| *d < r)
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, id)| id)
    }

    pub(super) fn pin_down(&mut self, d: &PointerDown, at: DVec2) {
        let existing = self.pin_near(at);
        let id = match existing {
            Some(id) => id,
            None => {
                let back = self.back_pins || d.modifiers.alt || d.button == Button::Secondary;
                // In a turned view the surface seen under the pointer, held where it is now.
                let turn = self.pins_turn();
                let hit = self.model.as_ref().and_then(|m| {
                    let h = match turn {
                        Some(t) => m.pick_in_view(at, back, t)?,
                        None => m.pick(at, back)?,
                    };
                    // Turned, the surface seen may be a back one (near the outline).
                    let (to, side) = match turn {
                        Some(_) => (m.current_point(&h), m.side_of_face(h.face)),
                        None => (at, None),
                    };
                    Some((
                        m.rest_point(&h),
                        m.part_of_face(h.face).map(str::to_string),
                        to,
                        side,
                    ))
                });
                let Some((rest, part, to, seen_side)) = hit else {
                    // Off the model: a rubber band selects the pins inside it (Shift adds).
                    if !d.modifiers.shift {
                        self.selected_pins.clear();
                    }
                    self.band = Some(Band {
                        pointer: d.id,
                        from: at,
                        to: at,
                        add: d.modifiers.shift,
                    });
                    return;
                };
                // A finger placing a pin while others drag: their drags go on.
                self.begin_edit(true);
                let id = self.new_id();
                let pin = PinSpec {
                    name: Some(self.doc.unique_pin_name()),
                    to: Some(to),
                    side: seen_side.unwrap_or(if back { Side::Back } else { Side::Front }),
                    part,
                    ..PinSpec::at(rest)
                };
                self.doc.push_pin(pin, id);
                self.after_edit();
                id
            }
        };
        if existing.is_some() && d.modifiers.shift && self.selected_pins.contains(&id) {
            // Shift-click on a selected pin deselects it.
            self.selected_pins.retain(|&x| x != id);
            return;
        }
        if !d.modifiers.shift && !self.selected_pins.contains(&id) {
            self.selected_pins.clear();
        }
        if !self.selected_pins.contains(&id) {
            self.selected_pins.push(id);
        }
        let from = self
            .doc
            .pins()
            .iter()
            .zip(&self.doc.pin_ids)
            .map(|(p, &pid)| (pid, p.to.unwrap_or(p.at)))
            .collect();
        // Keys are set at one time of the loop: a keyed pin is posed with the loop paused.
        let keyed = self
            .selected_pins
            .iter()
            .filter_map(|&id| self.doc.pin(id))
            .any(|p| p.motion.is_none() && !p.keys.is_empty());
        if keyed && !self.motion.armed && self.motion.is_playing() {
            self.motion.set_playing(false);
            self.effects.push(Effect::Toolbar);
        }
        self.drags.push(Drag {
            pointer: d.id,
            pin: id,
            start: at,
            from,
            record: self.motion.armed && self.drags.is_empty(),
            recording: false,
            before: self.doc.clone(),
        });
        self.send_pins();
    }

    pub(super) fn pin_move(&mut self, pointer: i32, at: DVec2) {
        let many = self.drags.len() > 1;
        let Some(k) = self.drags.iter().position(|d| d.pointer == pointer) else {
            return;
        };
        let delta = self.target_delta(at - self.drags[k].start);
        let moving: Vec<Id> = if many {
            vec![self.drags[k].pin]
        } else {
            self.selected_pins.clone()
        };
        let moving: Vec<(Id, usize)> = moving
            .into_iter()
            .filter_map(|id| self.doc.pin_index(id).map(|i| (id, i)))
            .collect();
        if self.drags[k].record && !self.drags[k].recording && delta.length() > 0.0 {
            // Armed (E): the first move starts recording the pins being dragged.
            let indices: Vec<usize> = moving.iter().map(|&(_, i)| i).collect();
            let beat = self.free_beat_offset_s();
            let mode = self.doc.project.settings.record_mode;
            match self
                .motion
                .begin(&indices, self.doc.pins(), mode, beat, self.now_ms)
            {
                Ok(()) => self.drags[k].recording = true,
                Err(e) => {
                    self.drags[k].record = false;
                    self.fail(format!("Could not record: {e}."));
                }
            }
            self.effects.push(Effect::Toolbar);
        }
        let recording = self.drags[k].recording;
        for (id, i) in moving {
            let p = &self.doc.pins()[i];
            let (animated, keyed) = (p.motion.is_some(), !p.keys.is_empty());
            if animated && !recording {
                // An animated pin dragged without recording takes its whole trajectory along.
                self.motion.shift.insert(i, delta);
            } else if keyed && !recording {
                // A keyed pin dragged: its key at this time of the loop follows.
                if let Some(from) = self.drags[k].from.get(&id).copied() {
                    self.drag_keyed(i, from + delta);
                }
            } else if let Some(from) = self.drags[k].from.get(&id).copied() {
                self.doc.project.sketch.pins[i].to = Some(from + delta);
            }
        }
        self.send_pins();
        self.effects.push(Effect::Redraw);
    }

    /// Ends one pin drag. Kept: a take is stored, a whole-trajectory drag baked in, and the
    /// drag becomes one undo step (none if the press changed nothing). Not kept: the take is
    /// dropped, the pins go back to where the drag started, and there is nothing to undo.
    pub(super) fn finish_drag(&mut self, d: Drag, keep: bool) {
        if keep {
            if d.recording {
                if let Err(e) = self.motion.end(&mut self.doc.project.sketch.pins) {
                    self.message(format!("Nothing recorded: {e}."), 4000);
                }
            } else if !self.motion.shift.is_empty() {
                self.motion.commit_shift(&mut self.doc.project.sketch.pins);
            }
            if self.doc.project.sketch != d.before.project.sketch {
                self.history.push(d.before);
            }
            self.motion.load_keys(self.doc.pins());
        } else {
            if d.recording {
                self.motion.cancel();
            }
            self.motion.shift.clear();
            for (id, to) in &d.from {
                if let Some(p) = self.doc.pin_mut(*id) {
                    p.to = Some(*to);
                }
            }
        }
        self.effects.push(Effect::Toolbar);
    }

    /// Ends every drag in progress — for anything that changes the document or the mode
    /// mid-drag, so a drag never goes on moving pins an edit may have renumbered.
    pub(super) fn finish_drags(&mut self, keep: bool, only_takes: bool) {
        let drags = std::mem::take(&mut self.drags);
        for d in drags {
            if only_takes && !d.recording {
                self.drags.push(d);
            } else {
                self.finish_drag(d, keep);
            }
        }
    }

    pub(super) fn band_end(&mut self) {
        let Some(b) = self.band.take() else { return };
        let (lo, hi) = (b.from.min(b.to), b.from.max(b.to));
        if !b.add {
            self.selected_pins.clear();
        }
        for (p, &id) in self.doc.pins().iter().zip(&self.doc.pin_ids) {
            let t = self.pin_shown(p);
            let inside = t.x >= lo.x && t.x <= hi.x && t.y >= lo.y && t.y <= hi.y;
            if inside && !self.selected_pins.contains(&id) {
                self.selected_pins.push(id);
            }
        }
        self.effects.push(Effect::Redraw);
    }

    /// The selected pins' indices, in selection order.
    pub(super) fn selected_indices(&self) -> Vec<usize> {
        self.selected_pins
            .iter()
            .filter_map(|&id| self.doc.pin_index(id))
            .collect()
    }

    pub(super) fn delete_pins(&mut self) {
        if self.selected_pins.is_empty() {
            self.message(
                "Select pins to delete them (click a pin; Shift adds).".into(),
                HINT_MS,
            );
            return;
        }
        let ids = self.selected_pins.clone();
        let indices = self.selected_indices();
        let animated = indices.iter().any(|&i| {
            let p = &self.doc.pins()[i];
            p.motion.is_some() || !p.keys.is_empty()
        });
        self.begin_edit(false);
        if animated {
            // As the reference: selected pins with motion lose the motion (and keys) first; the
            // pins stay.
            self.motion.timeline.remove(&indices);
            self.motion.store(&mut self.doc.project.sketch.pins);
            for &i in &indices {
                let p = &mut self.doc.project.sketch.pins[i];
                p.keys.clear();
                p.parent = None;
            }
        } else {
            self.doc.remove_pins(&ids);
            self.selected_pins.clear();
        }
        self.after_edit();
        self.send_pins();
    }

    /// An undoable edit of the selected pins' motions; a hint if none has one.
    pub(super) fn motion_edit(&mut self, f: impl FnOnce(&mut Motion, &[usize], &[PinSpec])) {
        if self.mode != Mode::Animate {
            return;
        }
        let indices: Vec<usize> = self
            .selected_indices()
            .into_iter()
            .filter(|&i| self.doc.pins()[i].motion.is_some())
            .collect();
        if indices.is_empty() {
            self.message("Select a pin with a recorded motion first.".into(), HINT_MS);
            return;
        }
        self.begin_edit(false);
        f(&mut self.motion, &indices, self.doc.pins());
        self.motion.store(&mut self.doc.project.sketch.pins);
        self.after_edit();
    }

    pub(super) fn copy_motion(&mut self) {
        if self.mode != Mode::Animate {
            return;
        }
        let Some(i) = self
            .selected_pins
            .last()
            .and_then(|&id| self.doc.pin_index(id))
        else {
            return;
        };
        match self.doc.pins()[i].motion.clone() {
            Some(t) => {
                self.motion.clipboard = Some(t);
                self.message(
                    "Motion copied: select pins and press Ctrl+V to give them the same motion."
                        .into(),
                    HINT_MS,
                );
            }
            None => self.message("The selected pin has no motion to copy.".into(), HINT_MS),
        }
    }

    pub(super) fn paste_motion(&mut self) {
        if self.mode != Mode::Animate || self.selected_pins.is_empty() {
            return;
        }
        let Some(track) = self.motion.clipboard.clone() else {
            self.message("Copy a pin's motion first (Ctrl+C).".into(), HINT_MS);
            return;
        };
        let indices = self.selected_indices();
        self.begin_edit(false);
        let at: Vec<DVec2> = indices
            .iter()
            .map(|&i| {
                let p = &self.doc.pins()[i];
                p.to.unwrap_or(p.at)
            })
            .collect();
        self.motion.timeline.paste(&indices, &at, &track);
        self.motion.store(&mut self.doc.project.sketch.pins);
        self.after_edit();
    }

    /// Sends the xy solver what it should hold now (nothing if that has not changed): the
    /// document's pins in animate mode, the pulls in inflate mode.
    pub(super) fn send_pins(&mut self) {
        let mut msg = PinsMessage::default();
        if self.mode == Mode::Animate {
            msg.pins = self
                .doc
                .pins()
                .iter()
                .zip(&self.doc.pin_ids)
                .map(|(p, &id)| {
                    let to = p.to.unwrap_or(p.at);
                    PinRequest {
                        id,
                        at: p.at.to_array(),
                        to: to.to_array(),
                        side: p.side,
                        part: p.part.clone(),
                    }
                })
                .collect();
        }
        if self.mode == Mode::Inflate {
            msg.pulls = self
                .pulls
                .iter()
                .map(|p| PullRequest {
                    id: p.pointer as u64,
                    face: p.face,
                    weights: p.weights,
                    corners: p.corners.map(|c| c.to_array()),
                    to: p.to.to_array(),
                })
                .collect();
        }
        let json = serde_json::to_string(&msg).unwrap_or_default();
        if json == self.pins_sent {
            return;
        }
        self.pins_sent = json.clone();
        self.effects.push(Effect::Pins {
            generation: self.generation,
            pins: json,
        });
    }

    pub(super) fn pins_overlay(&mut self, o: &mut Overlay) {
        if self.doc.project.settings.show_pins {
            // Trajectories under the pins: 3 px when selected, the master's green, a dot at the
            // first sample; the segment at a recording's write head is left out.
            let master = self.motion.timeline.master();
            let min_step = self.view.canvas_px(1.5);
            // In a turned view pins and trajectories are shown on the turned model, at the depth
            // of the surface each pin holds.
            let turn = self.pins_turn();
            let depths: Vec<f64> = match turn {
                Some(_) => self.doc.pins().iter().map(|p| self.pin_depth(p)).collect(),
                None => vec![0.0; self.doc.pins().len()],
            };
            let played = self.motion.played(self.doc.pins());
            for (i, id) in self.doc.pin_ids.iter().enumerate() {
                if !played.is_animated(i) && !self.motion.recorded.contains(&i) {
                    continue;
                }
                let Some((mut points, gap)) = self.motion.trajectory(i, self.doc.pins()) else {
                    continue;
                };
                if turn.is_some() {
                    for q in &mut points {
                        *q = Self::shown_at(turn.as_ref(), *q, depths[i]);
                    }
                }
                if points.len() < 2 {
                    continue;
                }
                let color = if master == Some(i) {
                    overlay::MASTER
                } else {
                    overlay::TRAJECTORY
                };
                let width = if self.selected_pins.contains(id) {
                    3.0
                } else {
                    1.2
                };
                o.trajectory(&points, gap, min_step, width, color);
                o.disc(points[0], 3.5, overlay::PIN_RING);
            }
            for ((p, id), &depth) in self.doc.pins().iter().zip(&self.doc.pin_ids).zip(&depths) {
                let at = Self::shown_at(turn.as_ref(), p.to.unwrap_or(p.at), depth);
                let selected = self.selected_pins.contains(id);
                o.disc(at, if selected { 9.0 } else { 8.0 }, overlay::PIN_RING);
                let fill = if p.side == Side::Back {
                    overlay::PIN_BACK
                } else {
                    overlay::PIN_FRONT
                };
                o.disc(at, 6.0, fill);
            }
        }
        if let Some(b) = &self.band {
            o.rect(b.from, b.to, 0.75, overlay::BAND);
        }
    }
}
