//! What the editor is told (pointer, keyboard, commands, the workers' results) and what it asks
//! its host to do in return. The host — the page, or a test — only translates: it never decides.
//!
//! Spaces: pointer positions are **screen** px, the CSS pixels of the drawing canvas with the
//! origin at its top-left corner; the editor turns them into canvas px with its view. Times are
//! milliseconds on the host's monotonic clock (`performance.now()` in the page).

use super::command::Command;
use glam::DVec2;
use serde::Serialize;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PointerKind {
    Mouse,
    Pen,
    Touch,
}

/// Which button pressed: the primary (left, a pen tip, a finger), the middle or the secondary
/// (right, a pen's barrel button).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Button {
    Primary,
    Middle,
    Secondary,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Modifiers {
    pub shift: bool,
    /// Ctrl, or ⌘ on a Mac.
    pub ctrl: bool,
    pub alt: bool,
}

/// One position of a moving pointer (coalesced events give several per move).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointerSample {
    /// Screen px.
    pub at: DVec2,
    /// 0–1; 0 when the device reports none.
    pub pressure: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct PointerDown {
    pub id: i32,
    pub at: DVec2,
    pub button: Button,
    pub kind: PointerKind,
    pub pressure: f64,
    pub modifiers: Modifiers,
}

/// The model the workers built, as the page received it (model space px).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BuiltModel {
    pub generation: u64,
    /// Rest positions, x y z per vertex.
    pub positions: Vec<f32>,
    /// Three vertex indices per face.
    pub indices: Vec<u32>,
    /// Per face: index into `parts`.
    pub face_part: Vec<u32>,
    /// Per face: 0 front, 1 back.
    pub face_side: Vec<u8>,
    pub parts: Vec<String>,
    pub warnings: Vec<String>,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    PointerDown(PointerDown),
    PointerMove {
        id: i32,
        samples: Vec<PointerSample>,
    },
    PointerUp {
        id: i32,
    },
    /// The system took the pointer (a palm, a gesture): what it was doing is dropped.
    PointerCancel {
        id: i32,
    },
    /// A wheel turn at a screen point; `delta_y` in CSS px (positive scrolls down: zooms out).
    Wheel {
        at: DVec2,
        delta_y: f64,
    },
    /// A key went down (`key` as `KeyboardEvent.key`). `repeat`: held down, auto-repeating.
    KeyDown {
        key: String,
        modifiers: Modifiers,
        repeat: bool,
    },
    KeyUp {
        key: String,
    },
    /// A toolbar button or menu item.
    Command(Command),
    /// The canvas's size in CSS px.
    Resize {
        size: DVec2,
    },
    /// A timer the editor asked for ([`Effect::Wake`]) went off.
    Wake,
    /// A display frame is about to be drawn.
    Frame,
    /// A file the user chose to open (a project, a sketch, or the reference app's `.zip`).
    Open {
        name: String,
        bytes: Vec<u8>,
    },
    /// An image file to trace over (PNG or JPEG bytes): kept in the project.
    TracingImage {
        name: String,
        bytes: Vec<u8>,
    },
    /// An image file to show behind the model and the sketch (PNG or JPEG bytes): kept in the
    /// project.
    BackgroundImage {
        name: String,
        bytes: Vec<u8>,
    },
    /// The host could not decode the project's image for drawing.
    ImageUnreadable {
        name: String,
    },
    /// The project's title as the user typed it.
    Title(String),
    /// A share link's fragment (what follows `#`): the shared animation opens in the viewer.
    OpenLink(String),
    /// The metronome's tempo field changed (bpm).
    Tempo(f64),
    /// A part panel slider moved the selected parts' thickness or stiffness to `value`;
    /// `end` when the slider is let go (one undo step per gesture).
    PartProperty {
        property: super::PartProperty,
        value: f64,
        end: bool,
    },
    /// The loop bar was pressed or dragged to this phase (0–1); `end` when released.
    Scrub {
        phase: f64,
        end: bool,
    },
    /// A key on the loop bar dragged to `phase` (0..1); `end` when let go.
    KeyTime {
        pin: usize,
        key: usize,
        phase: f64,
        end: bool,
    },
    /// A key on the loop bar deleted.
    DeleteKey {
        pin: usize,
        key: usize,
    },
    /// A layer key's span on the loop bar dragged: its start and/or end to phases (0..1);
    /// `end` when let go.
    LayerKeyTime {
        index: usize,
        from: Option<f64>,
        to: Option<f64>,
        end: bool,
    },
    /// A layer key on the loop bar deleted.
    DeleteLayerKey {
        index: usize,
    },
    /// The metronome's audio is running now: its free-running beats count from here.
    MetronomeStarted,
    /// The host could not start the metronome's audio.
    MetronomeFailed(String),
    ModelBuilt(BuiltModel),
    /// A build failed; `message` says why.
    BuildFailed {
        generation: u64,
        message: String,
    },
    /// A solver step failed in a worker ("xy" or "z").
    SolverFailed {
        worker: String,
        message: String,
    },
    /// The xy worker's newest positions (px, x y per vertex).
    Xy {
        generation: u64,
        xy: Vec<f32>,
    },
    /// The z worker's newest depths (px, into the screen).
    Z {
        generation: u64,
        z: Vec<f32>,
    },
    /// The xy worker found no surface for these pins on the settled model (their part is gone):
    /// they are removed.
    PinsLost {
        generation: u64,
        ids: Vec<u64>,
    },
}

