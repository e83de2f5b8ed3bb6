//! Animate mode: key poses beside recorded motion, and motion parenting.
//!
//! K sets a key for the selected pins at the loop's current time, where they are now (playback
//! pauses so the pin can be dragged there: dragging a keyed pin moves its key at that time).
//! Keys are shown on the loop bar, dragged along it and deleted there. Shift+K turns a recorded
//! motion into keys to edit, and keys back into a motion. P makes the last selected pin the
//! parent of the other selected ones: their motion rides on its motion.
//!
//! Keys and recorded motions of a parented pin are its own, relative to the parent: a position
//! seen on screen has the parents' carry (`Played::carry`) taken off before it is kept.

use super::{Editor, Mode, HINT_MS};
use crate::animation::keys::{self, Key};
use crate::animation::{Track, SAMPLE_RATE_HZ};
use glam::DVec2;
use serde::Serialize;

/// How closely keys made from a recorded motion follow it (canvas px).
const KEYS_FROM_MOTION_PX: f64 = 1.5;

/// One key on the loop bar.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KeyMark {
    /// The pin's index and the key's index among its keys (what [`Editor`]'s key inputs name).
    pub pin: usize,
    pub key: usize,
    /// Where in the loop (0..1).
    pub phase: f64,
}

impl Editor {
    /// The loop's current time (s) and clock (cycles).
    fn key_time(&self) -> (f64, f64) {
        let t = &self.motion.timeline;
        let cycle_s = t.cycle_s().unwrap_or(0.0);
        (keys::snap_s(t.phase() * cycle_s), t.cycles())
    }

    /// Where pin `i` is now, as its own position (the parents' carry taken off).
    fn own_position(&self, i: usize, world: DVec2) -> DVec2 {
        let cycles = self.motion.timeline.cycles();
        world - self.motion.played(self.doc.pins()).carry(i, cycles)
    }

    /// K: a key for each selected pin at the current time, where it is.
    pub(super) fn add_keys(&mut self) {
        if self.mode != Mode::Animate {
            return;
        }
        let indices = self.selected_indices();
        if indices.is_empty() {
            self.message(
                "Select pins first, then press K to key them where they are.".into(),
                HINT_MS,
            );
            return;
        }
        let (t, _) = self.key_time();
        let keyable: Vec<usize> = indices
            .iter()
            .copied()
            .filter(|&i| self.doc.pins()[i].motion.is_none())
            .collect();
        if keyable.is_empty() {
            self.message(
                "The selected pins have recorded motions: press Shift+K to turn them into keys."
                    .into(),
                HINT_MS,
            );
            return;
        }
        let at: Vec<(usize, DVec2)> = keyable
            .iter()
            .map(|&i| {
                let p = &self.doc.pins()[i];
                (i, self.own_position(i, p.to.unwrap_or(p.at)))
            })
            .collect();
        self.begin_edit(false);
        for (i, own) in at {
            let pin = &mut self.doc.project.sketch.pins[i];
            pin.keys.push(Key::new(t, own));
            pin.keys = keys::normalized(&pin.keys);
        }
        self.motion.set_playing(false);
        self.after_edit();
        self.message(
            format!(
                "Key set at {t:.2} s. Drag the pin to pose it; scrub the loop bar and press K for the next."
            ),
            HINT_MS,
        );
    }

    /// Shift+K: the selected pins' recorded motions become keys, and keys become motions.
    pub(super) fn keys_or_motion(&mut self) {
        if self.mode != Mode::Animate {
            return;
        }
        let indices: Vec<usize> = self
            .selected_indices()
            .into_iter()
            .filter(|&i| {
                let p = &self.doc.pins()[i];
                p.motion.is_some() || !p.keys.is_empty()
            })
            .collect();
        if indices.is_empty() {
            self.message(
                "Select a pin with a motion or keys: Shift+K turns one into the other.".into(),
                HINT_MS,
            );
            return;
        }
        let cycle_s = self.motion.timeline.cycle_s().unwrap_or(0.0);
        let mut order = self.motion.timeline.next_order();
        self.begin_edit(false);
        for i in indices {
            let pin = &mut self.doc.project.sketch.pins[i];
            if let Some(m) = pin.motion.take() {
                // At the master cycle: sample k is played at k / 60 s (its offset and speed
                // applied, as played).
                let n = ((cycle_s * SAMPLE_RATE_HZ).round() as usize).max(1);
                let samples: Vec<DVec2> =
                    (0..n).map(|k| m.at_cycles(k as f64 / n as f64)).collect();
                pin.keys = keys::from_samples(&samples, KEYS_FROM_MOTION_PX);
            } else {
                let samples = keys::to_samples(&pin.keys, cycle_s);
                pin.motion = Some(Track::new(samples, order));
                order += 1;
                pin.keys.clear();
            }
        }
        // With no recorded motion left, the loop keeps its length for the keys.
        let s = &mut self.doc.project.sketch;
        if s.pins.iter().all(|p| p.motion.is_none()) && cycle_s > 0.0 {
            s.loop_s = Some(cycle_s);
        }
        self.after_edit();
    }

