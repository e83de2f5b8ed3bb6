//! A project: everything one piece of work holds — the sketch (parts with pen pressures, pins with
//! their motions), the images under it, the settings it was made with and its title. The editor
//! edits a [`Project`]; files, autosave and share links read and write it.

use crate::animation::metronome::BPM_RANGE;
use crate::animation::RecordMode;
use crate::sketch::format::DEFAULT_CANVAS;
use crate::sketch::Sketch;
use std::sync::Arc;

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
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            tempo_bpm: DEFAULT_BPM,
            metronome: false,
            record_mode: RecordMode::Overwrite,
            show_pins: true,
            rotations: Rotations::Planar,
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
