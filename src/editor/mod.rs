//! The editor: the document, every edit as a command, the history, the modes, the selection and
//! the input rules that decide anything (tap or stroke, double-tap, hit radii at the current
//! zoom, rubber bands, multi-touch drags). Plain Rust with no web dependency: the page captures
//! events and hands them to [`Editor::handle`], then carries out the [`Effect`]s it gets back
//! (post to a worker, show a message, store the document, draw a frame). Tests drive it the same
//! way, natively.
//!
//! Spaces: pointer positions come in **screen** px (CSS px of the canvas, origin top-left); the
//! document is in **canvas** px; the model in **model** px (canvas px, z into the screen). Times
//! are the host's milliseconds.

mod breathing;
pub mod command;
pub mod document;
mod draw;
pub mod example;
mod files;
pub mod gallery;
pub mod history;
mod inflate;
pub mod input;
mod jiggle;
mod key_poses;
pub mod keys;
mod layer_keys;
pub mod layers;
pub mod mirror;
pub mod model_view;
mod motion;
pub mod overlay;
pub mod part_panel;
mod pins;
mod pointer;
pub mod preview;
mod rotations;
mod thumbnail;
mod turned_pins;
pub mod view;

pub use command::Command;
pub use document::{Document, Id};
pub use input::{BuiltModel, Button, Effect, Input, Modifiers, PointerDown, PointerKind, Tone};
pub use key_poses::KeyMark;
pub use model_view::ModelView;
pub use part_panel::{PartPanel, PartProperty};
pub use view::View;

use crate::animation::metronome::next_beat;
use crate::animation::RecordMode;
use crate::formats::project::{Project, Rotations};
use crate::sketch::format;
use glam::DVec2;
use history::History;
use motion::Motion;
use overlay::Overlay;
use serde::Serialize;
use std::collections::HashMap;

/// What the user is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// Sketch parts in the 2D view.
    Draw,
    /// See the model turned and pull it about (nothing is kept).
    Inflate,
    /// Place pins, pose and record motions in the front view.
    Animate,
}

impl Mode {
    pub fn name(self) -> &'static str {
        match self {
            Mode::Draw => "draw",
            Mode::Inflate => "inflate",
            Mode::Animate => "animate",
        }
    }
}

/// How the editor starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Start {
    /// With the example character (a newcomer's first load).
    Example,
    Empty,
}

/// How long messages stay (ms).
const MESSAGE_MS: u32 = 6000;
const HINT_MS: u32 = 3000;
/// While drawing, the model is built this long after the last edit (ms), so Inflate and Animate
/// open at once on it.
const PREBUILD_MS: f64 = 250.0;

#[derive(Debug, Clone, PartialEq)]
enum Build {
    /// Nothing asked for (no parts).
    Idle,
    Building,
    Built,
    Failed(String),
}

/// What a build made ahead of time (while drawing) found, told when the model is asked for.
#[derive(Debug, Clone, PartialEq)]
enum Notice {
    Error(String),
    Warning(String),
}

/// A drag of the view (middle button, the rotate tool, or Space held).
#[derive(Debug, Clone)]
struct Pan {
    pointer: i32,
    from: DVec2,
    rotate: bool,
    offset: DVec2,
    yaw: f64,
    pitch: f64,
}

/// Two fingers turning the view (inflate mode).
#[derive(Debug, Clone)]
struct TwoFinger {
    start: DVec2,
    yaw: f64,
    pitch: f64,
}

/// The editor. See the module docs.
pub struct Editor {
    doc: Document,
    next_id: Id,
    history: History,
    mode: Mode,
    /// Selected parts (draw mode) and pins (animate mode), in the order they were selected.
    selected_parts: Vec<Id>,
    selected_pins: Vec<Id>,
    behind: bool,
    back_pins: bool,
    rotate_tool: bool,
    view: View,
    fitted: bool,
    model: Option<ModelView>,
    /// Bumped for every build asked for; results of older builds are ignored.
    generation: u64,
    /// The geometry (interchange JSON, no pins) and the rotations of the last build asked for.
    built_geometry: Option<(String, Rotations)>,
    build: Build,
    notice: Option<Notice>,
    stroke: Option<draw::Stroke>,
    last_tap: Option<draw::Tap>,
    /// The part the next stroke replaces (key 4).
    redraw_target: Option<Id>,
    pan: Option<Pan>,
    touches: HashMap<i32, DVec2>,
    two_finger: Option<TwoFinger>,
    drags: Vec<pins::Drag>,
    band: Option<pins::Band>,
    pulls: Vec<inflate::Pull>,
    motion: Motion,
    /// Space is held; and whether a drag used it (then its release does not play/pause).
    space_down: bool,
    space_used: bool,
    /// Playing before a scrub paused it.
    scrub_was_playing: Option<bool>,
    /// The tracing image the host was last told to draw (compared by identity).
    image_shown: Option<std::sync::Arc<[u8]>>,
    /// The background image the host was last told to draw (compared by identity).
    background_shown: Option<std::sync::Arc<[u8]>>,
    /// A shared animation is being viewed: it plays, and nothing is changed until the user
    /// edits a copy.
    viewer: bool,
    now_ms: f64,
    prebuild_at: Option<f64>,
    /// The pins message last sent, so an unchanged one is not sent again.
    pins_sent: String,
    /// Bumped on every document change (caches key on it).
    revision: u64,
    preview: Option<(u64, Vec<Vec<Vec<DVec2>>>)>,
    /// When the metronome started running free (host ms).
    metronome_origin_ms: f64,
    /// Whether the last frame moved pins (playing or recording): frames go on.
    playing_frame: bool,
    last_error: Option<String>,
    /// A part panel slider is being dragged: its undo step is recorded.
    part_gesture: bool,
    /// A key is being dragged along the loop bar: the document before, for its undo step.
    key_drag: Option<Document>,
    /// The part panel last published (a change is told with [`Effect::Toolbar`]).
    panel_sent: Option<PartPanel>,
    /// Breathing factors last sent to worker xy, with the model generation they were for.
    breath_sent: (u64, Vec<f64>),
    /// The depth order last sent to worker z (model generation, flat pairs).
    layers_sent: (u64, Vec<f64>),
    /// The breath's own clock while no motion sets the loop: (s, host ms of the last frame).
    breath_clock: (f64, Option<f64>),
    /// Whether worker xy was last told to run the jiggle springs, for which model generation.
    jiggle_sent: (u64, bool),
    effects: Vec<Effect>,
}

