//! The page's handle on the animation core: recording and playing pin motions. Pins are named
//! by their index in the page's pin list; positions are canvas px, times milliseconds (the
//! page's `performance.now()` deltas), motions JSON as the project keeps them.

use crate::animation::{RecordMode, Timeline as Core, Track};
use glam::DVec2;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
pub struct Timeline {
    core: Core,
}

fn points(flat: &[f64]) -> Vec<DVec2> {
    flat.chunks_exact(2)
        .map(|c| DVec2::new(c[0], c[1]))
        .collect()
}

fn pins(indices: &[u32]) -> Vec<usize> {
    indices.iter().map(|&i| i as usize).collect()
}

fn err(e: impl std::fmt::Display) -> JsValue {
    JsValue::from_str(&e.to_string())
}

#[wasm_bindgen]
impl Timeline {
    #[wasm_bindgen(constructor)]
    pub fn new() -> Timeline {
        Timeline { core: Core::new(0) }
    }

    /// Every pin's motion: a JSON array with one `{samples, offset, order}` or `null` per pin.
    /// A bad motion refuses the whole set with a message and keeps the old one.
    #[wasm_bindgen(js_name = setTracks)]
    pub fn set_tracks(&mut self, json: &str) -> Result<(), JsValue> {
        let tracks: Vec<Option<Track>> = serde_json::from_str(json)
            .map_err(|e| err(format!("the recorded motions cannot be read ({e})")))?;
        self.core.set_tracks(tracks).map_err(err)
    }

    /// One pin's motion as JSON, or `undefined`.
    #[wasm_bindgen(js_name = trackJson)]
    pub fn track_json(&self, pin: u32) -> Option<String> {
        self.core
            .track(pin as usize)
            .and_then(|t| serde_json::to_string(t).ok())
    }

    #[wasm_bindgen(js_name = tracksJson)]
    pub fn tracks_json(&self) -> String {
        serde_json::to_string(self.core.tracks()).unwrap_or_else(|_| "[]".into())
    }

    #[wasm_bindgen(getter)]
    pub fn playing(&self) -> bool {
        self.core.is_playing()
    }

    #[wasm_bindgen(setter)]
    pub fn set_playing(&mut self, on: bool) {
        self.core.set_playing(on);
    }

    #[wasm_bindgen(getter)]
    pub fn recording(&self) -> bool {
        self.core.is_recording()
    }

    /// The master pin's index, or -1.
    #[wasm_bindgen(getter)]
    pub fn master(&self) -> i32 {
        self.core.master().map_or(-1, |m| m as i32)
    }

    /// The master cycle in ms, or NaN when nothing moves.
    #[wasm_bindgen(getter, js_name = cycleMs)]
    pub fn cycle_ms(&self) -> f64 {
        self.core.cycle_s().map_or(f64::NAN, |c| c * 1000.0)
    }

    #[wasm_bindgen(getter)]
    pub fn phase(&self) -> f64 {
        self.core.phase()
    }

    pub fn advance(&mut self, dt_ms: f64) {
        self.core.advance(dt_ms / 1000.0);
    }

    /// Played positions, two numbers per pin (NaN for pins without motion or being recorded).
    pub fn positions(&self) -> Vec<f64> {
        self.core
            .positions()
            .iter()
            .flat_map(|p| p.map_or([f64::NAN; 2], |p| [p.x, p.y]))
            .collect()
    }

    /// Starts recording `pins`, at `at` (x, y per pin) now; `mode` is "overwrite", "average"
    /// or "time-scaled".
    #[wasm_bindgen(js_name = beginRecording)]
    pub fn begin_recording(
        &mut self,
        indices: &[u32],
        at: &[f64],
        mode: &str,
    ) -> Result<(), JsValue> {
        let mode = match mode {
            "overwrite" => RecordMode::Overwrite,
            "average" => RecordMode::Average,
            "time-scaled" => RecordMode::TimeScaled,
            other => return Err(err(format!("unknown recording mode \"{other}\""))),
        };
        self.core
            .begin_recording(&pins(indices), &points(at), mode)
            .map_err(err)
    }

    /// `dt_ms` more of recording, at whose end the recorded pins are at `at`.
    pub fn record(&mut self, dt_ms: f64, at: &[f64]) {
        self.core.record(dt_ms / 1000.0, &points(at));
    }

