//! Jiggle in the app: while Animate plays, worker xy runs the jiggling parts' springs on the
//! xy it solves and hands the jiggled xy on (to the page and to worker z), so the wobble is
//! the solver's, in Rust, and depth order holds on it; paused, or outside Animate, the springs
//! are put back to rest and nothing jiggles. The editor only says when the springs run.
//!
//! The part panel's values: a part that does not jiggle shows [`DEFAULT_JIGGLE`]'s; moving a
//! slider of such a part gives it jiggle.

use super::{Editor, Effect, Mode};
use crate::sketch::jiggle::Jiggle;
use crate::sketch::PartStroke;

/// The jiggle the panel offers a part that has none (a loose, lively spring: about 2 Hz,
/// ringing a few times).
pub const DEFAULT_JIGGLE: Jiggle = Jiggle {
    stiffness: 0.3,
    damping: 0.2,
};

/// A part's jiggle as the panel shows it: (on, stiffness, damping).
pub(super) fn jiggle_of(p: &PartStroke) -> (bool, f64, f64) {
    let j = p.jiggle.unwrap_or(DEFAULT_JIGGLE);
    (p.jiggle.is_some(), j.stiffness, j.damping)
}

impl Editor {
    /// Whether the springs run now: in Animate, playing, with a part that jiggles.
    pub(super) fn jiggling(&self) -> bool {
        self.mode == Mode::Animate
            && self.model.is_some()
            && self.motion.is_playing()
            && self.doc.parts().iter().any(|p| p.jiggle.is_some())
    }

    /// Tells worker xy when the springs start or stop running (or the model changed while
    /// they run).
    pub(super) fn sync_jiggle(&mut self) {
        let Some(generation) = self.model.as_ref().map(|m| m.generation) else {
            return;
        };
        let active = self.jiggling();
        let now = (generation, active);
        if self.jiggle_sent == now || (!active && self.jiggle_sent.0 != generation) {
            // A new model's springs start at rest: nothing to say until they run.
            self.jiggle_sent = now;
            return;
        }
        self.jiggle_sent = now;
        self.effects.push(Effect::Jiggle { generation, active });
    }
}