impl Editor {
    pub fn new(start: Start) -> Self {
        let mut next_id = 0;
        let project = match start {
            Start::Example => Project::from_sketch(example::example_sketch()),
            Start::Empty => Project::default(),
        };
        let doc = Document::new(project, &mut next_id);
        let mut e = Editor {
            doc,
            next_id,
            history: History::default(),
            mode: Mode::Draw,
            selected_parts: Vec::new(),
            selected_pins: Vec::new(),
            behind: false,
            back_pins: false,
            rotate_tool: false,
            view: View::default(),
            fitted: false,
            model: None,
            generation: 0,
            built_geometry: None,
            build: Build::Idle,
            notice: None,
            stroke: None,
            last_tap: None,
            redraw_target: None,
            pan: None,
            touches: HashMap::new(),
            two_finger: None,
            drags: Vec::new(),
            band: None,
            pulls: Vec::new(),
            motion: Motion::default(),
            space_down: false,
            space_used: false,
            scrub_was_playing: None,
            image_shown: None,
            background_shown: None,
            viewer: false,
            now_ms: 0.0,
            // The first wake-up builds what the editor starts with.
            prebuild_at: Some(0.0),
            pins_sent: String::new(),
            revision: 0,
            preview: None,
            metronome_origin_ms: 0.0,
            playing_frame: false,
            last_error: None,
            part_gesture: false,
            key_drag: None,
            panel_sent: None,
            breath_sent: (0, Vec::new()),
            layers_sent: (0, Vec::new()),
            breath_clock: (0.0, None),
            jiggle_sent: (0, false),
            effects: Vec::new(),
        };
        e.load_motions();
        e
    }

    /// Handles one input at host time `now_ms` and says what the host should do.
    pub fn handle(&mut self, input: Input, now_ms: f64) -> Vec<Effect> {
        if now_ms.is_finite() {
            self.now_ms = now_ms;
        }
        match input {
            Input::PointerDown(d) => self.pointer_down(d),
            Input::PointerMove { id, samples } => self.pointer_move(id, &samples),
            Input::PointerUp { id } => self.pointer_end(id, false),
            Input::PointerCancel { id } => self.pointer_end(id, true),
            Input::Wheel { at, delta_y } => {
                if delta_y.is_finite() && at.is_finite() {
                    self.view.zoom_about(at, (-delta_y * 0.0015).exp());
                    self.effects.push(Effect::Redraw);
                }
            }
            Input::KeyDown {
                key,
                modifiers,
                repeat,
            } => self.key_down(&key, modifiers, repeat),
            Input::KeyUp { key } => {
                if key == " " {
                    let tap = self.space_down && !self.space_used;
                    self.space_down = false;
                    if tap {
                        self.command(Command::Play);
                    }
                }
            }
            Input::Command(c) => self.command(c),
            Input::Resize { size } => {
                if size.is_finite() && size.x > 0.0 && size.y > 0.0 {
                    self.view.size = size;
                    if !self.fitted {
                        self.fitted = true;
                        self.view.fit(self.doc.project.sketch.canvas);
                    }
                    self.effects.push(Effect::Redraw);
                }
            }
            Input::Wake => {
                if self.prebuild_at.is_some_and(|t| self.now_ms + 1.0 >= t) {
                    self.prebuild_at = None;
                    if self.mode == Mode::Draw {
                        self.rebuild_if_needed();
                    }
                }
            }
            Input::Open { name, bytes } => self.open(&name, &bytes),
            Input::TracingImage { name, bytes } => self.set_tracing_image(&name, &bytes),
            Input::BackgroundImage { name, bytes } => self.set_background_image(&name, &bytes),
            Input::ImageUnreadable { name } => self.fail(format!(
                "{name} could not be read as an image (PNG or JPEG). Nothing was changed."
            )),
            Input::Title(title) => self.set_title(title),
            Input::OpenLink(fragment) => self.open_link(&fragment),
            Input::Tempo(bpm) => {
                self.doc.project.settings.tempo_bpm = self.doc.project.settings.clamp_tempo(bpm);
                self.effects.push(Effect::Toolbar);
                self.autosave();
            }
            Input::Scrub { phase, end } => self.scrub(phase, end),
            Input::KeyTime {
                pin,
                key,
                phase,
                end,
            } => self.move_key(pin, key, phase, end),
            Input::DeleteKey { pin, key } => self.delete_key(pin, key),
            Input::LayerKeyTime {
                index,
                from,
                to,
                end,
            } => self.move_layer_key(index, from, to, end),
            Input::DeleteLayerKey { index } => self.delete_layer_key(index),
            Input::MetronomeStarted => {
                // The first click, beat one, comes right away.
                self.metronome_origin_ms = self.now_ms + 30.0;
            }
            Input::MetronomeFailed(m) => {
                self.doc.project.settings.metronome = false;
                self.fail(format!("The metronome cannot play: {m}"));
                self.effects.push(Effect::Toolbar);
            }
            Input::ModelBuilt(b) => self.model_built(b),
            Input::BuildFailed {
                generation,
                message,
            } => self.build_failed(generation, message),
            Input::SolverFailed { worker, message } => {
                let what = if worker == "z" { "depth" } else { "pose" };
                self.fail(format!(
                    "The {what} solver stopped: {message}. Your sketch is kept; switch to Draw (1) and back to try again."
                ));
            }
            Input::Xy { generation, xy } => {
                if let Some(m) = self.model.as_mut().filter(|m| m.generation == generation) {
                    if m.set_xy(&xy) {
                        self.effects.push(Effect::Redraw);
                    }
                }
            }
            Input::Z { generation, z } => {
                if let Some(m) = self.model.as_mut().filter(|m| m.generation == generation) {
                    if m.set_z(&z) {
                        self.effects.push(Effect::Redraw);
                    }
                }
            }
            Input::PinsLost { generation, ids } => self.pins_lost(generation, &ids),
            Input::Frame => self.frame(),
            Input::PartProperty {
                property,
                value,
                end,
            } => self.set_part_property(property, value, end),
        }
        self.sync_breath();
        self.sync_layers();
        self.sync_jiggle();
        let panel = self.part_panel();
        if panel != self.panel_sent {
            self.panel_sent = panel;
            self.effects.push(Effect::Toolbar);
        }
        std::mem::take(&mut self.effects)
    }

