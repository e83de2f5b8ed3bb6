//! A project: everything one piece of work holds — the sketch (parts with pen pressures, pins with
//! their motions), the images under it, the settings it was made with and its title. The editor
//! edits a [`Project`]; files, autosave and share links read and write it.
//!
//! The project file (`.mmproj`, [`save`] / [`open`]) is JSON: `{"format": "monster-mash-project",
//! "version": 1, "title", "settings", "sketch", "tracing_image", "background_image"}`, the sketch in
//! the interchange format and each image as `{"mime", "data"}` with the bytes in standard base64.
//! JSON rather than a zip of parts: one reader for everything (the interchange sketch is already
//! JSON), readable and diffable by hand, and the images it carries are already compressed, so a
//! container would save only base64's third. `version` is the major version: a writer adds fields
//! without raising it, and a reader ignores fields it does not know; a file of a newer major
//! version is refused with a message saying so. [`open`] also takes a bare interchange sketch and
//! the reference app's `.zip` project, told apart by their content, not their name.

use crate::animation::metronome::BPM_RANGE;
use crate::animation::RecordMode;
use crate::sketch::format::{self, FormatError, DEFAULT_CANVAS};
use crate::sketch::Sketch;
use base64::Engine;
use serde::Serialize;
use serde_json::{Map, Value};
use std::fmt;
use std::sync::Arc;

use super::reference_project::{self, ReferenceError};

/// Tempo when none is set (beats per minute).
pub const DEFAULT_BPM: f64 = 100.0;

/// An encoded image as the user gave it (PNG or JPEG bytes): kept as bytes, decoded only by
/// whoever draws it. Shared, so undo snapshots do not copy it.
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    /// `image/png` or `image/jpeg`.
    pub mime: String,
    pub bytes: Arc<[u8]>,
}

/// How pins rotate the surface around them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Rotations {
    /// About the view axis only (the paper's ARAP-L default).
    #[default]
    Planar,
    /// Full 3D rotations (out-of-plane posing, paper Fig. 7).
    Full,
}

/// What the user chose while working, kept with the work.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Metronome tempo, within [`BPM_RANGE`].
    pub tempo_bpm: f64,
    /// The metronome clicks in animate mode.
    pub metronome: bool,
    pub record_mode: RecordMode,
    /// Pins and trajectories shown.
    pub show_pins: bool,
    pub rotations: Rotations,
    /// How the work was last looked at; `None` fits the canvas to the window.
    pub view: Option<View>,
    /// The model is textured with the tracing image (x-ray projection) in Inflate and Animate.
    pub texture: bool,
    /// The model is lit; off, it shows its flat colour or texture (the reference's "Enable
    /// shading").
    pub shading: bool,
    /// The tracing image is shown over the canvas while drawing (the reference's "Show
    /// template image").
    pub show_template: bool,
}

/// The view the user last had: the 2D fit of the canvas in the page and the turn of the 3D view.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// CSS px per canvas px.
    pub scale: f64,
    /// Where the canvas origin is drawn, in CSS px from the drawing area's top-left.
    pub ox: f64,
    pub oy: f64,
    /// Turn about the vertical axis, then the horizontal one (radians).
    pub yaw: f64,
    pub pitch: f64,
}

impl View {
    /// The first field that is not a finite number, by name.
    pub fn non_finite(&self) -> Option<&'static str> {
        [
            ("scale", self.scale),
            ("ox", self.ox),
            ("oy", self.oy),
            ("yaw", self.yaw),
            ("pitch", self.pitch),
        ]
        .into_iter()
        .find(|(_, v)| !v.is_finite())
        .map(|(k, _)| k)
    }
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            tempo_bpm: DEFAULT_BPM,
            metronome: false,
            record_mode: RecordMode::Overwrite,
            show_pins: true,
            rotations: Rotations::Planar,
            view: None,
            texture: false,
            shading: true,
            show_template: true,
        }
    }
}

impl Settings {
    /// `bpm` brought into the tempo range (a non-finite value keeps the current tempo).
    pub fn clamp_tempo(&self, bpm: f64) -> f64 {
        if bpm.is_finite() {
            bpm.clamp(*BPM_RANGE.start(), *BPM_RANGE.end())
        } else {
            self.tempo_bpm
        }
    }
}

