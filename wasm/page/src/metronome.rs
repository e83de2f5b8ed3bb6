//! The metronome's click times for the page's Web Audio scheduler (the core decides when).

use wasm_bindgen::prelude::*;

/// The metronome's next click after `clock_ms`: `[in_ms, index, beats, period_ms]`. With a
/// master cycle (`cycle_ms` finite) `clock_ms` is the master clock and the beats fit the loop;
/// otherwise it is the metronome's own clock and the beats run free at `bpm` in 4/4.
#[wasm_bindgen(js_name = metronomeNextBeat)]
pub fn metronome_next_beat(clock_ms: f64, cycle_ms: f64, bpm: f64) -> Vec<f64> {
    let cycle = (cycle_ms.is_finite() && cycle_ms > 0.0).then_some(cycle_ms / 1000.0);
    let b = monster_mash::animation::metronome::next_beat(clock_ms / 1000.0, cycle, bpm);
    vec![
        b.in_s * 1000.0,
        b.index as f64,
        b.of as f64,
        b.period_s * 1000.0,
    ]
}