    // ------------------------------------------------------------------ document and history

    /// Starts an edit: ends drags in progress (kept — with `appends_pins`, only takes end, as
    /// the other fingers' drags go on) and records the document for undo.
    fn begin_edit(&mut self, appends_pins: bool) {
        self.part_gesture = false;
        if !self.drags.is_empty() {
            self.finish_drags(true, appends_pins);
        }
        self.history.push(self.doc.clone());
    }

    /// What follows every change of the document: what pointed into it is dropped where its
    /// target went, the change is stored, then the view follows as after a load.
    fn after_edit(&mut self) {
        let (parts, pins) = (&self.doc.part_ids, &self.doc.pin_ids);
        self.selected_parts.retain(|id| parts.contains(id));
        self.selected_pins.retain(|id| pins.contains(id));
        if self.redraw_target.is_some_and(|id| !parts.contains(&id)) {
            self.set_redraw(None);
        }
        self.autosave();
        self.after_load();
    }

    fn load_motions(&mut self) {
        let s = &self.doc.project.sketch;
        if let Err(e) = self.motion.load(&s.pins, s.loop_s) {
            self.fail(format!("The recorded motions could not be used: {e}"));
        }
    }

    fn after_load(&mut self) {
        self.revision += 1;
        self.load_motions();
        self.sync_image();
        self.effects.push(Effect::Toolbar);
        self.effects.push(Effect::Redraw);
        if self.mode == Mode::Draw {
            self.prebuild_at = Some(self.now_ms + PREBUILD_MS);
            self.effects.push(Effect::Wake {
                ms: PREBUILD_MS as u32,
            });
        } else {
            self.rebuild_if_needed();
        }
    }

    fn undo(&mut self) {
        self.step_history(false);
    }

    fn redo(&mut self) {
        self.step_history(true);
    }

    /// One step back (or forward) in the history. Mid-take, undo discards the take (that is
    /// what is being undone) and redo keeps it. Settings are the user's choices, not edits:
    /// they stay as they are.
    fn step_history(&mut self, forward: bool) {
        let possible = if forward {
            self.history.can_redo()
        } else {
            self.history.can_undo()
        };
        if !possible {
            return;
        }
        if !self.drags.is_empty() {
            self.finish_drags(forward, false);
        }
        self.part_gesture = false;
        let settings = self.doc.project.settings.clone();
        let now = self.doc.clone();
        let step = if forward {
            self.history.redo(now)
        } else {
            self.history.undo(now)
        };
        if let Some(mut d) = step {
            d.project.settings = settings;
            self.doc = d;
            self.after_edit();
        }
    }

    fn new_id(&mut self) -> Id {
        self.next_id += 1;
        self.next_id
    }

    // ------------------------------------------------------------------ messages

    fn message(&mut self, text: String, ms: u32) {
        self.effects.push(Effect::Message {
            text,
            tone: Tone::Info,
            ms,
        });
    }

    fn fail(&mut self, text: String) {
        self.last_error = Some(text.clone());
        self.effects.push(Effect::Message {
            text,
            tone: Tone::Error,
            ms: MESSAGE_MS,
        });
    }

    fn status(&mut self, text: impl Into<String>) {
        self.effects.push(Effect::Status { text: text.into() });
    }

    fn set_redraw(&mut self, target: Option<Id>) {
        self.redraw_target = target;
        let text = match target.and_then(|id| self.doc.part(id)) {
            Some(p) => format!(
                "Redraw \"{}\": draw its whole outline again (Esc cancels)",
                p.name
            ),
            None => String::new(),
        };
        self.status(text);
    }

    // ------------------------------------------------------------------ building the model

