//! Work coming in and going out: opening files (projects, sketches, the reference app's `.zip`),
//! the autosaved project, the tracing image, share links and the viewer a link opens in.

use super::document::Document;
use super::{Editor, Effect, Mode, HINT_MS, MESSAGE_MS};
use crate::formats::project::{self, Image, Project, View as SavedView};
use crate::formats::share_link::{self, ShareOptions};

/// The longest title kept (characters).
const MAX_TITLE_CHARS: usize = 120;

impl Editor {
    /// Restores autosaved work (a project file, or a sketch file from before projects).
    /// Unreadable bytes start empty, with a message; nothing is thrown away silently.
    pub fn restore(&mut self, bytes: &[u8]) -> Vec<Effect> {
        match project::open(bytes) {
            Ok((p, notes)) => {
                self.replace_project(p);
                self.history.clear();
                self.viewer = false;
                for n in notes {
                    self.message(format!("The autosaved work was mended: {n}."), HINT_MS);
                }
            }
            Err(e) => {
                self.message(
                    format!("The autosaved work could not be read ({e}); starting empty."),
                    MESSAGE_MS,
                );
                self.replace_project(Project::default());
            }
        }
        self.after_load();
        std::mem::take(&mut self.effects)
    }

    /// The project replaced whole (open, restore, a link): new ids, nothing selected, its
    /// saved view taken.
    pub(super) fn replace_project(&mut self, mut p: Project) {
        for pin in &mut p.sketch.pins {
            pin.to.get_or_insert(pin.at);
        }
        if let Some(v) = p
            .settings
            .view
            .filter(|v| v.non_finite().is_none() && v.scale > 0.0)
        {
            self.view.scale = v.scale;
            self.view.offset = glam::DVec2::new(v.ox, v.oy);
            self.view.yaw = v.yaw;
            self.view.pitch = v.pitch;
            self.fitted = true;
        }
        self.doc = Document::new(p, &mut self.next_id);
        self.selected_parts.clear();
        self.selected_pins.clear();
        self.set_redraw(None);
    }

    pub(super) fn open(&mut self, name: &str, bytes: &[u8]) {
        if self.refuse_in_viewer() {
            return;
        }
        match project::open(bytes) {
            Ok((p, notes)) => {
                self.begin_edit(false);
                self.replace_project(p);
                self.after_edit();
                self.start_fresh_entry();
                let parts = self.doc.parts().len();
                let mut text = format!("Opened {name}: {parts} part{}.", super::plural(parts));
                for n in notes {
                    text.push_str(&format!(" Note: {n}."));
                }
                self.message(text, 4000);
            }
            Err(e) => self.fail(format!(
                "Could not open {name}: {e}. Your current work is unchanged."
            )),
        }
    }

    /// An image to trace over: kept in the project (so files, autosave and undo carry it).
    pub(super) fn set_tracing_image(&mut self, name: &str, bytes: &[u8]) {
        if self.refuse_in_viewer() {
            return;
        }
        match Image::from_bytes(bytes) {
            Ok(img) => {
                self.begin_edit(false);
                self.doc.project.tracing_image = Some(img);
                self.after_edit();
            }
            Err(e) => self.fail(format!("Could not use {name} as an image: {e}.")),
        }
    }

    /// An image to show behind the model and the sketch: kept in the project like the
    /// tracing image (an edit: undo takes it back).
    pub(super) fn set_background_image(&mut self, name: &str, bytes: &[u8]) {
        if self.refuse_in_viewer() {
            return;
        }
        match Image::from_bytes(bytes) {
            Ok(img) => {
                self.begin_edit(false);
                self.doc.project.background_image = Some(img);
                self.after_edit();
            }
            Err(e) => self.fail(format!("Could not use {name} as an image: {e}.")),
        }
    }

    /// Takes the background image out of the project (undoable).
    pub(super) fn remove_background(&mut self) {
        if self.doc.project.background_image.is_none() {
            self.message("There is no background image to remove.".into(), 3000);
            return;
        }
        self.begin_edit(false);
        self.doc.project.background_image = None;
        self.after_edit();
    }

    pub(super) fn set_title(&mut self, title: String) {
        let t: String = title
            .chars()
            .filter(|c| !c.is_control())
            .take(MAX_TITLE_CHARS)
            .collect();
        let t = t.trim().to_string();
        if t == self.doc.project.title || self.viewer {
            return;
        }
        // A name, not a change to the drawing: no undo step.
        self.doc.project.title = t;
        self.autosave();
        self.effects.push(Effect::Toolbar);
    }

    /// Tells the host to draw the project's tracing and background images when they are not the
    /// ones drawn.
    pub(super) fn sync_image(&mut self) {
        let project = &self.doc.project;
        if newly_shown(project.tracing_image.as_ref(), &mut self.image_shown) {
            self.effects.push(Effect::TracingImage);
        }
        if newly_shown(
            project.background_image.as_ref(),
            &mut self.background_shown,
        ) {
            self.effects.push(Effect::BackgroundImage);
        }
    }

    /// The background image the host should draw (PNG or JPEG bytes, and their type).
    pub fn background_image(&self) -> Option<&Image> {
        self.doc.project.background_image.as_ref()
    }

    /// The tracing image the host should draw (PNG or JPEG bytes, and their type).
    pub fn tracing_image(&self) -> Option<&Image> {
        self.doc.project.tracing_image.as_ref()
    }