/// How a message is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Tone {
    Info,
    Error,
}

/// What the host is asked to do.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "camelCase")]
pub enum Effect {
    /// Build the model of `sketch` (interchange JSON, pins left out) in the workers, posed with
    /// full 3D rotations or rotations about the view axis (the project's `settings.rotations`).
    Build {
        generation: u64,
        sketch: String,
        #[serde(rename = "fullRotations")]
        full_rotations: bool,
    },
    /// There is nothing to model: drop what is shown.
    ClearModel,
    /// The pins and pulls the xy worker holds now (JSON, see `solver::pin_set::PinsMessage`).
    Pins {
        generation: u64,
        pins: String,
    },
    /// Breathing: each part's rest-shape factor now (one per part, in depth order; empty: all
    /// at rest size), for worker xy (which hands them to worker z with each xy).
    PartScales {
        generation: u64,
        scales: Vec<f64>,
    },
    /// Layer keys: the depth order now, for worker z, as `[front, behind, slack, …]` (model
    /// part indices; empty: the drawn order). See `solver::layer_order::LayerOrder::from_flat`.
    LayerOrder {
        generation: u64,
        pairs: Vec<f64>,
    },
    /// Jiggle: whether worker xy runs the jiggling parts' springs (Animate playing) or holds
    /// them at rest.
    Jiggle {
        generation: u64,
        active: bool,
    },
    /// Back to the rest pose.
    ResetPose,
    /// Draw a frame.
    Redraw,
    Message {
        text: String,
        tone: Tone,
        ms: u32,
    },
    Status {
        text: String,
    },
    /// The document changed: store it (`Editor::project_bytes`). `fresh`: it is another piece
    /// of work from now on (opened, started over, a copy of a shared one), so it goes into an
    /// entry of its own and the one before is kept.
    Autosave {
        fresh: bool,
    },
    /// The tracing image changed: draw `Editor::tracing_image` (or none).
    TracingImage,
    /// The background image changed: draw `Editor::background_image` (or none).
    BackgroundImage,
    /// A share link was made: `fragment` goes after `#` in the page's address.
    Share {
        fragment: String,
        notes: Vec<String>,
    },
    /// Show the list of stored projects.
    ShowProjects,
    /// Open the Export dialog (the page bakes `Editor::project_bytes` in its export worker).
    ExportDialog,
    /// The toolbar's state changed (`Editor::toolbar`).
    Toolbar,
    OpenFileDialog,
    OpenImageDialog,
    OpenBackgroundDialog,
    /// Offer a file to download.
    Download {
        name: String,
        mime: String,
        text: String,
    },
    ToggleHelp,
    /// Start or stop the metronome's audio.
    Metronome {
        on: bool,
    },
    /// Call back with [`Input::Wake`] after `ms`.
    Wake {
        ms: u32,
    },
}

impl BuiltModel {
    /// The arrays the page receives for `model` (what a worker sends after a build).
    pub fn from_model(generation: u64, model: &crate::mesh::Model, warnings: Vec<String>) -> Self {
        BuiltModel {
            generation,
            positions: model
                .positions
                .iter()
                .flat_map(|p| p.as_vec3().to_array())
                .collect(),
            indices: model.faces.iter().flatten().copied().collect(),
            face_part: model
                .face_surface
                .iter()
                .map(|&s| model.surfaces.get(s as usize).map_or(0, |s| s.part as u32))
                .collect(),
            face_side: model
                .face_surface
                .iter()
                .map(|&s| {
                    u8::from(
                        model
                            .surfaces
                            .get(s as usize)
                            .is_some_and(|s| s.side == crate::sketch::Side::Back),
                    )
                })
                .collect(),
            parts: model.parts.iter().map(|p| p.name.clone()).collect(),
            warnings,
        }
    }
}