    /// Asks for a build when the geometry changed since the last one; sends the pins otherwise.
    fn rebuild_if_needed(&mut self) {
        let json = format::geometry_json(&self.doc.project.sketch);
        let rotations = self.doc.project.settings.rotations;
        if self
            .built_geometry
            .as_ref()
            .is_some_and(|(g, r)| *g == json && *r == rotations)
        {
            self.send_pins();
            return;
        }
        self.built_geometry = Some((json.clone(), rotations));
        self.generation += 1;
        self.notice = None;
        self.pins_sent.clear();
        self.pulls.clear();
        if self.doc.parts().is_empty() {
            self.model = None;
            self.build = Build::Idle;
            self.effects.push(Effect::ClearModel);
            self.effects.push(Effect::Redraw);
            return;
        }
        self.build = Build::Building;
        if self.mode != Mode::Draw {
            self.status("Inflating…");
        }
        self.effects.push(Effect::Build {
            generation: self.generation,
            sketch: json,
            full_rotations: rotations == Rotations::Full,
        });
        self.send_pins();
    }

    fn model_built(&mut self, b: BuiltModel) {
        if b.generation != self.generation {
            return;
        }
        let warnings = b.warnings.clone();
        let Some(model) = ModelView::from_built(&b) else {
            self.build_failed(
                b.generation,
                "the workers sent a damaged mesh (an internal error)".into(),
            );
            return;
        };
        self.view.centre = model.centre();
        let n = model.vertex_count();
        self.model = Some(model);
        self.build = Build::Built;
        self.pulls.clear();
        if !warnings.is_empty() {
            let text = format!(
                "Some parts were modelled with changes: {}",
                warnings.join("; ")
            );
            if self.mode == Mode::Draw {
                self.notice = Some(Notice::Warning(text));
            } else {
                self.message(text, MESSAGE_MS);
            }
        }
        self.status(format!("{n} vertices"));
        self.pins_sent.clear();
        self.send_pins();
        self.effects.push(Effect::Redraw);
    }

    fn build_failed(&mut self, generation: u64, message: String) {
        // Both workers build, so a failure may be told twice: once is enough.
        if generation != self.generation || matches!(self.build, Build::Failed(_)) {
            return;
        }
        let text = format!(
            "Could not build the model: {message}. Your sketch is kept: fix it in Draw mode (1)."
        );
        self.build = Build::Failed(text.clone());
        self.model = None;
        self.effects.push(Effect::ClearModel);
        self.status("");
        if self.mode == Mode::Draw {
            // A build ahead of time says nothing until the user asks for the model.
            self.notice = Some(Notice::Error(text));
        } else {
            self.fail(text);
        }
        self.effects.push(Effect::Redraw);
    }

    fn pins_lost(&mut self, generation: u64, ids: &[u64]) {
        if generation != self.generation || ids.is_empty() {
            return;
        }
        let before = self.doc.pins().len();
        // Their part is gone: the pins go with it. Not an undo step of its own: undoing the
        // deletion brings both back.
        self.doc.remove_pins(ids);
        let lost = before - self.doc.pins().len();
        if lost == 0 {
            return;
        }
        self.revision += 1;
        self.load_motions();
        self.selected_pins.retain(|id| !ids.contains(id));
        self.autosave();
        self.message(
            format!(
                "{lost} pin{} removed: nothing of {} is under {} any more.",
                if lost > 1 { "s were" } else { " was" },
                if lost > 1 { "their parts" } else { "its part" },
                if lost > 1 { "them" } else { "it" }
            ),
            4000,
        );
        self.send_pins();
    }

    // ------------------------------------------------------------------ modes

    fn set_mode(&mut self, mode: Mode) {
        if self.mode == mode {
            return;
        }
        if mode != Mode::Draw && self.doc.parts().is_empty() {
            self.fail("Draw something first: the canvas is empty.".into());
            self.effects.push(Effect::Toolbar);
            return;
        }
        if !self.drags.is_empty() {
            self.finish_drags(true, false);
            self.autosave();
        }
        self.mode = mode;
        self.selected_parts.clear();
        self.selected_pins.clear();
        self.pulls.clear();
        self.stroke = None;
        self.band = None;
        self.pan = None;
        if self.redraw_target.is_some() {
            self.set_redraw(None);
        }
        self.motion.restart_clock();
        if mode != Mode::Animate {
            self.motion.armed = false;
        }
        let (yaw, pitch) = if mode == Mode::Inflate {
            (view::INFLATE_YAW, view::INFLATE_PITCH)
        } else {
            (0.0, 0.0)
        };
        self.view.turn_to(yaw, pitch, self.now_ms);
        self.effects.push(Effect::Toolbar);
        self.effects.push(Effect::Redraw);
        if mode == Mode::Draw {
            return;
        }
        self.prebuild_at = None;
        self.rebuild_if_needed();
        match &self.build {
            Build::Building => self.status("Inflating…"),
            Build::Failed(text) => {
                let text = text.clone();
                self.status("");
                self.fail(text);
            }
            _ => {}
        }
        self.pins_sent.clear();
        self.send_pins();
        // What a build ahead of time found is told now that the model is asked for.
        match self.notice.take() {
            Some(Notice::Error(e)) => self.fail(e),
            Some(Notice::Warning(w)) => self.message(w, MESSAGE_MS),
            None => {}
        }
    }

    // ------------------------------------------------------------------ frames

    /// One display frame: the view's turn and, in animate mode, the motions move on by wall
    /// time with their pins' targets sent to the solver.
    fn frame(&mut self) {
        let turning = self.view.animate(self.now_ms);
        self.playing_frame = false;
        self.advance_breath_clock();
        if self.mode == Mode::Animate && self.model.is_some() {
            let moved = self
                .motion
                .tick(&mut self.doc.project.sketch.pins, self.now_ms);
            self.playing_frame = moved;
            if moved || !self.motion.shift.is_empty() {
                self.send_pins();
            }
            // A breathing part moves the model with no pin moving.
            if self.motion.is_playing() && self.breath_scales().is_some() {
                self.playing_frame = true;
            }
        }
        if turning || self.playing_frame {
            self.effects.push(Effect::Redraw);
        }
    }

