//! The document the editor edits: a [`Project`] plus a stable id for every part and pin.
//!
//! Selection, the redraw target and drags name parts and pins by id, never by index, so an edit
//! that renumbers (a delete, an undo, a layer move) can never make them point at something else.

use crate::animation::Key;
use crate::formats::project::Project;
use crate::sketch::format;
use crate::sketch::{PartStroke, PinSpec};

/// A part's or pin's id: unique within one editor session, never reused.
pub type Id = u64;

#[derive(Debug, Clone, PartialEq)]
pub struct Document {
    pub project: Project,
    /// Parallel to `project.sketch.parts` (back to front).
    pub part_ids: Vec<Id>,
    /// Parallel to `project.sketch.pins`.
    pub pin_ids: Vec<Id>,
}

impl Document {
    /// A document holding `project`, its parts and pins numbered from `next_id` on.
    pub fn new(project: Project, next_id: &mut Id) -> Self {
        let mut ids = |n: usize| -> Vec<Id> {
            (0..n)
                .map(|_| {
                    *next_id += 1;
                    *next_id
                })
                .collect()
        };
        let part_ids = ids(project.sketch.parts.len());
        let pin_ids = ids(project.sketch.pins.len());
        let mut project = project;
        hold_parented(&mut project.sketch.pins);
        Document {
            project,
            part_ids,
            pin_ids,
        }
    }

    pub fn parts(&self) -> &[PartStroke] {
        &self.project.sketch.parts
    }

    pub fn pins(&self) -> &[PinSpec] {
        &self.project.sketch.pins
    }

    pub fn part_index(&self, id: Id) -> Option<usize> {
        self.part_ids.iter().position(|&p| p == id)
    }

    pub fn pin_index(&self, id: Id) -> Option<usize> {
        self.pin_ids.iter().position(|&p| p == id)
    }

    pub fn part(&self, id: Id) -> Option<&PartStroke> {
        self.part_index(id).map(|i| &self.project.sketch.parts[i])
    }

    pub fn pin(&self, id: Id) -> Option<&PinSpec> {
        self.pin_index(id).map(|i| &self.project.sketch.pins[i])
    }

    pub fn pin_mut(&mut self, id: Id) -> Option<&mut PinSpec> {
        self.pin_index(id)
            .map(move |i| &mut self.project.sketch.pins[i])
    }

    pub fn insert_part(&mut self, at: usize, part: PartStroke, id: Id) {
        let at = at.min(self.part_ids.len());
        self.project.sketch.parts.insert(at, part);
        self.part_ids.insert(at, id);
    }

    /// Removes the parts, and the pins bound to them by name. Returns how many pins went.
    pub fn remove_parts(&mut self, ids: &[Id]) -> usize {
        let names: Vec<String> = ids
            .iter()
            .filter_map(|&id| self.part(id).map(|p| p.name.clone()))
            .collect();
        let keep: Vec<bool> = self.part_ids.iter().map(|id| !ids.contains(id)).collect();
        retain_by(&mut self.project.sketch.parts, &keep);
        retain_by(&mut self.part_ids, &keep);
        let pins_keep: Vec<bool> = self
            .pins()
            .iter()
            .map(|p| !p.part.as_ref().is_some_and(|n| names.contains(n)))
            .collect();
        let gone = pins_keep.iter().filter(|k| !**k).count();
        self.retain_pins(&pins_keep);
        // A layer key needs both its parts.
        self.project
            .sketch
            .layer_keys
            .retain(|k| !names.contains(&k.front) && !names.contains(&k.behind));
        gone
    }

    /// Keeps the pins marked; parents are renumbered, and a pin whose parent goes keeps its own
    /// motion and no parent.
    fn retain_pins(&mut self, keep: &[bool]) {
        let mut new_index = Vec::with_capacity(keep.len());
        let mut n = 0;
        for &k in keep {
            new_index.push(k.then_some(n));
            n += usize::from(k);
        }
        for p in &mut self.project.sketch.pins {
            p.parent = p.parent.and_then(|i| new_index.get(i).copied().flatten());
        }
        retain_by(&mut self.project.sketch.pins, keep);
        retain_by(&mut self.pin_ids, keep);
    }

    pub fn push_pin(&mut self, pin: PinSpec, id: Id) {
        self.project.sketch.pins.push(pin);
        self.pin_ids.push(id);
    }

    /// Removes the pins; their motions go with them.
    pub fn remove_pins(&mut self, ids: &[Id]) {
        let keep: Vec<bool> = self.pin_ids.iter().map(|id| !ids.contains(id)).collect();
        self.retain_pins(&keep);
    }

    /// `base-N` with the smallest N from the part count up that no part is called.
    pub fn unique_part_name(&self, base: &str) -> String {
        let mut i = self.parts().len();
        loop {
            let name = format!("{base}-{i}");
            if !self.parts().iter().any(|p| p.name == name) {
                return name;
            }
            i += 1;
        }
    }

    /// `pin-N` likewise.
    pub fn unique_pin_name(&self) -> String {
        let mut i = self.pins().len();
        loop {
            let name = format!("pin-{i}");
            if !self.pins().iter().any(|p| p.name.as_deref() == Some(&name)) {
                return name;
            }
            i += 1;
        }
    }

    /// The sketch file of the document (the interchange format with everything the app keeps).
    pub fn sketch_json(&self) -> String {
        format::to_json(&self.project.sketch)
    }

    /// Roughly what a copy of the document costs in memory (bytes), for the undo cap. Images
    /// are shared between copies and not counted.
    pub fn approx_bytes(&self) -> usize {
        let parts: usize = self
            .parts()
            .iter()
            .map(|p| 64 + p.points.len() * 16 + p.pressures.as_ref().map_or(0, |v| v.len() * 8))
            .sum();
        let pins: usize = self
            .pins()
            .iter()
            .map(|p| 96 + p.motion.as_ref().map_or(0, |m| m.samples.len() * 16))
            .sum();
        parts + pins
    }
}

/// A parented pin with no motion of its own rides where it is held; in the editor that is a key
/// at the loop's start, since a playing pin's target is overwritten every frame.
fn hold_parented(pins: &mut [PinSpec]) {
    for p in pins {
        if p.parent.is_some() && p.motion.is_none() && p.keys.is_empty() {
            p.keys = vec![Key::new(0.0, p.to.unwrap_or(p.at))];
        }
    }
}

fn retain_by<T>(v: &mut Vec<T>, keep: &[bool]) {
    let mut i = 0;
    v.retain(|_| {
        let k = keep.get(i).copied().unwrap_or(true);
        i += 1;
        k
    });
}
