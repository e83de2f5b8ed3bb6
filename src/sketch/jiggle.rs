//! Jiggle (secondary motion the paper's artists asked for): a part that lags and overshoots
//! the host that carries it, so ears, tails, antennae and bellies wobble after the motion.
//!
//! The field `parts[].jiggle = { "stiffness": s, "damping": d }` describes a damped spring
//! (see [`crate::solver::jiggle`] for what it moves and how):
//! - `stiffness` from 0 (floppy) to 1 (stiff), the spring's **natural frequency** on a log
//!   scale from [`FREQUENCY_HZ`]`.0` to [`FREQUENCY_HZ`]`.1`: `f = 1 Hz · 12^s`. Log, because a
//!   wobble twice as fast looks "one step stiffer" at any speed.
//! - `damping` from 0.05 (rings for many wobbles) to 1 (critically damped: it catches up
//!   without overshooting), the **damping ratio** ζ.
//!
//! The spring is `x'' = −ω² (x − h) − 2ζω x'` with ω = 2πf: its damping acts on the part's own
//! velocity, so a host moving steadily at speed v leaves the part `2ζ v / ω` behind, and a host
//! that stops makes it swing past (for ζ < 1) and settle.
//!
//! Units: stiffness and damping are pure numbers; frequencies in Hz, ω in rad/s.

use std::f64::consts::TAU;

/// Stiffnesses allowed (0 = the slowest spring, 1 = the fastest).
pub const STIFFNESS_RANGE: (f64, f64) = (0.0, 1.0);
/// Damping ratios allowed (1 = critically damped, no overshoot).
pub const DAMPING_RANGE: (f64, f64) = (0.05, 1.0);
/// The natural frequencies (Hz) stiffness 0 and 1 stand for.
pub const FREQUENCY_HZ: (f64, f64) = (1.0, 12.0);

/// A part's jiggle: how stiff its spring is and how quickly its wobble dies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jiggle {
    /// 0–1 ([`STIFFNESS_RANGE`]): the spring's natural frequency on a log scale.
    pub stiffness: f64,
    /// 0.05–1 ([`DAMPING_RANGE`]): the damping ratio.
    pub damping: f64,
}

impl Jiggle {
    /// A jiggle within the ranges, or why not (a message naming the bad value).
    pub fn new(stiffness: f64, damping: f64) -> Result<Jiggle, String> {
        let (lo, hi) = STIFFNESS_RANGE;
        if !stiffness.is_finite() || !(lo..=hi).contains(&stiffness) {
            return Err(format!(
                "the jiggle stiffness must be a number from {lo} (floppy) to {hi} (stiff), not \
                 {stiffness}"
            ));
        }
        let (dlo, dhi) = DAMPING_RANGE;
        if !damping.is_finite() || !(dlo..=dhi).contains(&damping) {
            return Err(format!(
                "the jiggle damping must be a number from {dlo} (rings long) to {dhi} (no \
                 overshoot), not {damping}"
            ));
        }
        Ok(Jiggle { stiffness, damping })
    }

    /// Reads `{ "stiffness": s, "damping": d }` (both required), with a message for anything
    /// else.
    pub fn from_json(value: &serde_json::Value) -> Result<Jiggle, String> {
        let Some(map) = value.as_object() else {
            return Err(format!(
                "jiggle must be an object {{\"stiffness\": 0–1, \"damping\": 0.05–1}}, not {value}"
            ));
        };
        if let Some(k) = map.keys().find(|k| *k != "stiffness" && *k != "damping") {
            return Err(format!(
                "jiggle has an unknown field \"{k}\" (it takes \"stiffness\" and \"damping\")"
            ));
        }
        let number = |key: &str, range: &str| match map.get(key) {
            Some(v) => v
                .as_f64()
                .ok_or_else(|| format!("the jiggle {key} must be a number from {range}, not {v}")),
            None => Err(format!("jiggle needs a \"{key}\" ({range})")),
        };
        let stiffness = number("stiffness", "0 to 1")?;
        let damping = number("damping", "0.05 to 1")?;
        Jiggle::new(stiffness, damping)
    }

    /// As the file writes it.
    pub fn to_json(self) -> serde_json::Value {
        serde_json::json!({ "stiffness": self.stiffness, "damping": self.damping })
    }

    /// The spring's natural frequency (Hz).
    pub fn frequency_hz(self) -> f64 {
        let (lo, hi) = FREQUENCY_HZ;
        lo * (hi / lo).powf(self.stiffness.clamp(0.0, 1.0))
    }

    /// The spring's angular frequency ω (rad/s).
    pub fn omega(self) -> f64 {
        TAU * self.frequency_hz()
    }
}