/// One piece of work.
#[derive(Debug, Clone, PartialEq)]
pub struct Project {
    pub title: String,
    pub sketch: Sketch,
    pub settings: Settings,
    /// The image to trace over (and to texture with), fitted to the canvas.
    pub tracing_image: Option<Image>,
    /// An image behind the model in Inflate and Animate.
    pub background_image: Option<Image>,
}

impl Default for Project {
    fn default() -> Self {
        Project {
            title: String::new(),
            sketch: Sketch {
                canvas: DEFAULT_CANVAS,
                parts: Vec::new(),
                pins: Vec::new(),
                loop_s: None,
                layer_keys: Vec::new(),
            },
            settings: Settings::default(),
            tracing_image: None,
            background_image: None,
        }
    }
}

impl Project {
    /// A project holding `sketch` with default settings and no images.
    pub fn from_sketch(sketch: Sketch) -> Self {
        Project {
            sketch,
            ..Default::default()
        }
    }
}

impl Project {
    /// Where the first number that is not finite is (NaN or infinite values cannot be written:
    /// JSON has no spelling for them and a share link no code).
    pub fn non_finite(&self) -> Option<String> {
        let ok2 = |v: glam::DVec2| v.is_finite();
        let s = &self.sketch;
        if !ok2(s.canvas) {
            return Some("sketch.canvas".into());
        }
        for (i, p) in s.parts.iter().enumerate() {
            if let Some(k) = p.points.iter().position(|q| !ok2(*q)) {
                return Some(format!("parts[{i}].points[{k}]"));
            }
            if !p.inflation.is_finite() {
                return Some(format!("parts[{i}].inflation"));
            }
            if !p.stiffness.is_finite() {
                return Some(format!("parts[{i}].stiffness"));
            }
            if let Some(k) = p
                .pressures
                .as_ref()
                .and_then(|v| v.iter().position(|x| !x.is_finite()))
            {
                return Some(format!("parts[{i}].pressures[{k}]"));
            }
        }
        for (i, p) in s.pins.iter().enumerate() {
            if !ok2(p.at) || !p.to.is_none_or(ok2) {
                return Some(format!("pins[{i}]"));
            }
            if let Some(k) = p.motion.as_ref().and_then(|m| {
                m.samples
                    .iter()
                    .position(|q| !(q[0].is_finite() && q[1].is_finite()))
            }) {
                return Some(format!("pins[{i}].motion.samples[{k}]"));
            }
        }
        if !self.settings.tempo_bpm.is_finite() {
            return Some("settings.tempo_bpm".into());
        }
        if let Some(k) = self.settings.view.as_ref().and_then(View::non_finite) {
            return Some(format!("settings.view.{k}"));
        }
        None
    }
}

/// `"format"` of a project file.
pub const PROJECT_FORMAT: &str = "monster-mash-project";
/// The major version this build writes and the newest it reads.
pub const PROJECT_VERSION: u64 = 1;
/// The largest file [`open`] reads (bytes): far above any drawing, below what a tab can hold
/// twice over while parsing.
pub const MAX_FILE_BYTES: usize = 256 << 20;
/// The largest image a project keeps (bytes).
pub const MAX_IMAGE_BYTES: usize = 32 << 20;

const PNG_MAGIC: &[u8] = b"\x89PNG\r\n\x1a\n";
const JPEG_MAGIC: &[u8] = b"\xFF\xD8\xFF";

/// Why an image cannot be kept.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ImageError {
    /// The bytes are neither PNG nor JPEG.
    NotPngOrJpeg,
    /// The stated MIME type is not what the bytes are.
    MimeMismatch {
        stated: String,
        found: &'static str,
    },
    TooLarge {
        bytes: usize,
    },
}

impl fmt::Display for ImageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ImageError::NotPngOrJpeg => write!(f, "it is not a PNG or JPEG image"),
            ImageError::MimeMismatch { stated, found } => {
                write!(f, "it says it is {stated:?} but holds {found}")
            }
            ImageError::TooLarge { bytes } => write!(
                f,
                "it is {} MB, more than the {} MB allowed",
                bytes >> 20,
                MAX_IMAGE_BYTES >> 20
            ),
        }
    }
}

impl std::error::Error for ImageError {}

