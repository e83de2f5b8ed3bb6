//! The sketch interchange format, version 1 (`"format": "monster-mash-sketch"`): parse with
//! whole-file validation and write back losslessly.

use super::{PartStroke, PinSpec, Side, Sketch};
use crate::animation::keys::{self, Key, KeysError};
use crate::animation::layer_keys::{self, LayerKey, LayerKeyError};
use crate::animation::played::{self, ParentError};
use crate::animation::{Track, TrackError};
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::fmt;

pub const FORMAT_NAME: &str = "monster-mash-sketch";
pub const FORMAT_VERSION: u64 = 1;

/// Why a file was rejected as a whole.
#[derive(Debug, Clone, PartialEq)]
pub enum FormatError {
    /// Not JSON, or JSON of the wrong shape.
    Parse(String),
    /// `format` is missing or names another format.
    UnknownFormat(String),
    UnknownVersion(u64),
    /// A number that is NaN or infinite (or too large to represent).
    NonFinite(String),
    /// A pin's recorded motion cannot be played (empty, too long, non-finite, bad speed).
    Motion {
        pin: usize,
        error: TrackError,
    },
    /// A pin's keys cannot be played.
    Keys {
        pin: usize,
        error: KeysError,
    },
    /// A pin's parent is missing or makes a loop.
    Parent(ParentError),
    /// The layer keys name missing parts, bad times, or are too many.
    LayerKeys(LayerKeyError),
    /// A part's breathing is not `{ "amplitude": 0–0.3, "beats": 1–32 }` (the message says
    /// what is wrong).
    Breathing {
        part: usize,
        why: String,
    },
    /// A part's jiggle is not `{ "stiffness": 0–1, "damping": 0.05–1 }`.
    Jiggle {
        part: usize,
        name: String,
        why: String,
    },
}

impl fmt::Display for FormatError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FormatError::Parse(m) => write!(f, "the sketch file could not be read: {m}"),
            FormatError::UnknownFormat(m) => write!(
                f,
                "not a Monster Mash sketch: \"format\" is {m}, expected \"{FORMAT_NAME}\""
            ),
            FormatError::UnknownVersion(v) => write!(
                f,
                "sketch format version {v} is not supported (this build reads version {FORMAT_VERSION})"
            ),
            FormatError::NonFinite(at) => write!(f, "the sketch holds a non-finite number at {at}"),
            FormatError::Motion { pin, error } => {
                write!(f, "its recorded motions are damaged (pin {pin}: {error})")
            }
            FormatError::Keys { pin, error } => {
                write!(f, "its key poses are damaged (pin {pin}: {error})")
            }
            FormatError::Parent(e) => write!(f, "its pins' parents cannot be played: {e}"),
            FormatError::LayerKeys(e) => write!(f, "its depth-order keys cannot be played: {e}"),
            FormatError::Breathing { part, why } => {
                write!(f, "part {part}'s breathing cannot be used: {why}")
            }
            FormatError::Jiggle { part, name, why } => {
                write!(f, "part {part} (\"{name}\")'s jiggle cannot be used: {why}")
            }
        }
    }
}

impl std::error::Error for FormatError {}

#[derive(Serialize, Deserialize)]
struct FileCanvas {
    width: f64,
    height: f64,
}

#[derive(Serialize, Deserialize)]
struct FilePart {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    name: Option<String>,
    points: Vec<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    inflation: Option<f64>,
    /// This app's addition: how rigid the part is when posed (default 1). Other readers ignore it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    stiffness: Option<f64>,
    /// This app's addition: pen pressure per point (0–1). Other readers ignore it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pressures: Option<Vec<f64>>,
    /// This app's addition: `{ "amplitude": 0–0.3, "beats": n }`, the part's rest shape
    /// breathing with the loop (see [`super::breathing`]). Other readers ignore it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    breathing: Option<serde_json::Value>,
    /// This app's addition: `{ "stiffness": 0–1, "damping": 0.05–1 }`, the part lagging its
    /// host as a damped spring (see [`super::jiggle`]). Other readers ignore it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    jiggle: Option<serde_json::Value>,
}

#[derive(Serialize, Deserialize)]
struct FilePin {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    name: Option<String>,
    at: [f64; 2],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    to: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    side: Option<Side>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    part: Option<String>,
    /// This app's addition: the pin's recorded looping motion. Other readers ignore it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    motion: Option<Track>,
    /// This app's addition: key poses, `[{"t": s, "to": [x, y]}]`. Other readers ignore it.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    keys: Vec<Key>,
    /// This app's addition: the index of the pin whose motion this one rides on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    parent: Option<usize>,
}

#[derive(Serialize, Deserialize)]
struct FileSketch {
    format: String,
    version: u64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    canvas: Option<FileCanvas>,
    parts: Vec<FilePart>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pins: Vec<FilePin>,
    /// This app's addition: the loop's length (s) when keys alone play.
    #[serde(rename = "loop", default, skip_serializing_if = "Option::is_none")]
    loop_s: Option<f64>,
    /// This app's addition: spans of the loop in which a part is kept in front of another,
    /// `[{"front": name, "behind": name, "from": s, "to": s}]`. Other readers ignore it.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    layer_keys: Vec<LayerKey>,
}