    /// What is stored from now on is another piece of work: the one before keeps its last state
    /// (an autosave of this edit into the old entry is taken back).
    pub(super) fn start_fresh_entry(&mut self) {
        self.effects
            .retain(|e| !matches!(e, Effect::Autosave { fresh: false }));
        self.effects.push(Effect::Autosave { fresh: true });
    }

    /// The document changed: stored (unless it is a shared animation being viewed).
    pub(super) fn autosave(&mut self) {
        if !self.viewer {
            self.effects.push(Effect::Autosave { fresh: false });
        }
    }

    /// The project as a project file, with the view the user has now.
    pub fn project_bytes(&self) -> Vec<u8> {
        let mut p = self.doc.project.clone();
        p.settings.view = Some(SavedView {
            scale: self.view.scale,
            ox: self.view.offset.x,
            oy: self.view.offset.y,
            yaw: self.view.yaw,
            pitch: self.view.pitch,
        });
        // Only the drawing can hold a non-finite number, and edits never make one; a project
        // that cannot be written falls back to its sketch.
        project::save(&p).unwrap_or_else(|_| self.doc.sketch_json().into_bytes())
    }

    /// The file name to save under: the title, made safe, or "monster".
    pub fn file_stem(&self) -> String {
        let s: String = self
            .doc
            .project
            .title
            .chars()
            .map(|c| {
                if c.is_alphanumeric() || c == '-' || c == '_' {
                    c
                } else {
                    '-'
                }
            })
            .collect();
        let s = s.trim_matches('-').to_string();
        if s.is_empty() {
            "monster".into()
        } else {
            s
        }
    }

    pub(super) fn save_project(&mut self) {
        let text = String::from_utf8_lossy(&self.project_bytes()).into_owned();
        self.effects.push(Effect::Download {
            name: format!("{}.mmproj", self.file_stem()),
            mime: "application/json".into(),
            text,
        });
    }

    pub(super) fn save_sketch(&mut self) {
        self.effects.push(Effect::Download {
            name: format!("{}.json", self.file_stem()),
            mime: "application/json".into(),
            text: self.doc.sketch_json(),
        });
    }

    /// A link holding the whole animation (no images: they rarely fit in an address).
    pub(super) fn share(&mut self) {
        match share_link::encode(&self.doc.project, ShareOptions::default()) {
            Ok(link) => {
                let notes = link
                    .left_out
                    .iter()
                    .map(|w| format!("the {w} was left out: it does not fit in a link"))
                    .collect();
                self.effects.push(Effect::Share {
                    fragment: link.fragment,
                    notes,
                });
            }
            Err(e) => self.fail(format!("Could not make a link: {e}.")),
        }
    }

    /// The link fragment of the current document (the test hook's `shareUrl`).
    pub fn share_fragment(&self) -> Option<String> {
        share_link::encode(&self.doc.project, ShareOptions::default())
            .ok()
            .map(|l| l.fragment)
    }

    /// Opens a shared animation in the viewer: already playing, in animate mode, nothing stored
    /// until the user edits a copy. A link that cannot be read changes nothing but says why.
    pub(super) fn open_link(&mut self, fragment: &str) {
        match share_link::decode(fragment) {
            Ok((p, notes)) => {
                if !self.drags.is_empty() {
                    self.finish_drags(false, false);
                }
                self.replace_project(p);
                self.history.clear();
                self.viewer = true;
                self.after_load();
                if !self.doc.parts().is_empty() {
                    self.set_mode(Mode::Animate);
                }
                self.motion.set_playing(true);
                let mut text = "A shared animation: press “Edit a copy” to change it.".to_string();
                for n in notes {
                    text.push_str(&format!(" Note: {n}."));
                }
                self.message(text, 5000);
                self.effects.push(Effect::Toolbar);
            }
            Err(e) => self.fail(format!(
                "This link could not be opened: {e}. Nothing was changed."
            )),
        }
    }

    /// Leaves the viewer: the shared animation becomes the user's own new project.
    pub(super) fn edit_copy(&mut self) {
        if !self.viewer {
            return;
        }
        self.viewer = false;
        self.start_fresh_entry();
        self.effects.push(Effect::Toolbar);
        self.message(
            "This is your copy now: it is kept with your other projects.".into(),
            HINT_MS,
        );
    }

    /// In the viewer, an edit is refused with a hint; whether it was.
    pub(super) fn refuse_in_viewer(&mut self) -> bool {
        if self.viewer {
            self.message(
                "This is a shared animation: press “Edit a copy” to change it.".into(),
                HINT_MS,
            );
        }
        self.viewer
    }

    pub fn is_viewer(&self) -> bool {
        self.viewer
    }

    /// Nothing worth keeping yet: no parts, no pins, no title, no image.
    pub fn is_blank(&self) -> bool {
        let p = &self.doc.project;
        p.sketch.parts.is_empty()
            && p.sketch.pins.is_empty()
            && p.title.is_empty()
            && p.tracing_image.is_none()
            && p.background_image.is_none()
    }
}

/// Whether `image` is not the one the host was last told to draw (`shown`, which it becomes):
/// the same bytes are the same allocation, so a pointer comparison suffices.
fn newly_shown(image: Option<&Image>, shown: &mut Option<std::sync::Arc<[u8]>>) -> bool {
    let now = image.map(|i| i.bytes.clone());
    let same = match (&now, &*shown) {
        (Some(a), Some(b)) => std::sync::Arc::ptr_eq(a, b),
        (None, None) => true,
        _ => false,
    };
    if !same {
        *shown = now;
    }
    !same
}