impl Image {
    /// The MIME type the bytes are, by their signature (only PNG and JPEG are kept: the page
    /// hands the bytes to the browser's decoder under this type, so it must be an image type).
    pub fn sniff(bytes: &[u8]) -> Option<&'static str> {
        if bytes.starts_with(PNG_MAGIC) {
            Some("image/png")
        } else if bytes.starts_with(JPEG_MAGIC) {
            Some("image/jpeg")
        } else {
            None
        }
    }

    /// An image from its encoded bytes, its MIME type taken from the content.
    pub fn from_bytes(bytes: &[u8]) -> Result<Image, ImageError> {
        if bytes.len() > MAX_IMAGE_BYTES {
            return Err(ImageError::TooLarge { bytes: bytes.len() });
        }
        let mime = Image::sniff(bytes).ok_or(ImageError::NotPngOrJpeg)?;
        Ok(Image {
            mime: mime.into(),
            bytes: bytes.into(),
        })
    }

    /// [`Image::from_bytes`], also checking that the bytes are what `mime` says.
    pub fn with_mime(mime: &str, bytes: &[u8]) -> Result<Image, ImageError> {
        let image = Image::from_bytes(bytes)?;
        if image.mime != mime {
            return Err(ImageError::MimeMismatch {
                stated: mime.into(),
                found: Image::sniff(bytes).unwrap_or("something else"),
            });
        }
        Ok(image)
    }
}

/// Why a file did not open (nothing of the current work is touched).
#[derive(Debug, Clone, PartialEq)]
pub enum ProjectError {
    /// More than [`MAX_FILE_BYTES`].
    TooLarge { bytes: usize },
    /// Neither JSON text nor a zip archive.
    NotAProject,
    /// Not JSON, or JSON of the wrong shape.
    Parse(String),
    /// JSON naming another format.
    UnknownFormat(String),
    /// Written by a newer version of the app.
    NewerVersion(u64),
    /// The embedded sketch (or the sketch file) was refused.
    Sketch(FormatError),
    /// The reference app's project was refused.
    Reference(ReferenceError),
    /// The project holds a number that cannot be saved (where).
    NonFinite(String),
}

impl fmt::Display for ProjectError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ProjectError::TooLarge { bytes } => write!(
                f,
                "the file is {} MB, more than the {} MB a project may be",
                bytes >> 20,
                MAX_FILE_BYTES >> 20
            ),
            ProjectError::NotAProject => write!(
                f,
                "this is not a Monster Mash project, sketch or reference .zip project"
            ),
            ProjectError::Parse(m) => write!(f, "the project file could not be read: {m}"),
            ProjectError::UnknownFormat(m) => write!(
                f,
                "not a Monster Mash project or sketch: \"format\" is {m}, expected \"{PROJECT_FORMAT}\" or \"{}\"",
                format::FORMAT_NAME
            ),
            ProjectError::NewerVersion(v) => write!(
                f,
                "this project was saved by a newer version of Monster Mash (project format {v}; \
                 this version reads up to {PROJECT_VERSION}): update the app to open it"
            ),
            ProjectError::Sketch(e) => write!(f, "{e}"),
            ProjectError::Reference(e) => write!(f, "{e}"),
            ProjectError::NonFinite(at) => {
                write!(f, "the project holds a number that is not finite at {at}")
            }
        }
    }
}

impl std::error::Error for ProjectError {}

#[derive(Serialize)]
struct FileImage<'a> {
    mime: &'a str,
    data: String,
}

#[derive(Serialize)]
struct FileView {
    scale: f64,
    ox: f64,
    oy: f64,
    yaw: f64,
    pitch: f64,
}

#[derive(Serialize)]
struct FileSettings {
    tempo_bpm: f64,
    metronome: bool,
    record_mode: &'static str,
    show_pins: bool,
    rotations: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    view: Option<FileView>,
    texture: bool,
    shading: bool,
    show_template: bool,
}

#[derive(Serialize)]
struct FileProject<'a> {
    format: &'static str,
    version: u64,
    title: &'a str,
    settings: FileSettings,
    sketch: Value,
    #[serde(skip_serializing_if = "Option::is_none")]
    tracing_image: Option<FileImage<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    background_image: Option<FileImage<'a>>,
}

