//! The part panel: the selected parts' thickness, stiffness, breathing and jiggle, set by sliders. The editor
//! decides what it shows (published with the toolbar's state) and makes each slider gesture
//! one undo step, however many values it passes through.

use super::jiggle::{jiggle_of, DEFAULT_JIGGLE};
use super::{Editor, Effect, Mode};
use crate::formats::palette::part_color;
use crate::sketch::breathing::{Breathing, AMPLITUDE_RANGE, BEATS_RANGE};
use crate::sketch::jiggle::{self, Jiggle};
use crate::sketch::limits::{INFLATION_RANGE, STIFFNESS_RANGE};
use serde::Serialize;

/// Which of a part's properties a panel slider sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PartProperty {
    /// `parts[].inflation`: the thickness factor.
    Thickness,
    /// `parts[].stiffness`: the factor on the part's ARAP energy.
    Stiffness,
    /// `parts[].breathing.amplitude`: how much of its volume the part gains and loses in a
    /// breath (0: it does not breathe).
    BreathingAmplitude,
    /// `parts[].breathing.beats`: how many beats a breath lasts.
    BreathingBeats,
    /// Whether the part jiggles (`parts[].jiggle` present): above 0.5 on, else off.
    Jiggle,
    /// `parts[].jiggle.stiffness` (0 floppy – 1 stiff); moving it turns jiggle on.
    JiggleStiffness,
    /// `parts[].jiggle.damping` (0.05 rings – 1 no overshoot); moving it turns jiggle on.
    JiggleDamping,
}

impl PartProperty {
    /// By the page's name (`"thickness"`, `"stiffness"`).
    pub fn from_name(name: &str) -> Option<PartProperty> {
        match name {
            "thickness" => Some(PartProperty::Thickness),
            "stiffness" => Some(PartProperty::Stiffness),
            "breathingAmplitude" => Some(PartProperty::BreathingAmplitude),
            "breathingBeats" => Some(PartProperty::BreathingBeats),
            "jiggle" => Some(PartProperty::Jiggle),
            "jiggleStiffness" => Some(PartProperty::JiggleStiffness),
            "jiggleDamping" => Some(PartProperty::JiggleDamping),
            _ => None,
        }
    }
}

/// Thickness the panel offers (a part's inflation factor; files may hold more, see
/// [`INFLATION_RANGE`]).
pub const THICKNESS_RANGE: (f64, f64) = (0.1, 4.0);
/// Beats of a breath the panel shows for a part that does not breathe yet.
pub const DEFAULT_BREATH_BEATS: u32 = 4;

/// A part's (amplitude, beats) as the panel shows them: (0, default) when it does not
/// breathe.
fn breath_of(p: &crate::sketch::PartStroke) -> (f64, u32) {
    p.breathing
        .map_or((0.0, DEFAULT_BREATH_BEATS), |b| (b.amplitude, b.beats))
}

/// The breathing a panel value gives a part: none at amplitude 0 with the default beats (so a
/// slider dragged back to 0 leaves the file as it was).
fn breathing_from(amplitude: f64, beats: u32) -> Option<Breathing> {
    if amplitude <= 0.0 && beats == DEFAULT_BREATH_BEATS {
        return None;
    }
    Breathing::new(amplitude, beats).ok()
}

/// What the part panel shows: the first selected part's values; an edit sets every selected
/// part.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct PartPanel {
    pub name: String,
    /// How many parts are selected (the sliders set all of them).
    pub count: usize,
    pub thickness: f64,
    pub stiffness: f64,
    pub thickness_range: (f64, f64),
    pub stiffness_range: (f64, f64),
    /// Breathing: the fraction of its volume the part gains and loses (0: none) and the beats
    /// a breath lasts (of the project's tempo, fitted to the loop).
    pub breathing_amplitude: f64,
    pub breathing_beats: u32,
    pub breathing_amplitude_range: (f64, f64),
    pub breathing_beats_range: (u32, u32),
    /// Jiggle: whether the part lags its host as a spring, how stiff (0–1) and how damped
    /// (0.05–1) that spring is (the defaults while it does not jiggle).
    pub jiggle: bool,
    pub jiggle_stiffness: f64,
    pub jiggle_damping: f64,
    pub jiggle_stiffness_range: (f64, f64),
    pub jiggle_damping_range: (f64, f64),
    /// The part's colour as drawn and exported (`#rrggbb`). It follows the part's place in
    /// depth order; the file format has no colour of its own, so the panel only shows it.
    pub color: String,
}

