//! Breathing (paper §5's suggestion for secondary motion): a part whose rest shape swells and
//! shrinks periodically, so a character breathes even when no pin moves.
//!
//! The field `parts[].breathing = { "amplitude": a, "beats": n }` states the **volume**
//! amplitude: the part's rest shape is scaled in x, y and depth by
//! `s(t) = (1 + a·sin(2π t / T))^(1/3)`, so its rest volume is `V₀·(1 + a·sin(2π t / T))` —
//! "breathing changes the part's volume by its amplitude". (Scaling each axis by `1 + a·sin`
//! would swing the volume by about 3a; scaling only xy, as planar ARAP alone would, by about
//! 2a.) The period `T` is `n` beats of the loop: the metronome's beat, which is `60 / bpm`
//! seconds before any motion is recorded and the master cycle divided into a whole number of
//! beats once one is (see [`crate::animation::metronome`]), so a breath of a whole number of
//! beats fits the loop.
//!
//! Times are seconds of motion time (the master clock's); beats are beats of that clock.

use std::f64::consts::TAU;

/// Amplitudes allowed (a fraction of the part's volume).
pub const AMPLITUDE_RANGE: (f64, f64) = (0.0, 0.3);
/// Beats a breath may last (whole beats, so breaths fit a loop of whole beats).
pub const BEATS_RANGE: (u32, u32) = (1, 32);

/// A part's breathing: volume amplitude and period in beats.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Breathing {
    /// Fraction of the part's volume gained (and lost) at the top (and bottom) of a breath,
    /// within [`AMPLITUDE_RANGE`].
    pub amplitude: f64,
    /// Length of one breath in beats, within [`BEATS_RANGE`].
    pub beats: u32,
}

impl Breathing {
    /// A breathing within the ranges, or why not (a message naming the bad value).
    pub fn new(amplitude: f64, beats: u32) -> Result<Breathing, String> {
        let (lo, hi) = AMPLITUDE_RANGE;
        if !amplitude.is_finite() || !(lo..=hi).contains(&amplitude) {
            return Err(format!(
                "the breathing amplitude must be a number from {lo} to {hi} (a fraction of the \
                 part's volume), not {amplitude}"
            ));
        }
        let (blo, bhi) = BEATS_RANGE;
        if !(blo..=bhi).contains(&beats) {
            return Err(format!(
                "a breath must last a whole number of beats from {blo} to {bhi}, not {beats}"
            ));
        }
        Ok(Breathing { amplitude, beats })
    }

    /// Reads `{ "amplitude": a, "beats": n }` (both required), with a message for anything
    /// else.
    pub fn from_json(value: &serde_json::Value) -> Result<Breathing, String> {
        let Some(map) = value.as_object() else {
            return Err(format!(
                "breathing must be an object {{\"amplitude\": 0–0.3, \"beats\": n}}, not {value}"
            ));
        };
        if let Some(k) = map.keys().find(|k| *k != "amplitude" && *k != "beats") {
            return Err(format!(
                "breathing has an unknown field \"{k}\" (it takes \"amplitude\" and \"beats\")"
            ));
        }
        let amplitude = match map.get("amplitude") {
            Some(v) => v.as_f64().ok_or_else(|| {
                format!("the breathing amplitude must be a number from 0 to 0.3, not {v}")
            })?,
            None => return Err("breathing needs an \"amplitude\" (0–0.3)".into()),
        };
        let beats = match map.get("beats") {
            Some(v) => match v.as_f64() {
                Some(b) if b.fract() == 0.0 && (0.0..=u32::MAX as f64).contains(&b) => b as u32,
                _ => {
                    let (lo, hi) = BEATS_RANGE;
                    return Err(format!(
                        "a breath must last a whole number of beats from {lo} to {hi}, not {v}"
                    ));
                }
            },
            None => return Err("breathing needs \"beats\" (how many beats a breath lasts)".into()),
        };
        Breathing::new(amplitude, beats)
    }

    /// As the file writes it.
    pub fn to_json(self) -> serde_json::Value {
        serde_json::json!({ "amplitude": self.amplitude, "beats": self.beats })
    }

    /// Seconds one breath lasts at a beat of `beat_s` seconds.
    pub fn period_s(self, beat_s: f64) -> f64 {
        self.beats as f64 * beat_s
    }

    /// The factor on the part's rest shape (every axis) at motion time `time_s`, with beats of
    /// `beat_s` seconds: 1 at the start of each breath, its cube swinging by ± the amplitude.
    /// 1 for a time or beat that is not a finite positive number.
    pub fn scale_at(self, time_s: f64, beat_s: f64) -> f64 {
        let period = self.period_s(beat_s);
        if !(period.is_finite() && period > 0.0 && time_s.is_finite()) {
            return 1.0;
        }
        let phase = (time_s / period).rem_euclid(1.0);
        (1.0 + self.amplitude * (TAU * phase).sin()).cbrt()
    }
}

/// The beat (seconds) at `tempo_bpm`: fitted to the master cycle `cycle_s` when there is one
/// (a whole number of beats per loop, as the metronome clicks), else `60 / bpm`.
pub fn beat_s(tempo_bpm: f64, cycle_s: Option<f64>) -> f64 {
    let bpm = if tempo_bpm.is_finite() {
        tempo_bpm.clamp(
            *crate::animation::metronome::BPM_RANGE.start(),
            *crate::animation::metronome::BPM_RANGE.end(),
        )
    } else {
        crate::formats::project::DEFAULT_BPM
    };
    match cycle_s.filter(|c| c.is_finite() && *c > 0.0) {
        Some(c) => c / crate::animation::metronome::beats_per_cycle(c, bpm) as f64,
        None => 60.0 / bpm,
    }
}

/// The loop (s) a sketch's breathing parts need on their own: the least common multiple of
/// their breaths, in beats of `beat_s` (bounded to [`MAX_LOOP_BEATS`]); `None` when no part
/// breathes.
pub fn loop_s<'a>(breaths: impl IntoIterator<Item = &'a Breathing>, beat_s: f64) -> Option<f64> {
    let mut beats: Option<u64> = None;
    for b in breaths {
        if b.amplitude <= 0.0 {
            continue;
        }
        let n = b.beats.max(1) as u64;
        beats = Some(match beats {
            None => n,
            Some(m) => (m / gcd(m, n) * n).min(MAX_LOOP_BEATS),
        });
    }
    beats.map(|n| n as f64 * beat_s)
}

/// The longest loop breathing alone makes (beats): breaths of 31 and 32 beats would otherwise
/// only come round together after 992.
pub const MAX_LOOP_BEATS: u64 = 256;

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}