/// The shortest loop a file may give (s): one 60 Hz sample.
pub const MIN_LOOP_S: f64 = 1.0 / 60.0;

/// Default drawing area when a file names none (px).
pub const DEFAULT_CANVAS: DVec2 = DVec2::new(1000.0, 800.0);

fn finite(v: [f64; 2], at: impl FnOnce() -> String) -> Result<DVec2, FormatError> {
    if v[0].is_finite() && v[1].is_finite() {
        Ok(DVec2::new(v[0], v[1]))
    } else {
        Err(FormatError::NonFinite(at()))
    }
}

/// Parses a sketch file. The format and version are checked before the body, so a file of another
/// kind is named as such rather than as a shape error. What was mended on the way (see
/// [`parse_with_notes`]) is dropped.
pub fn parse(text: &str) -> Result<Sketch, FormatError> {
    parse_with_notes(text).map(|(s, _)| s)
}

/// Parses a sketch file and says what was mended so that it opens: a part name used twice is
/// made unique (a model with two parts of one name could not be told apart), and pen pressures
/// that do not match their points are dropped. Everything else that is wrong refuses the file
/// as a whole with a reason.
pub fn parse_with_notes(text: &str) -> Result<(Sketch, Vec<String>), FormatError> {
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| {
        let m = e.to_string();
        if m.contains("number out of range") {
            FormatError::NonFinite(format!(
                "{} (a number too large to represent)",
                m.replace("number out of range at ", "")
            ))
        } else {
            FormatError::Parse(m)
        }
    })?;
    from_value(value)
}

/// [`parse_with_notes`] of an already parsed JSON value (a project file embeds a sketch).
pub fn from_value(value: serde_json::Value) -> Result<(Sketch, Vec<String>), FormatError> {
    match value.get("format").and_then(|f| f.as_str()) {
        Some(FORMAT_NAME) => {}
        Some(other) => return Err(FormatError::UnknownFormat(format!("\"{other}\""))),
        None => return Err(FormatError::UnknownFormat("missing".into())),
    }
    match value.get("version").and_then(|v| v.as_u64()) {
        Some(FORMAT_VERSION) => {}
        Some(v) => return Err(FormatError::UnknownVersion(v)),
        None => {
            return Err(FormatError::Parse(
                "\"version\" must be a positive integer".into(),
            ))
        }
    }
    let file: FileSketch =
        serde_json::from_value(value).map_err(|e| FormatError::Parse(e.to_string()))?;
    let mut notes = Vec::new();
    let canvas = match file.canvas {
        Some(c) => finite([c.width, c.height], || "canvas".into())?,
        None => DEFAULT_CANVAS,
    };
    let mut parts = Vec::with_capacity(file.parts.len());
    let mut seen = std::collections::HashSet::new();
    let given: std::collections::HashSet<String> =
        file.parts.iter().filter_map(|p| p.name.clone()).collect();
    for (i, p) in file.parts.into_iter().enumerate() {
        let mut name = p.name.unwrap_or_else(|| format!("part-{i}"));
        if seen.contains(&name) {
            let mut k = 2;
            while seen.contains(&format!("{name}-{k}")) || given.contains(&format!("{name}-{k}")) {
                k += 1;
            }
            let unique = format!("{name}-{k}");
            notes.push(format!(
                "two parts were named \"{name}\"; part {i} is now called \"{unique}\""
            ));
            name = unique;
        }
        seen.insert(name.clone());
        let points = p
            .points
            .iter()
            .enumerate()
            .map(|(k, &q)| finite(q, || format!("parts[{i}].points[{k}]")))
            .collect::<Result<Vec<_>, _>>()?;
        let inflation = p.inflation.unwrap_or(1.0);
        if !inflation.is_finite() {
            return Err(FormatError::NonFinite(format!("parts[{i}].inflation")));
        }
        let stiffness = match p.stiffness {
            None => 1.0,
            Some(k) if !k.is_finite() => {
                return Err(FormatError::NonFinite(format!("parts[{i}].stiffness")))
            }
            Some(k) => {
                let (lo, hi) = super::limits::STIFFNESS_RANGE;
                let kept = k.clamp(lo, hi);
                if kept != k {
                    notes.push(format!(
                        "the stiffness {k} of part {i} (\"{name}\") was brought to {kept} (allowed: {lo}–{hi})"
                    ));
                }
                kept
            }
        };
        let pressures = match p.pressures {
            Some(v)
                if v.len() == points.len()
                    && v.iter().all(|x| x.is_finite() && (0.0..=1.0).contains(x)) =>
            {
                Some(v)
            }
            Some(_) => {
                notes.push(format!(
                    "the pen pressures of part {i} (\"{name}\") do not match its points and were left out"
                ));
                None
            }
            None => None,
        };
        // Missing or null: the part does not breathe; anything else must be right.
        let breathing = match p.breathing {
            None | Some(serde_json::Value::Null) => None,
            Some(v) => Some(
                super::breathing::Breathing::from_json(&v)
                    .map_err(|why| FormatError::Breathing { part: i, why })?,
            ),
        };
        let jiggle =
            match p.jiggle {
                None | Some(serde_json::Value::Null) => None,
                Some(v) => Some(super::jiggle::Jiggle::from_json(&v).map_err(|why| {
                    FormatError::Jiggle {
                        part: i,
                        name: name.clone(),
                        why,
                    }
                })?),
            };
        parts.push(PartStroke {
            name,
            points,
            inflation,
            stiffness,
            pressures,
            breathing,
            jiggle,
        });
    }
    let pins = file
        .pins
        .into_iter()
        .enumerate()
        .map(|(i, p)| {
            if let Some(m) = &p.motion {
                m.validate()
                    .map_err(|error| FormatError::Motion { pin: i, error })?;
            }
            keys::validate(&p.keys).map_err(|error| FormatError::Keys { pin: i, error })?;
            Ok(PinSpec {
                name: p.name,
                at: finite(p.at, || format!("pins[{i}].at"))?,
                to: p
                    .to
                    .map(|t| finite(t, || format!("pins[{i}].to")))
                    .transpose()?,
                side: p.side.unwrap_or(Side::Front),
                part: p.part,
                motion: p.motion.map(|mut m| {
                    m.offset = m.offset.rem_euclid(m.len() as i64);
                    m
                }),
                keys: keys::normalized(&p.keys),
                parent: p.parent,
            })
        })
        .collect::<Result<Vec<_>, FormatError>>()?;
    played::validate_parents(&pins).map_err(FormatError::Parent)?;
    if let Some(l) = file.loop_s {
        if !(l.is_finite() && (MIN_LOOP_S..=keys::MAX_KEY_S).contains(&l)) {
            return Err(FormatError::Parse(format!(
                "\"loop\" is {l} s; a loop lasts from {MIN_LOOP_S:.3} to {} s",
                keys::MAX_KEY_S
            )));
        }
    }
    let names: Vec<&str> = parts.iter().map(|p| p.name.as_str()).collect();
    layer_keys::validate(&file.layer_keys, &names).map_err(FormatError::LayerKeys)?;
    let sketch = Sketch {
        canvas,
        parts,
        pins,
        loop_s: file.loop_s.map(keys::snap_s),
        layer_keys: file.layer_keys.iter().map(layer_keys::snapped).collect(),
    };
    super::limits::check(&sketch).map_err(|e| FormatError::Parse(e.to_string()))?;
    Ok((sketch, notes))
}