impl Editor {
    /// The panel for the selected parts (Draw mode, editing), if any is selected.
    pub fn part_panel(&self) -> Option<PartPanel> {
        if self.mode != Mode::Draw || self.viewer {
            return None;
        }
        let first = *self.selected_parts.first()?;
        let index = self.doc.part_index(first)?;
        let p = &self.doc.parts()[index];
        let c = part_color(index).map(|x| (x.clamp(0.0, 1.0) * 255.0).round() as u8);
        Some(PartPanel {
            name: p.name.clone(),
            count: self.selected_parts.len(),
            thickness: p.inflation,
            stiffness: p.stiffness,
            thickness_range: THICKNESS_RANGE,
            stiffness_range: STIFFNESS_RANGE,
            breathing_amplitude: breath_of(p).0,
            breathing_beats: breath_of(p).1,
            breathing_amplitude_range: AMPLITUDE_RANGE,
            breathing_beats_range: BEATS_RANGE,
            jiggle: jiggle_of(p).0,
            jiggle_stiffness: jiggle_of(p).1,
            jiggle_damping: jiggle_of(p).2,
            jiggle_stiffness_range: jiggle::STIFFNESS_RANGE,
            jiggle_damping_range: jiggle::DAMPING_RANGE,
            color: format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2]),
        })
    }

    /// A panel slider moved to `value`; `end` when it is let go (or a value was typed). The
    /// first move of a gesture records the document for undo, the later ones change it in
    /// place, and the end stores it: one gesture is one undo step.
    pub(super) fn set_part_property(&mut self, property: PartProperty, value: f64, end: bool) {
        if self.part_panel().is_none() || !value.is_finite() {
            self.part_gesture = false;
            return;
        }
        let (lo, hi) = match property {
            PartProperty::Thickness => (
                THICKNESS_RANGE.0.max(INFLATION_RANGE.0),
                THICKNESS_RANGE.1.min(INFLATION_RANGE.1),
            ),
            PartProperty::Stiffness => STIFFNESS_RANGE,
            PartProperty::BreathingAmplitude => AMPLITUDE_RANGE,
            PartProperty::BreathingBeats => (BEATS_RANGE.0 as f64, BEATS_RANGE.1 as f64),
            PartProperty::Jiggle => (0.0, 1.0),
            PartProperty::JiggleStiffness => jiggle::STIFFNESS_RANGE,
            PartProperty::JiggleDamping => jiggle::DAMPING_RANGE,
        };
        let value = match property {
            // Thousandths, as share links keep it.
            PartProperty::BreathingAmplitude => (value.clamp(lo, hi) * 1000.0).round() / 1000.0,
            PartProperty::BreathingBeats => value.round().clamp(lo, hi),
            PartProperty::Jiggle => f64::from(u8::from(value > 0.5)),
            PartProperty::JiggleStiffness | PartProperty::JiggleDamping => {
                (value.clamp(lo, hi) * 1000.0).round() / 1000.0
            }
            _ => value.clamp(lo, hi),
        };
        let indices = self.selected_parts();
        let changes = indices.iter().any(|&i| {
            let p = &self.doc.parts()[i];
            let now = match property {
                PartProperty::Thickness => p.inflation,
                PartProperty::Stiffness => p.stiffness,
                PartProperty::BreathingAmplitude => breath_of(p).0,
                PartProperty::BreathingBeats => breath_of(p).1 as f64,
                PartProperty::Jiggle => f64::from(u8::from(jiggle_of(p).0)),
                // A slider moved on a part without jiggle gives it jiggle.
                PartProperty::JiggleStiffness if p.jiggle.is_none() => f64::NAN,
                PartProperty::JiggleDamping if p.jiggle.is_none() => f64::NAN,
                PartProperty::JiggleStiffness => jiggle_of(p).1,
                PartProperty::JiggleDamping => jiggle_of(p).2,
            };
            now != value
        });
        if changes {
            if !self.part_gesture {
                self.begin_edit(false);
                self.part_gesture = true;
            }
            for &i in &indices {
                let p = &mut self.doc.project.sketch.parts[i];
                let (amplitude, beats) = breath_of(p);
                match property {
                    PartProperty::Thickness => p.inflation = value,
                    PartProperty::Stiffness => p.stiffness = value,
                    PartProperty::BreathingAmplitude => p.breathing = breathing_from(value, beats),
                    PartProperty::BreathingBeats => {
                        p.breathing = breathing_from(amplitude, value as u32)
                    }
                    PartProperty::Jiggle => {
                        p.jiggle = (value > 0.5).then(|| p.jiggle.unwrap_or(DEFAULT_JIGGLE))
                    }
                    PartProperty::JiggleStiffness => {
                        p.jiggle = Jiggle::new(value, jiggle_of(p).2).ok()
                    }
                    PartProperty::JiggleDamping => {
                        p.jiggle = Jiggle::new(jiggle_of(p).1, value).ok()
                    }
                }
            }
        }
        if end {
            let edited = self.part_gesture;
            self.part_gesture = false;
            if edited {
                self.after_edit();
            }
        } else if changes {
            // Shown and built while dragging; stored when let go.
            self.after_load();
        }
        self.effects.push(Effect::Toolbar);
    }
}
