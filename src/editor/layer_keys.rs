//! Animate mode: layer keys, a depth order that follows the motion.
//!
//! With a pin on a part selected, Shift+PgUp at a time of the loop where the part overlaps one
//! drawn in front of it keys "this part passes in front of that one" from now for a quarter of
//! the loop; Shift+PgDn keys it passing behind one it is in front of; the toolbar's Swap depth
//! does whichever there is to do (in front first). The spans sit on the loop bar: drag an end to
//! move it, the middle to move the whole span, double-click (or Delete) to delete it.
//!
//! While Animate plays (or is scrubbed), the order at the master clock's time goes to worker z
//! with each change (see [`crate::animation::layer_keys`] for the blend).

use super::{Editor, Effect, Mode, HINT_MS};
use crate::animation::keys::snap_s;
use crate::animation::layer_keys::{self, LayerKey, MAX_LAYER_KEYS};
use crate::animation::SAMPLE_RATE_HZ;
use crate::solver::layer_order::LayerOrder;
use serde::Serialize;

/// Share of the loop a new layer key spans.
const NEW_KEY_SHARE: f64 = 0.25;

/// One layer key on the loop bar.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LayerMark {
    /// The key's index in the sketch's `layer_keys` (what the editor's inputs name).
    pub index: usize,
    /// Where in the loop it starts and ends (0..1; `to < from` wraps round the seam).
    pub from: f64,
    pub to: f64,
    pub front: String,
    pub behind: String,
}

/// Which way a new layer key turns the selected part.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pass {
    InFront,
    Behind,
    /// In front if a part in front of it overlaps it, else behind.
    Either,
}

impl Editor {
    /// The loop's length (s) when Animate has one.
    fn layer_cycle_s(&self) -> Option<f64> {
        self.motion.timeline.cycle_s().filter(|&c| c > 0.0)
    }

    /// The depth order of the shown model now: drawn order outside Animate or without keys.
    pub(super) fn layer_order_now(&self) -> LayerOrder {
        let keys = &self.doc.project.sketch.layer_keys;
        let (Some(model), Some(cycle_s)) = (self.model.as_ref(), self.layer_cycle_s()) else {
            return LayerOrder::drawn();
        };
        if self.mode != Mode::Animate || keys.is_empty() {
            return LayerOrder::drawn();
        }
        let t = self.motion.clock_ms(self.now_ms) / 1000.0;
        layer_keys::order_at(keys, t, cycle_s, |name| {
            model
                .part_names
                .iter()
                .position(|n| n == name)
                .map(|i| i as u32)
        })
    }

    /// Sends the depth order to worker z when it changed (or the model did).
    pub(super) fn sync_layers(&mut self) {
        let Some(generation) = self.model.as_ref().map(|m| m.generation) else {
            return;
        };
        let pairs = self.layer_order_now().to_flat();
        let sent = &self.layers_sent;
        // A new model starts in drawn order: nothing to say until a key turns a pair.
        let unchanged = sent.1 == pairs && (sent.0 == generation || pairs.is_empty());
        if unchanged {
            self.layers_sent.0 = generation;
            return;
        }
        self.layers_sent = (generation, pairs.clone());
        self.effects.push(Effect::LayerOrder { generation, pairs });
    }

