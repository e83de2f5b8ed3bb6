//! The sketch interchange format, version 1 (`"format": "monster-mash-sketch"`): parse with
//! whole-file validation and write back losslessly.

use super::{PartStroke, PinSpec, Side, Sketch};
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
    /// Two parts share a name.
    DuplicateName(String),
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
            FormatError::DuplicateName(n) => {
                write!(f, "two parts are named \"{n}\"; part names must be unique")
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
}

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
/// kind is named as such rather than as a shape error.
pub fn parse(text: &str) -> Result<Sketch, FormatError> {
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| {
        let m = e.to_string();
        if m.contains("number out of range") {
            FormatError::NonFinite(m)
        } else {
            FormatError::Parse(m)
        }
    })?;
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
    let canvas = match file.canvas {
        Some(c) => finite([c.width, c.height], || "canvas".into())?,
        None => DEFAULT_CANVAS,
    };
    let mut parts = Vec::with_capacity(file.parts.len());
    let mut seen = std::collections::HashSet::new();
    for (i, p) in file.parts.into_iter().enumerate() {
        let name = p.name.unwrap_or_else(|| format!("part-{i}"));
        if !seen.insert(name.clone()) {
            return Err(FormatError::DuplicateName(name));
        }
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
        parts.push(PartStroke {
            name,
            points,
            inflation,
        });
    }
    let pins = file
        .pins
        .into_iter()
        .enumerate()
        .map(|(i, p)| {
            Ok(PinSpec {
                name: p.name,
                at: finite(p.at, || format!("pins[{i}].at"))?,
                to: p
                    .to
                    .map(|t| finite(t, || format!("pins[{i}].to")))
                    .transpose()?,
                side: p.side.unwrap_or(Side::Front),
                part: p.part,
            })
        })
        .collect::<Result<Vec<_>, FormatError>>()?;
    Ok(Sketch {
        canvas,
        parts,
        pins,
    })
}

/// Writes a sketch in the interchange format (compact JSON).
pub fn to_json(sketch: &Sketch) -> String {
    let file = FileSketch {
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
            })
            .collect(),
    };
    serde_json::to_string(&file).unwrap_or_default()
}