/// The names [`RecordMode`] has in files (and share links), in code order.
pub const RECORD_MODES: [(RecordMode, &str); 3] = [
    (RecordMode::Overwrite, "overwrite"),
    (RecordMode::Average, "average"),
    (RecordMode::TimeScaled, "time_scaled"),
];

fn record_mode_name(m: RecordMode) -> &'static str {
    RECORD_MODES
        .iter()
        .find(|(k, _)| *k == m)
        .map_or("overwrite", |(_, n)| n)
}

fn file_image(image: &Option<Image>) -> Option<FileImage<'_>> {
    image.as_ref().map(|i| FileImage {
        mime: &i.mime,
        data: base64::engine::general_purpose::STANDARD.encode(&i.bytes),
    })
}

/// Writes a project file (UTF-8 JSON). Saving what [`open`] returned gives the same bytes.
pub fn save(project: &Project) -> Result<Vec<u8>, ProjectError> {
    if let Some(at) = project.non_finite() {
        return Err(ProjectError::NonFinite(at));
    }
    let s = &project.settings;
    let file = FileProject {
        format: PROJECT_FORMAT,
        version: PROJECT_VERSION,
        title: &project.title,
        settings: FileSettings {
            tempo_bpm: s.tempo_bpm,
            metronome: s.metronome,
            record_mode: record_mode_name(s.record_mode),
            show_pins: s.show_pins,
            rotations: match s.rotations {
                Rotations::Planar => "planar",
                Rotations::Full => "full",
            },
            view: s.view.map(|v| FileView {
                scale: v.scale,
                ox: v.ox,
                oy: v.oy,
                yaw: v.yaw,
                pitch: v.pitch,
            }),
            texture: s.texture,
            shading: s.shading,
            show_template: s.show_template,
        },
        sketch: format::to_value(&project.sketch),
        tracing_image: file_image(&project.tracing_image),
        background_image: file_image(&project.background_image),
    };
    serde_json::to_vec(&file).map_err(|e| ProjectError::Parse(e.to_string()))
}

/// Whether `bytes` begin like a zip archive (a local file header or an empty archive's end
/// record).
pub fn is_zip(bytes: &[u8]) -> bool {
    bytes.starts_with(b"PK\x03\x04") || bytes.starts_with(b"PK\x05\x06")
}

/// Opens a project file, an interchange sketch file or the reference app's `.zip` project,
/// whichever `bytes` hold. The notes say what was mended or left out on the way (a damaged image,
/// a setting out of range, a duplicate part name); anything that would lose the drawing itself
/// refuses the file as a whole.
pub fn open(bytes: &[u8]) -> Result<(Project, Vec<String>), ProjectError> {
    if bytes.len() > MAX_FILE_BYTES {
        return Err(ProjectError::TooLarge { bytes: bytes.len() });
    }
    if is_zip(bytes) {
        return reference_project::import(bytes).map_err(ProjectError::Reference);
    }
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let text = std::str::from_utf8(bytes).map_err(|_| ProjectError::NotAProject)?;
    let value: Value = serde_json::from_str(text).map_err(|e| {
        let m = e.to_string();
        if m.contains("number out of range") {
            ProjectError::Parse(format!("a number is too large ({m})"))
        } else if text.trim_start().starts_with(['{', '[']) {
            ProjectError::Parse(m)
        } else {
            ProjectError::NotAProject
        }
    })?;
    match value.get("format").and_then(Value::as_str) {
        Some(PROJECT_FORMAT) => {}
        Some(format::FORMAT_NAME) => {
            let (sketch, notes) = format::from_value(value).map_err(ProjectError::Sketch)?;
            return Ok((Project::from_sketch(sketch), notes));
        }
        Some(other) => return Err(ProjectError::UnknownFormat(format!("\"{other}\""))),
        None => return Err(ProjectError::UnknownFormat("missing".into())),
    }
    let Value::Object(mut file) = value else {
        return Err(ProjectError::NotAProject);
    };
    match file.get("version").and_then(Value::as_u64) {
        Some(v) if v > PROJECT_VERSION => return Err(ProjectError::NewerVersion(v)),
        Some(v) if v >= 1 => {}
        _ => {
            return Err(ProjectError::Parse(
                "\"version\" must be a positive integer".into(),
            ))
        }
    }
    let sketch = file
        .remove("sketch")
        .ok_or_else(|| ProjectError::Parse("it holds no \"sketch\"".into()))?;
    let (sketch, mut notes) = format::from_value(sketch).map_err(ProjectError::Sketch)?;
    let title = match file.get("title") {
        None => String::new(),
        Some(Value::String(t)) => t.clone(),
        Some(_) => {
            notes.push("the title is not text and was left out".into());
            String::new()
        }
    };
    let settings = match file.get("settings") {
        None => Settings::default(),
        Some(Value::Object(m)) => read_settings(m, &mut notes),
        Some(_) => {
            notes.push("the settings could not be read; the defaults are used".into());
            Settings::default()
        }
    };
    let tracing_image = read_image(file.get("tracing_image"), "tracing image", &mut notes);
    let background_image = read_image(file.get("background_image"), "background image", &mut notes);
    Ok((
        Project {
            title,
            sketch,
            settings,
            tracing_image,
            background_image,
        },
        notes,
    ))
}