    /// Shift+PgUp / Shift+PgDn / Swap depth: a layer key for the selected pin's part from now.
    pub(super) fn add_layer_key(&mut self, pass: Pass) {
        if self.mode != Mode::Animate || self.refuse_in_viewer() {
            return;
        }
        let Some(cycle_s) = self.layer_cycle_s() else {
            self.message(
                "Record a motion first: a layer key holds for a span of the loop.".into(),
                HINT_MS,
            );
            return;
        };
        let Some(model) = self.model.as_ref() else {
            return;
        };
        // The part a pin names, else (a pin from a file) the part it is bound to.
        let mut names: Vec<String> = self
            .selected_indices()
            .into_iter()
            .filter_map(|i| {
                let pin = &self.doc.pins()[i];
                pin.part
                    .clone()
                    .or_else(|| model.part_at_rest(pin.at, pin.side).map(str::to_string))
            })
            .collect();
        names.dedup();
        let Some(name) = names.first().cloned() else {
            self.message(
                "Select a pin on the part that should pass in front of another (Shift+PgUp) or \
                 behind it (Shift+PgDn)."
                    .into(),
                HINT_MS,
            );
            return;
        };
        if self.doc.project.sketch.layer_keys.len() >= MAX_LAYER_KEYS {
            self.message(
                format!("A project holds at most {MAX_LAYER_KEYS} layer keys."),
                HINT_MS,
            );
            return;
        }
        let Some(p) = model.part_names.iter().position(|n| *n == name) else {
            return;
        };
        let p = p as u32;
        let order = self.layer_order_now();
        let overlapping = model.parts_overlapping(p);
        // The nearest in drawn order of the overlapping parts on the wanted side.
        let nearest = |front: bool| {
            overlapping
                .iter()
                .copied()
                .filter(|&q| {
                    if front {
                        order.in_front(q, p)
                    } else {
                        order.in_front(p, q)
                    }
                })
                .min_by_key(|&q| q.abs_diff(p))
        };
        let choice = match pass {
            Pass::InFront => nearest(true).map(|q| (p, q)),
            Pass::Behind => nearest(false).map(|q| (q, p)),
            Pass::Either => nearest(true)
                .map(|q| (p, q))
                .or_else(|| nearest(false).map(|q| (q, p))),
        };
        let Some((front, behind)) = choice else {
            let side = match pass {
                Pass::InFront => " in front of it",
                Pass::Behind => " behind it",
                Pass::Either => "",
            };
            self.message(
                format!(
                    "\"{name}\" does not overlap another part{side} here. Scrub the loop to where \
                     it passes one, then press again."
                ),
                HINT_MS,
            );
            return;
        };
        let (front, behind) = (
            model.part_names[front as usize].clone(),
            model.part_names[behind as usize].clone(),
        );
        let t = self.motion.timeline.phase() * cycle_s;
        let from = snap_s(t).rem_euclid(cycle_s);
        let to = snap_s(from + NEW_KEY_SHARE * cycle_s).rem_euclid(cycle_s);
        self.begin_edit(false);
        self.doc.project.sketch.layer_keys.push(LayerKey {
            front: front.clone(),
            behind: behind.clone(),
            from,
            to,
        });
        self.after_edit();
        self.message(
            format!(
                "From {from:.2} s to {to:.2} s \"{front}\" passes in front of \"{behind}\". Drag the \
                 span's ends on the loop bar; double-click it to delete it."
            ),
            HINT_MS,
        );
    }

    /// Drags layer key `index`'s start and/or end to phases of the loop (from the loop bar);
    /// `end` when let go, which makes the whole drag one undo step. A drag that would leave
    /// the key empty is not taken.
    pub(super) fn move_layer_key(
        &mut self,
        index: usize,
        from: Option<f64>,
        to: Option<f64>,
        end: bool,
    ) {
        if self.refuse_in_viewer() {
            return;
        }
        let cycle_s = self.layer_cycle_s().unwrap_or(0.0);
        let exists = index < self.doc.project.sketch.layer_keys.len();
        let finite = from.is_none_or(f64::is_finite) && to.is_none_or(f64::is_finite);
        if !exists || !finite || cycle_s <= 0.0 {
            self.key_drag = None;
            return;
        }
        if self.key_drag.is_none() {
            self.finish_drags(true, false);
            self.key_drag = Some(self.doc.clone());
        }
        let time = |phase: f64| {
            snap_s(phase.rem_euclid(1.0) * cycle_s).min(cycle_s - 1.0 / SAMPLE_RATE_HZ)
        };
        let key = &self.doc.project.sketch.layer_keys[index];
        let (new_from, new_to) = (from.map_or(key.from, time), to.map_or(key.to, time));
        if snap_s(new_from) != snap_s(new_to) {
            let key = &mut self.doc.project.sketch.layer_keys[index];
            key.from = new_from.max(0.0);
            key.to = new_to.max(0.0);
        }
        self.drag_on_bar(end);
    }

    /// Deletes layer key `index` (from the loop bar).
    pub(super) fn delete_layer_key(&mut self, index: usize) {
        if self.refuse_in_viewer() || index >= self.doc.project.sketch.layer_keys.len() {
            return;
        }
        self.begin_edit(false);
        self.doc.project.sketch.layer_keys.remove(index);
        self.after_edit();
    }

    /// Every layer key, for the loop bar.
    pub(super) fn layer_marks(&self) -> Vec<LayerMark> {
        let Some(cycle_s) = self.layer_cycle_s().filter(|_| self.mode == Mode::Animate) else {
            return Vec::new();
        };
        self.doc
            .project
            .sketch
            .layer_keys
            .iter()
            .enumerate()
            .map(|(index, k)| LayerMark {
                index,
                from: k.from.rem_euclid(cycle_s) / cycle_s,
                to: k.to.rem_euclid(cycle_s) / cycle_s,
                front: k.front.clone(),
                behind: k.behind.clone(),
            })
            .collect()
    }
}