    /// Whether the host should keep drawing frames (something moves on its own or under a
    /// pointer).
    pub fn wants_frames(&self) -> bool {
        self.view.is_turning()
            || !self.drags.is_empty()
            || !self.pulls.is_empty()
            || self.stroke.is_some()
            || self.playing_frame
            || (self.mode == Mode::Animate
                && self.model.is_some()
                && (self.motion.is_recording()
                    || (self.motion.is_playing()
                        && (self.motion.cycle_ms().is_some() || self.breath_scales().is_some()))))
    }

    fn scrub(&mut self, phase: f64, end: bool) {
        if end {
            if let Some(p) = self.scrub_was_playing.take() {
                self.motion.set_playing(p);
            }
            self.effects.push(Effect::Toolbar);
        } else {
            if self.scrub_was_playing.is_none() {
                self.scrub_was_playing = Some(self.motion.is_playing());
                self.motion.set_playing(false);
            }
            if phase.is_finite() {
                self.motion.seek(phase.clamp(0.0, 1.0));
            }
        }
        self.effects.push(Effect::Redraw);
    }

    // ------------------------------------------------------------------ keys and commands

    fn key_down(&mut self, key: &str, modifiers: Modifiers, repeat: bool) {
        if key == " " {
            if !repeat {
                self.space_down = true;
                self.space_used = false;
            }
            return;
        }
        if key == "Escape" && self.stroke.is_some() {
            self.stroke = None;
            self.effects.push(Effect::Redraw);
            return;
        }
        if let Some(c) = keys::command_for(key, modifiers) {
            self.command(c);
        }
    }

    /// Whether a key press is the editor's (the host then keeps it from the browser).
    pub fn is_shortcut(key: &str, modifiers: Modifiers) -> bool {
        key == " " || key == "Escape" || keys::command_for(key, modifiers).is_some()
    }

