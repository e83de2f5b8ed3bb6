//! Draw mode: strokes become parts (in front, behind, or replacing one), taps select and
//! double-taps duplicate, and the selected parts move in depth or go.

use super::input::{Button, PointerDown, PointerKind, PointerSample};
use super::layers::{parts_under, reorder, stroke_length, LayerStep};
use super::overlay::{self, Overlay};
use super::{Editor, Effect, Id, Mode, HINT_MS};
use crate::sketch::PartStroke;
use glam::DVec2;

/// A stroke shorter than this (canvas px), or with fewer points, is a tap.
const TAP_LENGTH_PX: f64 = 8.0;
const TAP_POINTS: usize = 4;
/// Two taps this close in time (ms) and space (screen px) are a double-tap.
const DOUBLE_TAP_MS: f64 = 400.0;
const DOUBLE_TAP_PX: f64 = 8.0;
/// Pointer samples closer than this to the last kept point (canvas px) are dropped.
const MIN_SPACING_PX: f64 = 0.75;

#[derive(Debug, Clone)]
pub(super) struct Stroke {
    pub pointer: i32,
    pub points: Vec<DVec2>,
    pub pressures: Vec<f64>,
    pub pen: bool,
    pub behind: bool,
    pub shift: bool,
    pub ctrl: bool,
    /// Pressed with the secondary button: a tap picks the back-most part.
    pub farthest: bool,
}

#[derive(Debug, Clone, Copy)]
pub(super) struct Tap {
    pub time_ms: f64,
    pub at: DVec2,
}

fn pressure(p: f64) -> f64 {
    if p.is_finite() && p > 0.0 {
        p.min(1.0)
    } else {
        0.5
    }
}

impl Editor {
    pub(super) fn stroke_down(&mut self, d: &PointerDown, at: DVec2) {
        self.stroke = Some(Stroke {
            pointer: d.id,
            points: vec![at],
            pressures: vec![pressure(d.pressure)],
            pen: d.kind == PointerKind::Pen,
            behind: self.behind || d.modifiers.alt || d.button == Button::Secondary,
            shift: d.modifiers.shift,
            ctrl: d.modifiers.ctrl,
            farthest: d.button == Button::Secondary,
        });
    }

    pub(super) fn stroke_move(&mut self, samples: &[PointerSample]) {
        let view = self.view.clone();
        let Some(s) = self.stroke.as_mut() else {
            return;
        };
        for sample in samples {
            let p = view.canvas_from_screen(sample.at);
            let far = s
                .points
                .last()
                .is_none_or(|l| l.distance(p) >= MIN_SPACING_PX);
            if far {
                s.points.push(p);
                s.pressures.push(pressure(sample.pressure));
            }
        }
        self.effects.push(Effect::Redraw);
    }

    pub(super) fn finish_stroke(&mut self, s: Stroke) {
        if stroke_length(&s.points) < TAP_LENGTH_PX || s.points.len() < TAP_POINTS {
            self.tap(&s);
            return;
        }
        let points: Vec<DVec2> = s
            .points
            .iter()
            .map(|p| (*p * 100.0).round() / 100.0)
            .collect();
        let pressures = s.pen.then(|| {
            s.pressures
                .iter()
                .map(|p| (p * 1000.0).round() / 1000.0)
                .collect::<Vec<f64>>()
        });
        if let Some(i) = self.redraw_target.and_then(|id| self.doc.part_index(id)) {
            // Redraw: the part gets the new outline and keeps its name and place in depth.
            self.begin_edit(false);
            let part = &mut self.doc.project.sketch.parts[i];
            part.points = points;
            part.pressures = pressures;
            self.after_edit();
            self.set_redraw(None);
            return;
        }
        self.begin_edit(false);
        let part = PartStroke {
            pressures,
            ..PartStroke::new(self.doc.unique_part_name("part"), points)
        };
        let at = if s.behind {
            // Behind the back-most part the stroke touched; on top if it touched none.
            part.points
                .iter()
                .flat_map(|&p| parts_under(self.doc.parts(), p))
                .min()
                .unwrap_or(self.doc.parts().len())
        } else {
            self.doc.parts().len()
        };
        let id = self.new_id();
        self.doc.insert_part(at, part, id);
        self.after_edit();
    }

    /// A tap selects the front-most part under it (the back-most when drawing behind or with
    /// the secondary button); Shift toggles; a double-tap or Ctrl+tap duplicates.
    fn tap(&mut self, s: &Stroke) {
        let p = s.points[0];
        let prev = self.last_tap.take();
        let double = prev.is_some_and(|t| {
            self.now_ms - t.time_ms < DOUBLE_TAP_MS
                && t.at.distance(p) < self.view.canvas_px(DOUBLE_TAP_PX)
        });
        if s.ctrl || (double && !s.shift) {
            self.duplicate_at(p, s.farthest || s.behind);
            return;
        }
        self.last_tap = Some(super::draw::Tap {
            time_ms: self.now_ms,
            at: p,
        });
        let under = parts_under(self.doc.parts(), p);
        let hit = if s.farthest || s.behind {
            under.first()
        } else {
            under.last()
        }
        .map(|&i| self.doc.part_ids[i]);
        if !s.shift {
            self.selected_parts.clear();
        }
        if let Some(id) = hit {
            if s.shift && self.selected_parts.contains(&id) {
                self.selected_parts.retain(|&x| x != id);
            } else if !self.selected_parts.contains(&id) {
                self.selected_parts.push(id);
            }
        }
        self.effects.push(Effect::Redraw);
    }

