//! The sketch layer: what the user drew, independent of how (strokes, depth order, pins), the
//! interchange format, and stroke clean-up into outlines with merging boundaries.
//!
//! All coordinates are canvas pixels: x right, y down, origin top-left.

pub mod breathing;
pub mod cleanup;
pub mod crossing;
pub mod format;
pub mod jiggle;
pub mod limits;
pub mod merge;

use crate::animation::layer_keys::LayerKey;
use crate::animation::{Key, Track};
use glam::DVec2;

/// Which of a part's two surfaces: the one facing the viewer or the one facing away.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    Front,
    Back,
}

impl Side {
    pub fn name(self) -> &'static str {
        match self {
            Side::Front => "front",
            Side::Back => "back",
        }
    }
    pub fn other(self) -> Side {
        match self {
            Side::Front => Side::Back,
            Side::Back => Side::Front,
        }
    }
}

/// One drawn part. `points` is the stroke as drawn (canvas px); the stroke is closed by a straight
/// segment from its last point back to its first.
#[derive(Debug, Clone, PartialEq)]
pub struct PartStroke {
    pub name: String,
    pub points: Vec<DVec2>,
    /// Thickness factor (1 = the default inflation).
    pub inflation: f64,
    /// How strongly the part keeps its shape when posed (1 = the default; 10 nearly rigid,
    /// 0.1 soft): its ARAP energy is multiplied by this. Kept within
    /// [`limits::STIFFNESS_RANGE`].
    pub stiffness: f64,
    /// Pen pressure (0–1) per point, for strokes drawn with a pen; the modeling ignores it.
    pub pressures: Option<Vec<f64>>,
    /// The part's rest shape swelling and shrinking with the loop (see [`breathing`]); `None`:
    /// it does not breathe.
    pub breathing: Option<breathing::Breathing>,
    /// The part lagging and overshooting its host as a damped spring (see [`jiggle`]);
    /// `None`: it follows its host exactly.
    pub jiggle: Option<jiggle::Jiggle>,
}

impl PartStroke {
    /// A part with the default inflation and stiffness, no pressures, no breathing and no jiggle.
    pub fn new(name: impl Into<String>, points: Vec<DVec2>) -> Self {
        PartStroke {
            name: name.into(),
            points,
            inflation: 1.0,
            stiffness: 1.0,
            pressures: None,
            breathing: None,
            jiggle: None,
        }
    }
}

/// A control pin as the interchange format states it (canvas px).
#[derive(Debug, Clone, PartialEq)]
pub struct PinSpec {
    pub name: Option<String>,
    /// Where the user pressed on the settled model.
    pub at: DVec2,
    /// Where the pin is dragged to (xy; depth stays free).
    pub to: Option<DVec2>,
    /// Bind to the back-most surface under `at` instead of the front-most.
    pub side: Side,
    /// Bind to this part's surface rather than whichever is front-most.
    pub part: Option<String>,
    /// A recorded looping motion of the pin's target (canvas px at 60 samples per second).
    pub motion: Option<Track>,
    /// Key poses (played when there is no recorded motion; see [`crate::animation::keys`]).
    pub keys: Vec<Key>,
    /// The pin whose motion this one rides on (an index into the sketch's pins; see
    /// [`crate::animation::played`]).
    pub parent: Option<usize>,
}

impl PinSpec {
    /// A pin bound at `at` (front side, any part), held where it is bound.
    pub fn at(at: DVec2) -> Self {
        PinSpec {
            name: None,
            at,
            to: None,
            side: Side::Front,
            part: None,
            motion: None,
            keys: Vec::new(),
            parent: None,
        }
    }
}

/// A whole drawing: parts listed back to front (index 0 is the farthest from the viewer).
#[derive(Debug, Clone, PartialEq)]
pub struct Sketch {
    /// The drawing area the user saw (px). Points may lie outside it.
    pub canvas: DVec2,
    pub parts: Vec<PartStroke>,
    pub pins: Vec<PinSpec>,
    /// The loop's length (s) when no motion is recorded and keys alone play; `None`: as long as
    /// the keys need ([`crate::animation::keys::loop_s`]). A recorded master motion overrides it.
    pub loop_s: Option<f64>,
    /// Spans of the loop in which one part is kept in front of another against the drawn order
    /// (see [`crate::animation::layer_keys`]).
    pub layer_keys: Vec<LayerKey>,
}

impl Sketch {
    /// The same sketch scaled about the origin by `s` (canvas and pins too).
    pub fn scaled(&self, s: f64) -> Sketch {
        let mut out = self.clone();
        out.canvas *= s;
        for p in &mut out.parts {
            for q in &mut p.points {
                *q *= s;
            }
        }
        for pin in &mut out.pins {
            pin.at *= s;
            pin.to = pin.to.map(|t| t * s);
            if let Some(m) = &mut pin.motion {
                for q in &mut m.samples {
                    q[0] *= s;
                    q[1] *= s;
                }
            }
            for k in &mut pin.keys {
                k.to = [k.to[0] * s, k.to[1] * s];
            }
        }
        out
    }
}
