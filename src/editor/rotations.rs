//! The posing setting: rotations about the view axis (ARAP-L's default: parts bend in the
//! image plane) or full 3D rotations (paper Fig. 7: a part pulled shorter than it was drawn turns
//! out of the image plane instead of squashing). It is the project's `settings.rotations`, kept
//! with the work like the other settings (a choice, not an edit: no undo step), and the workers
//! solve with it, so switching it builds the model again and the pins go on holding it.

use super::{Editor, Effect, Mode, HINT_MS};
use crate::formats::project::Rotations;

impl Editor {
    pub(super) fn toggle_rotations(&mut self) {
        let s = &mut self.doc.project.settings;
        s.rotations = match s.rotations {
            Rotations::Planar => Rotations::Full,
            Rotations::Full => Rotations::Planar,
        };
        let text = match s.rotations {
            Rotations::Full => {
                "Full 3D rotations: parts can turn out of the image plane as you pose (turn the \
                 view with V to see it; O switches back)."
            }
            Rotations::Planar => {
                "Rotations in the image plane: parts bend in the drawing's plane (O for full 3D \
                 rotations)."
            }
        };
        self.effects.push(Effect::Toolbar);
        self.autosave();
        // The workers solve with the setting: a build with it (in Draw, the one made ahead of
        // time picks it up).
        if self.mode == Mode::Draw {
            self.prebuild_at = Some(self.now_ms);
            self.effects.push(Effect::Wake { ms: 0 });
        } else {
            self.rebuild_if_needed();
        }
        self.message(text.into(), HINT_MS);
    }
}