    /// P: the other selected pins ride on the last selected one; with one pin selected, it
    /// leaves its parent. A pin's own motion or keys are kept as they are (added to the
    /// parent's from then on); a pin held still becomes a key where it is now, so nothing jumps.
    pub(super) fn parent_pins(&mut self) {
        if self.mode != Mode::Animate {
            return;
        }
        let indices = self.selected_indices();
        let hint =
            "Select the pins that should follow, then the pin they ride on last, and press P.";
        match indices.as_slice() {
            [] => self.message(hint.into(), HINT_MS),
            [one] => {
                let one = *one;
                if self.doc.pins()[one].parent.is_none() {
                    self.message(hint.into(), HINT_MS);
                    return;
                }
                self.begin_edit(false);
                self.doc.project.sketch.pins[one].parent = None;
                self.after_edit();
                self.message("The pin no longer rides on another.".into(), HINT_MS);
            }
            [children @ .., parent] => {
                let parent = *parent;
                // A pin cannot ride on one that (through its parents) rides on it.
                let pins = self.doc.pins();
                let rides_on = |mut a: usize, b: usize| {
                    for _ in 0..pins.len() {
                        match pins[a].parent {
                            Some(p) if p == b => return true,
                            Some(p) => a = p,
                            None => return false,
                        }
                    }
                    true
                };
                let children: Vec<usize> = children
                    .iter()
                    .copied()
                    .filter(|&c| c != parent && !rides_on(parent, c))
                    .collect();
                if children.is_empty() {
                    self.message(
                        "Those pins already carry the last one; it cannot ride on them.".into(),
                        HINT_MS,
                    );
                    return;
                }
                let worlds: Vec<DVec2> = children
                    .iter()
                    .map(|&c| {
                        let p = &pins[c];
                        p.to.unwrap_or(p.at)
                    })
                    .collect();
                self.begin_edit(false);
                for &c in &children {
                    self.doc.project.sketch.pins[c].parent = Some(parent);
                }
                for (&c, world) in children.iter().zip(worlds) {
                    if self.doc.pins()[c].motion.is_none() && self.doc.pins()[c].keys.is_empty() {
                        let own = self.own_position(c, world);
                        self.doc.project.sketch.pins[c].keys = vec![Key::new(0.0, own)];
                    }
                }
                self.after_edit();
                let n = children.len();
                self.message(
                    format!(
                        "{n} pin{} now ride{} on the last selected pin.",
                        if n == 1 { "" } else { "s" },
                        if n == 1 { "s" } else { "" }
                    ),
                    HINT_MS,
                );
            }
        }
    }

    /// Drags key `key` of pin `pin` to `phase` of the loop (from the loop bar); `end` when let
    /// go, which makes the whole drag one undo step.
    pub(super) fn move_key(&mut self, pin: usize, key: usize, phase: f64, end: bool) {
        if self.refuse_in_viewer() {
            return;
        }
        let cycle_s = self.motion.timeline.cycle_s().unwrap_or(0.0);
        let exists = self.doc.pins().get(pin).is_some_and(|p| key < p.keys.len());
        if !exists || !phase.is_finite() || cycle_s <= 0.0 {
            self.key_drag = None;
            return;
        }
        if self.key_drag.is_none() {
            self.finish_drags(true, false);
            self.key_drag = Some(self.doc.clone());
        }
        let t = keys::snap_s(phase.clamp(0.0, 1.0) * cycle_s).min(cycle_s - 1.0 / SAMPLE_RATE_HZ);
        self.doc.project.sketch.pins[pin].keys[key].t = t.max(0.0);
        if end {
            let p = &mut self.doc.project.sketch.pins[pin];
            p.keys = keys::normalized(&p.keys);
        }
        self.drag_on_bar(end);
    }

    /// A drag on the loop bar (a key, a layer key) moved on: let go (`end`), the whole drag
    /// becomes one undo step (none if nothing changed); else the motion is told to redraw.
    pub(super) fn drag_on_bar(&mut self, end: bool) {
        if end {
            if let Some(before) = self.key_drag.take() {
                if before.project.sketch != self.doc.project.sketch {
                    self.history.push(before);
                }
            }
            self.after_edit();
        } else {
            self.motion.touch();
        }
    }

    /// Deletes key `key` of pin `pin` (from the loop bar).
    pub(super) fn delete_key(&mut self, pin: usize, key: usize) {
        if self.refuse_in_viewer() || self.doc.pins().get(pin).is_none_or(|p| key >= p.keys.len()) {
            return;
        }
        self.begin_edit(false);
        self.doc.project.sketch.pins[pin].keys.remove(key);
        // A riding pin left with nothing to play is held where it is now, as `P` holds one: a
        // key there of its own position (else its played target would gain the carry again
        // every frame and drift away).
        let p = &self.doc.pins()[pin];
        if p.parent.is_some() && p.keys.is_empty() && p.motion.is_none() {
            let own = self.own_position(pin, p.to.unwrap_or(p.at));
            self.doc.project.sketch.pins[pin].keys = vec![Key::new(0.0, own)];
        }
        self.after_edit();
    }

    /// The keys of the selected pins, for the loop bar.
    pub(super) fn key_marks(&self) -> Vec<KeyMark> {
        let cycle_s = self.motion.timeline.cycle_s().unwrap_or(0.0);
        if cycle_s <= 0.0 || self.mode != Mode::Animate {
            return Vec::new();
        }
        self.selected_indices()
            .into_iter()
            .flat_map(|pin| {
                self.doc.pins()[pin]
                    .keys
                    .iter()
                    .enumerate()
                    .map(move |(key, k)| KeyMark {
                        pin,
                        key,
                        phase: k.t.rem_euclid(cycle_s) / cycle_s,
                    })
            })
            .collect()
    }

    /// A keyed pin dragged to `world` (canvas px): its key at the current time goes there.
    pub(super) fn drag_keyed(&mut self, i: usize, world: DVec2) {
        let (t, _) = self.key_time();
        let own = self.own_position(i, world);
        let pin = &mut self.doc.project.sketch.pins[i];
        pin.keys.push(Key::new(t, own));
        pin.keys = keys::normalized(&pin.keys);
        pin.to = Some(world);
        self.motion.touch();
    }
}