    fn command(&mut self, c: Command) {
        use Command::*;
        // A shared animation plays and can be looked at from any side; changing it starts with
        // a copy of one's own.
        let looks = matches!(
            c,
            Play | Fit
                | ResetView
                | Help
                | EditCopy
                | Share
                | Export
                | Metronome
                | PinsVisible
                | Texture
                | Shading
                | Template
                | Save
                | SaveSketch
                | Projects
                | Open
                | Deselect
                | Rotate
                | LayerFront
        );
        if self.viewer && !looks {
            self.refuse_in_viewer();
            return;
        }
        match c {
            Draw => self.set_mode(Mode::Draw),
            Inflate => self.set_mode(Mode::Inflate),
            Animate => self.set_mode(Mode::Animate),
            Redraw => {
                if self.mode != Mode::Draw {
                    self.set_mode(Mode::Draw);
                }
                if self.selected_parts.len() != 1 {
                    self.message("Select one part to redraw it.".into(), HINT_MS);
                } else {
                    self.set_redraw(self.selected_parts.first().copied());
                }
            }
            Undo => self.undo(),
            Redo => self.redo(),
            Delete => self.delete(),
            SelectAll => {
                match self.mode {
                    Mode::Draw => self.selected_parts = self.doc.part_ids.clone(),
                    Mode::Animate => self.selected_pins = self.doc.pin_ids.clone(),
                    Mode::Inflate => {}
                }
                self.effects.push(Effect::Redraw);
            }
            Deselect => {
                self.selected_parts.clear();
                self.selected_pins.clear();
                self.stroke = None;
                if self.redraw_target.is_some() {
                    self.set_redraw(None);
                }
                self.effects.push(Effect::Redraw);
            }
            Duplicate => self.duplicate_selected(),
            MirrorDuplicate => self.mirror_selected(),
            LayerUp => self.layer_or_motion(layers::LayerStep::Nearer),
            LayerDown => self.layer_or_motion(layers::LayerStep::Farther),
            LayerFront => self.layer_or_motion(layers::LayerStep::Front),
            LayerBack => self.layer_or_motion(layers::LayerStep::Back),
            Behind => {
                self.behind = !self.behind;
                self.effects.push(Effect::Toolbar);
            }
            BackPins => {
                self.back_pins = !self.back_pins;
                self.effects.push(Effect::Toolbar);
            }
            Rotate => {
                self.rotate_tool = !self.rotate_tool;
                self.effects.push(Effect::Toolbar);
            }
            ResetPose => {
                if self.doc.pins().is_empty() {
                    self.effects.push(Effect::ResetPose);
                } else {
                    self.begin_edit(false);
                    for p in &mut self.doc.project.sketch.pins {
                        p.to = Some(p.at);
                    }
                    self.after_edit();
                    self.send_pins();
                }
            }
            NewProject => {
                if self.is_blank() {
                    return;
                }
                self.set_mode(Mode::Draw);
                self.begin_edit(false);
                self.doc.project.sketch.parts.clear();
                self.doc.project.sketch.pins.clear();
                self.doc.part_ids.clear();
                self.doc.pin_ids.clear();
                self.doc.project.title.clear();
                self.doc.project.tracing_image = None;
                self.doc.project.background_image = None;
                self.after_edit();
                self.start_fresh_entry();
                self.message(
                    "Started over. Ctrl+Z brings the previous work back.".into(),
                    5000,
                );
            }
            Fit => {
                self.view.fit(self.doc.project.sketch.canvas);
                self.effects.push(Effect::Redraw);
            }
            ResetView => {
                self.view.stop_turning();
                self.view.yaw = 0.0;
                self.view.pitch = 0.0;
                self.view.fit(self.doc.project.sketch.canvas);
                self.effects.push(Effect::Redraw);
            }
            Open => self.effects.push(Effect::OpenFileDialog),
            Save => self.save_project(),
            SaveSketch => self.save_sketch(),
            Share => self.share(),
            Export => self.effects.push(Effect::ExportDialog),
            EditCopy => self.edit_copy(),
            Projects => self.effects.push(Effect::ShowProjects),
            Image => self.effects.push(Effect::OpenImageDialog),
            Background => self.effects.push(Effect::OpenBackgroundDialog),
            RemoveBackground => self.remove_background(),
            Texture => {
                let s = &self.doc.project.settings;
                if !s.texture && self.doc.project.tracing_image.is_none() {
                    self.message(
                        "Add a tracing image (Image…) to texture the model with it.".into(),
                        HINT_MS,
                    );
                    return;
                }
                self.toggle_look(|s| &mut s.texture);
                if self.mode == Mode::Draw {
                    let on = self.doc.project.settings.texture;
                    let text = format!(
                        "Texture {}: it shows in Inflate (2) and Animate (3).",
                        if on { "on" } else { "off" }
                    );
                    self.message(text, HINT_MS);
                }
            }
            Shading => self.toggle_look(|s| &mut s.shading),
            Template => self.toggle_look(|s| &mut s.show_template),
            Help => self.effects.push(Effect::ToggleHelp),
            Record => {
                if self.mode != Mode::Animate {
                    self.message("Recording is in Animate mode (3).".into(), HINT_MS);
                } else {
                    self.motion.armed = !self.motion.armed;
                    self.effects.push(Effect::Toolbar);
                }
            }
            Play => {
                let on = !self.motion.is_playing();
                self.motion.set_playing(on);
                self.effects.push(Effect::Toolbar);
                self.effects.push(Effect::Redraw);
            }
            PinsVisible => {
                let s = &mut self.doc.project.settings;
                s.show_pins = !s.show_pins;
                self.effects.push(Effect::Toolbar);
                self.effects.push(Effect::Redraw);
                self.autosave();
            }
            RecordMode => {
                let s = &mut self.doc.project.settings;
                s.record_mode = next_record_mode(s.record_mode);
                let text = record_mode_hint(s.record_mode).to_string();
                self.effects.push(Effect::Toolbar);
                self.autosave();
                self.message(text, HINT_MS);
            }
            OffsetLater => self.motion_edit(|m, ids, _| m.timeline.offset(ids, 1)),
            OffsetEarlier => self.motion_edit(|m, ids, _| m.timeline.offset(ids, -1)),
            Faster => self.motion_edit(|m, ids, _| m.timeline.change_speed(ids, 1)),
            Slower => self.motion_edit(|m, ids, _| m.timeline.change_speed(ids, -1)),
            TurnLeft => self.motion_edit(|m, ids, _| {
                m.timeline
                    .rotate_scale(ids, -std::f64::consts::PI / 12.0, 1.0)
            }),
            TurnRight => self.motion_edit(|m, ids, _| {
                m.timeline
                    .rotate_scale(ids, std::f64::consts::PI / 12.0, 1.0)
            }),
            Shrink => self.motion_edit(|m, ids, _| m.timeline.rotate_scale(ids, 0.0, 1.0 / 1.1)),
            Grow => self.motion_edit(|m, ids, _| m.timeline.rotate_scale(ids, 0.0, 1.1)),
            Metronome => {
                let s = &mut self.doc.project.settings;
                s.metronome = !s.metronome;
                let on = s.metronome;
                self.metronome_origin_ms = self.now_ms + 30.0;
                self.effects.push(Effect::Metronome { on });
                self.effects.push(Effect::Toolbar);
                self.autosave();
            }
            CopyMotion => self.copy_motion(),
            PasteMotion => self.paste_motion(),
            Rotations => self.toggle_rotations(),
            AddKey => self.add_keys(),
            KeysOrMotion => self.keys_or_motion(),
            ParentPins => self.parent_pins(),
            // Outside Animate, Shift+PgUp/PgDn move parts in depth as PgUp/PgDn do.
            LayerKeyFront if self.mode != Mode::Animate => {
                self.layer_or_motion(layers::LayerStep::Nearer)
            }
            LayerKeyBehind if self.mode != Mode::Animate => {
                self.layer_or_motion(layers::LayerStep::Farther)
            }
            LayerKeyFront => self.add_layer_key(layer_keys::Pass::InFront),
            LayerKeyBehind => self.add_layer_key(layer_keys::Pass::Behind),
            LayerKeySwap => self.add_layer_key(layer_keys::Pass::Either),
        }
    }

    /// A look (texture, shading, template): a choice, not an edit — no undo step, but kept
    /// with the work.
    fn toggle_look(
        &mut self,
        flag: impl FnOnce(&mut crate::formats::project::Settings) -> &mut bool,
    ) {
        let f = flag(&mut self.doc.project.settings);
        *f = !*f;
        self.effects.push(Effect::Toolbar);
        self.effects.push(Effect::Redraw);
        self.autosave();
    }