fn file_of(sketch: &Sketch) -> FileSketch {
    FileSketch {
        format: FORMAT_NAME.into(),
        version: FORMAT_VERSION,
        canvas: Some(FileCanvas {
            width: sketch.canvas.x,
            height: sketch.canvas.y,
        }),
        parts: sketch
            .parts
            .iter()
            .map(|p| FilePart {
                name: Some(p.name.clone()),
                points: p.points.iter().map(|q| [q.x, q.y]).collect(),
                inflation: (p.inflation != 1.0).then_some(p.inflation),
                stiffness: (p.stiffness != 1.0).then_some(p.stiffness),
                pressures: p.pressures.clone(),
                breathing: p.breathing.map(|b| b.to_json()),
                jiggle: p.jiggle.map(|j| j.to_json()),
            })
            .collect(),
        pins: sketch
            .pins
            .iter()
            .map(|p| FilePin {
                name: p.name.clone(),
                at: [p.at.x, p.at.y],
                to: p.to.map(|t| [t.x, t.y]),
                side: (p.side == Side::Back).then_some(Side::Back),
                part: p.part.clone(),
                motion: p.motion.clone(),
                keys: p.keys.clone(),
                parent: p.parent,
            })
            .collect(),
        loop_s: sketch.loop_s,
        layer_keys: sketch.layer_keys.clone(),
    }
}

/// Writes a sketch in the interchange format (compact JSON), everything the app keeps included.
pub fn to_json(sketch: &Sketch) -> String {
    serde_json::to_string(&file_of(sketch)).unwrap_or_default()
}

/// [`to_json`] as a JSON value (for files that embed a sketch).
pub fn to_value(sketch: &Sketch) -> serde_json::Value {
    serde_json::to_value(file_of(sketch)).unwrap_or_default()
}

/// The sketch without pins: what the model is built from (pins never change the mesh).
pub fn geometry_json(sketch: &Sketch) -> String {
    let mut file = file_of(sketch);
    file.pins.clear();
    file.layer_keys.clear();
    for p in &mut file.parts {
        p.pressures = None;
    }
    serde_json::to_string(&file).unwrap_or_default()
}
