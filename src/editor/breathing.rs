//! Breathing in the app: while Animate plays, each breathing part's rest-shape factor at the
//! master clock's time goes to worker xy (and on to worker z with each xy), so the model
//! breathes with no pin moving; paused, it holds its breath where it is; outside Animate the
//! model is at rest size. The breath counts beats of the project's tempo, fitted to the master
//! cycle once there is one (as the metronome clicks), so a breath of whole beats fits the loop.

use super::{Editor, Effect, Mode};
use crate::sketch::breathing::beat_s;

impl Editor {
    /// The factor on each of the shown model's parts now (model part order), when the model is
    /// in Animate and a part breathes; `None` otherwise (every part at rest size).
    pub(super) fn breath_scales(&self) -> Option<Vec<f64>> {
        if self.mode != Mode::Animate {
            return None;
        }
        let model = self.model.as_ref()?;
        let parts = self.doc.parts();
        if !parts
            .iter()
            .any(|p| p.breathing.is_some_and(|b| b.amplitude > 0.0))
        {
            return None;
        }
        let cycle_s = self.motion.cycle_ms().map(|c| c / 1000.0);
        let beat = beat_s(self.doc.project.settings.tempo_bpm, cycle_s);
        // The master clock once there is a loop; before, the breath's own clock.
        let t = match cycle_s {
            Some(_) => self.motion.clock_ms(self.now_ms) / 1000.0,
            None => self.breath_clock.0,
        };
        // By name: the model may have been built from an earlier document (names are unique).
        Some(
            model
                .part_names
                .iter()
                .map(|name| {
                    parts
                        .iter()
                        .find(|p| &p.name == name)
                        .and_then(|p| p.breathing)
                        .map_or(1.0, |b| b.scale_at(t, beat))
                })
                .collect(),
        )
    }

    /// Advances the breath's own clock (used while no motion sets a loop) by the time since
    /// the last frame, while Animate plays; a pause in frames is not breathed through.
    pub(super) fn advance_breath_clock(&mut self) {
        let (t, last) = self.breath_clock;
        let playing = self.mode == Mode::Animate && self.motion.is_playing();
        let dt = match last {
            Some(l) if playing => ((self.now_ms - l) / 1000.0).clamp(0.0, 0.25),
            _ => 0.0,
        };
        self.breath_clock = (t + dt, playing.then_some(self.now_ms));
    }

    /// Sends the breathing factors when they changed (or the model did): at rest size an
    /// empty list, once.
    pub(super) fn sync_breath(&mut self) {
        let Some(generation) = self.model.as_ref().map(|m| m.generation) else {
            return;
        };
        let scales = self.breath_scales().unwrap_or_default();
        let sent = &self.breath_sent;
        let resting = scales.is_empty() && (sent.1.is_empty() || sent.0 != generation);
        if resting || (sent.0 == generation && sent.1 == scales) {
            // A new model starts at rest size: nothing to say until it breathes.
            if resting {
                self.breath_sent = (generation, scales);
            }
            return;
        }
        self.breath_sent = (generation, scales.clone());
        self.effects.push(Effect::PartScales { generation, scales });
    }
}