    fn layer_or_motion(&mut self, step: layers::LayerStep) {
        use layers::LayerStep::*;
        match (self.mode, step) {
            (Mode::Animate, Nearer) => self.motion_edit(|m, ids, pins| {
                for &i in ids {
                    let n = pins[i].motion.as_ref().map_or(0, |t| t.len());
                    m.timeline.offset(&[i], (n as f64 / 8.0).round() as i64);
                }
            }),
            (Mode::Animate, Farther) => self.motion_edit(|m, ids, pins| {
                for &i in ids {
                    let n = pins[i].motion.as_ref().map_or(0, |t| t.len());
                    m.timeline.offset(&[i], -(n as f64 / 8.0).round() as i64);
                }
            }),
            (Mode::Animate, Front) => {
                self.motion.rewind();
                self.effects.push(Effect::Redraw);
            }
            (Mode::Draw, _) => self.move_layers(step),
            _ => {}
        }
    }

    // ------------------------------------------------------------------ what the host reads

    pub fn mode(&self) -> Mode {
        self.mode
    }

    pub fn document(&self) -> &Document {
        &self.doc
    }

    pub fn project(&self) -> &Project {
        &self.doc.project
    }

    /// The document as a sketch file (autosave, save, tests).
    pub fn document_json(&self) -> String {
        self.doc.sketch_json()
    }

    pub fn view(&self) -> &View {
        &self.view
    }

    /// The drawing area (canvas px).
    pub fn canvas_size(&self) -> DVec2 {
        self.doc.project.sketch.canvas
    }

    pub fn model(&self) -> Option<&ModelView> {
        self.model.as_ref()
    }

    pub fn history(&self) -> &History {
        &self.history
    }

    pub fn last_error(&self) -> Option<&str> {
        self.last_error.as_deref()
    }

    pub fn generation(&self) -> u64 {
        self.generation
    }

    pub fn selected_parts(&self) -> Vec<usize> {
        let mut v: Vec<usize> = self
            .selected_parts
            .iter()
            .filter_map(|&id| self.doc.part_index(id))
            .collect();
        v.sort_unstable();
        v
    }

    pub fn selected_pins(&self) -> Vec<usize> {
        let mut v: Vec<usize> = self
            .selected_pins
            .iter()
            .filter_map(|&id| self.doc.pin_index(id))
            .collect();
        v.sort_unstable();
        v
    }

    /// Part names of the pulls in progress (inflate mode).
    pub fn pull_parts(&self) -> Vec<Option<String>> {
        self.pulls
            .iter()
            .map(|p| {
                self.model
                    .as_ref()
                    .and_then(|m| m.part_of_face(p.face))
                    .map(str::to_string)
            })
            .collect()
    }

    pub fn redraw_target(&self) -> Option<usize> {
        self.redraw_target.and_then(|id| self.doc.part_index(id))
    }

    /// The model is drawn opaque (inflate, animate) or hidden under the strokes (draw).
    pub fn mesh_alpha(&self) -> f32 {
        if self.mode == Mode::Draw {
            0.0
        } else {
            1.0
        }
    }

    /// Where the tracing image goes (clip-space rectangle x0, y0, x1, y1 of the drawing area)
    /// and how opaque it is (shown to trace over in draw mode only), if one is loaded.
    pub fn image_placement(&self) -> Option<([f32; 4], f32)> {
        self.doc.project.tracing_image.as_ref()?;
        let a = self.view.clip_from_canvas(DVec2::ZERO);
        let b = self.view.clip_from_canvas(self.doc.project.sketch.canvas);
        let shown = self.mode == Mode::Draw && self.doc.project.settings.show_template;
        let opacity = if shown { 0.45 } else { 0.0 };
        Some(([a.x as f32, a.y as f32, b.x as f32, b.y as f32], opacity))
    }

    /// Where the background image goes (clip-space rectangle of the drawing area, like the
    /// tracing image), if there is one: behind the model and the sketch in every mode.
    pub fn background_placement(&self) -> Option<[f32; 4]> {
        self.doc.project.background_image.as_ref()?;
        let a = self.view.clip_from_canvas(DVec2::ZERO);
        let b = self.view.clip_from_canvas(self.doc.project.sketch.canvas);
        Some([a.x as f32, a.y as f32, b.x as f32, b.y as f32])
    }

    /// How the model's surface is drawn: textured with the tracing image (only when there is
    /// one; its uv is the rest xy over the canvas, see [`crate::formats::texture`]) and lit.
    pub fn surface_style(&self) -> SurfaceStyle {
        let s = &self.doc.project.settings;
        SurfaceStyle {
            texture: s.texture && self.doc.project.tracing_image.is_some(),
            shading: s.shading,
        }
    }

    pub fn toolbar(&self) -> Toolbar {
        let s = &self.doc.project.settings;
        Toolbar {
            mode: self.mode,
            behind: self.behind,
            back_pins: self.back_pins,
            rotate: self.rotate_tool,
            record: self.motion.armed || self.motion.is_recording(),
            playing: self.motion.is_playing(),
            record_mode: match s.record_mode {
                RecordMode::Overwrite => "overwrite",
                RecordMode::Average => "average",
                RecordMode::TimeScaled => "time-scaled",
            },
            record_mode_hint: record_mode_hint(s.record_mode),
            metronome: s.metronome,
            bpm: s.tempo_bpm,
            show_pins: s.show_pins,
            texture: s.texture,
            shading: s.shading,
            show_template: s.show_template,
            full_rotations: s.rotations == Rotations::Full,
            has_image: self.doc.project.tracing_image.is_some(),
            has_background: self.doc.project.background_image.is_some(),
            can_undo: self.history.can_undo(),
            can_redo: self.history.can_redo(),
            viewer: self.viewer,
            title: self.doc.project.title.clone(),
            part: self.part_panel(),
        }
    }