    /// Double-tap (or Ctrl+tap) on a part: a copy of the front-most part under the point goes
    /// behind everything (the far one of a symmetric pair); with the secondary button (or drawing
    /// behind) a copy of the back-most goes in front. If an identical copy exists it is removed
    /// instead, so doing it again undoes it (reference §1.2).
    fn duplicate_at(&mut self, p: DVec2, to_front: bool) {
        let under = parts_under(self.doc.parts(), p);
        let Some(&src) = (if to_front {
            under.first()
        } else {
            under.last()
        }) else {
            return;
        };
        self.selected_parts.clear();
        let twin = self
            .doc
            .parts()
            .iter()
            .enumerate()
            .position(|(k, q)| k != src && q.points == self.doc.parts()[src].points);
        if let Some(twin) = twin {
            let name = self.doc.parts()[twin].name.clone();
            let of = self.doc.parts()[src].name.clone();
            let id = self.doc.part_ids[twin];
            self.begin_edit(false);
            self.doc.remove_parts(&[id]);
            self.after_edit();
            self.message(
                format!("Removed \"{name}\", the copy of \"{of}\"."),
                HINT_MS,
            );
            return;
        }
        self.begin_edit(false);
        let mut copy = self.doc.parts()[src].clone();
        copy.name = self.doc.unique_part_name(&copy.name);
        let id = self.new_id();
        let at = if to_front { self.doc.parts().len() } else { 0 };
        self.doc.insert_part(at, copy, id);
        self.selected_parts.push(id);
        self.after_edit();
    }

    /// `D`: copies of the selected parts behind everything.
    pub(super) fn duplicate_selected(&mut self) {
        if self.mode != Mode::Draw || self.selected_parts.is_empty() {
            return;
        }
        self.begin_edit(false);
        let mut idx = self.selected_parts();
        idx.sort_unstable();
        let copies: Vec<PartStroke> = idx.iter().map(|&i| self.doc.parts()[i].clone()).collect();
        for (k, mut c) in copies.into_iter().enumerate() {
            c.name = self.doc.unique_part_name(&c.name);
            let id = self.new_id();
            self.doc.insert_part(k, c, id);
        }
        self.selected_parts.clear();
        self.after_edit();
    }

    pub(super) fn move_layers(&mut self, step: LayerStep) {
        if self.selected_parts.is_empty() {
            return;
        }
        let selected: Vec<bool> = self
            .doc
            .part_ids
            .iter()
            .map(|id| self.selected_parts.contains(id))
            .collect();
        let order = reorder(self.doc.parts(), &selected, step);
        if order.iter().enumerate().all(|(i, &k)| i == k) {
            return;
        }
        self.begin_edit(false);
        let parts = self.doc.parts().to_vec();
        let ids = self.doc.part_ids.clone();
        self.doc.project.sketch.parts = order.iter().map(|&k| parts[k].clone()).collect();
        self.doc.part_ids = order.iter().map(|&k| ids[k]).collect();
        self.after_edit();
    }

    pub(super) fn delete(&mut self) {
        match self.mode {
            Mode::Animate => self.delete_pins(),
            Mode::Inflate => self.message(
                "Nothing to delete in Inflate mode: parts are deleted in Draw mode (1), pins in Animate mode (3).".into(),
                HINT_MS,
            ),
            Mode::Draw => {
                let ids: Vec<Id> = if self.selected_parts.is_empty() {
                    // As the reference: with nothing selected, the most recently drawn part.
                    self.doc.part_ids.iter().copied().max().into_iter().collect()
                } else {
                    self.selected_parts.clone()
                };
                if ids.is_empty() {
                    return;
                }
                let named = self.selected_parts.is_empty();
                let name = ids
                    .first()
                    .and_then(|&id| self.doc.part(id))
                    .map(|p| p.name.clone());
                self.begin_edit(false);
                let pins = self.doc.remove_parts(&ids);
                self.selected_parts.clear();
                self.after_edit();
                if named {
                    if let Some(name) = name {
                        self.message(
                            format!("Deleted \"{name}\", the last part drawn. Ctrl+Z brings it back."),
                            HINT_MS,
                        );
                    }
                }
                if pins > 0 {
                    self.message(
                        format!("{pins} pin{} went with the deleted parts.", if pins > 1 { "s" } else { "" }),
                        HINT_MS,
                    );
                }
            }
        }
    }

    pub(super) fn draw_overlay(&mut self, o: &mut Overlay) {
        let area = self.doc.project.sketch.canvas;
        o.rect(DVec2::ZERO, area, 0.5, overlay::BORDER);
        let stretches = self.merging_stretches().to_vec();
        for (i, p) in self.doc.parts().iter().enumerate() {
            let selected = self.selected_parts.contains(&self.doc.part_ids[i]);
            let color = if selected {
                overlay::SELECTED
            } else {
                overlay::INK
            };
            o.stroke(&p.points, p.pressures.as_deref(), color);
            if let (Some(&first), Some(&last)) = (p.points.first(), p.points.last()) {
                if p.points.len() > 2 {
                    // The closing segment is contour, except where it merges (green).
                    o.line(last, first, 1.2, color);
                    let green = if selected {
                        overlay::MERGING_SELECTED
                    } else {
                        overlay::MERGING
                    };
                    for run in stretches.get(i).into_iter().flatten() {
                        for w in run.windows(2) {
                            o.line(w[0], w[1], 1.6, green);
                        }
                    }
                }
            }
        }
        if let Some(s) = &self.stroke {
            let color = if s.behind {
                overlay::BEHIND_INK
            } else {
                overlay::INK
            };
            o.stroke(&s.points, s.pen.then_some(s.pressures.as_slice()), color);
        }
    }
}