    /// Ends the recording; an error says why nothing was kept (too short). `beat_ms`: for a
    /// take that starts the loop, the time from its start to the metronome beat nearest it
    /// (the loop is turned to start on that beat); NaN for none.
    #[wasm_bindgen(js_name = endRecording)]
    pub fn end_recording(&mut self, beat_ms: f64) -> Result<(), JsValue> {
        let beat = beat_ms.is_finite().then_some(beat_ms / 1000.0);
        self.core
            .end_recording_on_beat(beat)
            .map(|_| ())
            .map_err(err)
    }

    #[wasm_bindgen(js_name = cancelRecording)]
    pub fn cancel_recording(&mut self) {
        self.core.cancel_recording();
    }

    /// A pin's trajectory for display: `[gap, x0, y0, x1, y1, …]` where `gap` is the sample whose
    /// segment to the next is not drawn (-1: a closed loop). Empty for a pin without motion.
    pub fn trajectory(&self, pin: u32) -> Vec<f64> {
        let Some((samples, gap)) = self.core.trajectory(pin as usize) else {
            return Vec::new();
        };
        let mut out = Vec::with_capacity(1 + 2 * samples.len());
        out.push(gap.map_or(-1.0, |g| g as f64));
        out.extend(samples.iter().flat_map(|p| [p.x, p.y]));
        out
    }

    /// The master clock (ms).
    #[wasm_bindgen(getter, js_name = timeMs)]
    pub fn time_ms(&self) -> f64 {
        self.core.time_s() * 1000.0
    }

    pub fn rewind(&mut self) {
        self.core.rewind();
    }

    /// Puts the clock at `phase` (0..1) of the master cycle.
    pub fn seek(&mut self, phase: f64) {
        self.core.seek(phase);
    }

    /// Doubles (+1) or halves (-1) the pins' playback speed (⅛× to 8×).
    #[wasm_bindgen(js_name = changeSpeed)]
    pub fn change_speed(&mut self, indices: &[u32], steps: i32) {
        self.core.change_speed(&pins(indices), steps);
    }

    /// Turns (radians, clockwise on screen) and scales the pins' trajectories about their centroids.
    #[wasm_bindgen(js_name = rotateScale)]
    pub fn rotate_scale(&mut self, indices: &[u32], angle: f64, scale: f64) {
        self.core.rotate_scale(&pins(indices), angle, scale);
    }

    pub fn offset(&mut self, indices: &[u32], samples: i32) {
        self.core.offset(&pins(indices), samples as i64);
    }

    pub fn translate(&mut self, indices: &[u32], dx: f64, dy: f64) {
        self.core.translate(&pins(indices), DVec2::new(dx, dy));
    }

    /// Removes the pins' motions; whether any had one.
    pub fn remove(&mut self, indices: &[u32]) -> bool {
        self.core.remove(&pins(indices))
    }

    /// Gives each pin a copy of `motion` (JSON from `trackJson`), starting where the pin is.
    pub fn paste(&mut self, indices: &[u32], at: &[f64], motion: &str) -> Result<(), JsValue> {
        let t: Track = serde_json::from_str(motion)
            .map_err(|e| err(format!("the copied motion cannot be read ({e})")))?;
        t.validate().map_err(err)?;
        self.core.paste(&pins(indices), &points(at), &t);
        Ok(())
    }
}

impl Default for Timeline {
    fn default() -> Self {
        Self::new()
    }
}

/// The metronome's next click after `clock_ms`: `[in_ms, index, beats, period_ms]`. With a
/// master cycle (`cycle_ms` finite) `clock_ms` is the master clock and the beats fit the loop;
/// otherwise it is the metronome's own clock and the beats run free at `bpm` in 4/4.
#[wasm_bindgen(js_name = metronomeNextBeat)]
pub fn metronome_next_beat(clock_ms: f64, cycle_ms: f64, bpm: f64) -> Vec<f64> {
    let cycle = (cycle_ms.is_finite() && cycle_ms > 0.0).then_some(cycle_ms / 1000.0);
    let b = crate::animation::metronome::next_beat(clock_ms / 1000.0, cycle, bpm);
    vec![
        b.in_s * 1000.0,
        b.index as f64,
        b.of as f64,
        b.period_s * 1000.0,
    ]
}