    /// The loop's state for the loop bar and the tests.
    pub fn motion_state(&self) -> MotionState {
        let t = &self.motion.timeline;
        MotionState {
            armed: self.motion.armed,
            recording: self.motion.is_recording(),
            playing: self.motion.is_playing(),
            cycle_ms: self.motion.cycle_ms(),
            phase: t.phase(),
            master: t.master(),
            show_pins: self.doc.project.settings.show_pins,
            mode: self.toolbar().record_mode,
            time_ms: t.time_s() * 1000.0,
            beats: self.motion.cycle_ms().map(|c| {
                if self.doc.project.settings.metronome {
                    next_beat(0.0, Some(c / 1000.0), self.doc.project.settings.tempo_bpm).of
                } else {
                    16
                }
            }),
            metronome: self.doc.project.settings.metronome,
            keys: self.key_marks(),
            layers: self.layer_marks(),
        }
    }

    /// The metronome's clock now: `(clock_ms, cycle_ms, bpm)` — the master clock and cycle once
    /// a loop exists, else its own free-running clock — or `None` while it should be silent
    /// (off, not animating, or paused on a loop).
    pub fn metronome_clock(&self, now_ms: f64) -> Option<(f64, Option<f64>, f64)> {
        let s = &self.doc.project.settings;
        let cycle = self.motion.cycle_ms();
        let active = s.metronome
            && self.mode == Mode::Animate
            && (self.motion.is_recording() || cycle.is_none() || self.motion.is_playing());
        if !active {
            return None;
        }
        let clock = match cycle {
            Some(_) => self.motion.clock_ms(now_ms),
            None => now_ms - self.metronome_origin_ms,
        };
        Some((clock, cycle, s.tempo_bpm))
    }

    /// From now to the nearest beat of the free-running metronome (s; negative if it just
    /// passed), for a take that starts the loop; `None` without one.
    fn free_beat_offset_s(&self) -> Option<f64> {
        let s = &self.doc.project.settings;
        if !s.metronome || self.motion.cycle_ms().is_some() {
            return None;
        }
        let period = 60_000.0 / s.tempo_bpm;
        let since = (self.now_ms - self.metronome_origin_ms).rem_euclid(period);
        let ms = if since < period / 2.0 {
            -since
        } else {
            period - since
        };
        Some(ms / 1000.0)
    }

    /// What is drawn over the model this frame.
    pub fn overlay(&mut self) -> Overlay {
        let mut o = Overlay::default();
        match self.mode {
            Mode::Draw => self.draw_overlay(&mut o),
            Mode::Animate => self.pins_overlay(&mut o),
            Mode::Inflate => {}
        }
        o
    }

    /// The merging stretches of every part's closing segment (cached until the next edit).
    fn merging_stretches(&mut self) -> &[Vec<Vec<DVec2>>] {
        if self
            .preview
            .as_ref()
            .is_none_or(|(r, _)| *r != self.revision)
        {
            let s = preview::merging_stretches(self.doc.parts());
            self.preview = Some((self.revision, s));
        }
        self.preview.as_ref().map_or(&[], |(_, s)| s.as_slice())
    }
}

/// The toolbar's state.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Toolbar {
    pub mode: Mode,
    pub behind: bool,
    pub back_pins: bool,
    pub rotate: bool,
    /// Record is armed or a take is in progress.
    pub record: bool,
    pub playing: bool,
    pub record_mode: &'static str,
    pub record_mode_hint: &'static str,
    pub metronome: bool,
    pub bpm: f64,
    pub show_pins: bool,
    pub texture: bool,
    pub shading: bool,
    pub show_template: bool,
    /// Posing with full 3D rotations (out of the image plane) rather than about the view axis.
    pub full_rotations: bool,
    /// The project has a tracing image (texture can be on) / a background image (it can be
    /// removed).
    pub has_image: bool,
    pub has_background: bool,
    pub can_undo: bool,
    pub can_redo: bool,
    /// A shared animation is being viewed (the page shows "Edit a copy").
    pub viewer: bool,
    pub title: String,
    /// The part panel (Draw mode, parts selected).
    pub part: Option<PartPanel>,
}

/// How the renderer draws the model's surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct SurfaceStyle {
    pub texture: bool,
    pub shading: bool,
}

/// The loop's state.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct MotionState {
    pub armed: bool,
    pub recording: bool,
    pub playing: bool,
    pub cycle_ms: Option<f64>,
    pub phase: f64,
    pub master: Option<usize>,
    pub show_pins: bool,
    pub mode: &'static str,
    pub time_ms: f64,
    /// Divisions of the loop (arrow keys on the loop bar step by one): the metronome's beats
    /// per loop when it is on, else 16; `None` without a loop.
    pub beats: Option<u32>,
    /// The metronome is on (the loop bar shows its beats).
    pub metronome: bool,
    /// The selected pins' keys.
    pub keys: Vec<KeyMark>,
    /// Every layer key (spans of the loop with a depth order of their own).
    pub layers: Vec<layer_keys::LayerMark>,
}

fn record_mode_hint(m: RecordMode) -> &'static str {
    match m {
        RecordMode::Overwrite => {
            "Recording overwrites: a new motion takes the master loop's length, in step with it."
        }
        RecordMode::Average => {
            "Recording averages: going round again blends each loop into the last (¾ new)."
        }
        RecordMode::TimeScaled => {
            "Recording keeps its own length and is played stretched to the master loop."
        }
    }
}

fn next_record_mode(m: RecordMode) -> RecordMode {
    match m {
        RecordMode::Overwrite => RecordMode::Average,
        RecordMode::Average => RecordMode::TimeScaled,
        RecordMode::TimeScaled => RecordMode::Overwrite,
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}