fn read_settings(m: &Map<String, Value>, notes: &mut Vec<String>) -> Settings {
    let mut s = Settings::default();
    let mut unreadable = |key: &str| {
        notes.push(format!(
            "the setting \"{key}\" could not be read; the default is used"
        ))
    };
    let flag = |key: &str, default: bool, unreadable: &mut dyn FnMut(&str)| match m.get(key) {
        None => default,
        Some(Value::Bool(b)) => *b,
        Some(_) => {
            unreadable(key);
            default
        }
    };
    s.metronome = flag("metronome", s.metronome, &mut unreadable);
    s.show_pins = flag("show_pins", s.show_pins, &mut unreadable);
    s.texture = flag("texture", s.texture, &mut unreadable);
    s.shading = flag("shading", s.shading, &mut unreadable);
    s.show_template = flag("show_template", s.show_template, &mut unreadable);
    match m.get("tempo_bpm").map(Value::as_f64) {
        None => {}
        Some(Some(bpm)) => s.tempo_bpm = s.clamp_tempo(bpm),
        Some(None) => unreadable("tempo_bpm"),
    }
    match m.get("record_mode").map(Value::as_str) {
        None => {}
        Some(Some(name)) => match RECORD_MODES.iter().find(|(_, n)| *n == name) {
            Some((mode, _)) => s.record_mode = *mode,
            None => unreadable("record_mode"),
        },
        Some(None) => unreadable("record_mode"),
    }
    match m.get("rotations").map(Value::as_str) {
        None => {}
        Some(Some("planar")) => s.rotations = Rotations::Planar,
        Some(Some("full")) => s.rotations = Rotations::Full,
        Some(_) => unreadable("rotations"),
    }
    if let Some(v) = m.get("view") {
        let field = |k: &str| v.get(k).and_then(Value::as_f64);
        match (
            field("scale"),
            field("ox"),
            field("oy"),
            field("yaw"),
            field("pitch"),
        ) {
            (Some(scale), Some(ox), Some(oy), Some(yaw), Some(pitch)) if scale > 0.0 => {
                s.view = Some(View {
                    scale,
                    ox,
                    oy,
                    yaw,
                    pitch,
                })
            }
            _ => unreadable("view"),
        }
    }
    s
}

fn read_image(v: Option<&Value>, what: &str, notes: &mut Vec<String>) -> Option<Image> {
    let v = v?;
    if v.is_null() {
        return None;
    }
    let mime = v.get("mime").and_then(Value::as_str).unwrap_or("");
    let data = v.get("data").and_then(Value::as_str).unwrap_or("");
    if data.len() / 4 * 3 > MAX_IMAGE_BYTES + 3 {
        notes.push(format!(
            "the {what} was left out: it is more than the {} MB allowed",
            MAX_IMAGE_BYTES >> 20
        ));
        return None;
    }
    let result = base64::engine::general_purpose::STANDARD
        .decode(data)
        .map_err(|e| format!("its data is not base64 ({e})"))
        .and_then(|bytes| Image::with_mime(mime, &bytes).map_err(|e| e.to_string()));
    match result {
        Ok(image) => Some(image),
        Err(why) => {
            notes.push(format!("the {what} was left out: {why}"));
            None
        }
    }
}
