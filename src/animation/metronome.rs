//! When the metronome clicks (paper §4: an optional "click track" to help the user get into the
//! rhythm). Before any motion exists it runs free at the chosen tempo so the first (master)
//! motion can be recorded in time; once a master cycle exists the click is fitted to it — a whole
//! number of beats per loop, as near the tempo as that allows — so every loop starts on beat one.

/// The tempo's limits (beats per minute).
pub const BPM_RANGE: std::ops::RangeInclusive<f64> = 30.0..=240.0;

/// Beats in one master cycle at about `bpm`: a whole number, at least one.
pub fn beats_per_cycle(cycle_s: f64, bpm: f64) -> u32 {
    let bpm = bpm.clamp(*BPM_RANGE.start(), *BPM_RANGE.end());
    ((cycle_s * bpm / 60.0).round() as u32).max(1)
}

/// The next click after clock time `clock_s` (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Beat {
    /// Seconds from `clock_s` to the click (> 0).
    pub in_s: f64,
    /// Its place in the bar or loop: 0 is the accented first beat.
    pub index: u32,
    /// Beats in the bar (4 when running free) or the loop.
    pub of: u32,
    /// Seconds between clicks.
    pub period_s: f64,
}

/// The next click: on the master cycle's beats when `cycle_s` is given (`clock_s` is then the
/// master clock), else in 4/4 at `bpm` on the metronome's own clock.
pub fn next_beat(clock_s: f64, cycle_s: Option<f64>, bpm: f64) -> Beat {
    let bpm = if bpm.is_finite() {
        bpm.clamp(*BPM_RANGE.start(), *BPM_RANGE.end())
    } else {
        100.0
    };
    // A free clock may start a little in the future: its first click is beat one.
    let clock_s = if clock_s.is_finite() { clock_s } else { 0.0 };
    let (period_s, of, origin) = match cycle_s.filter(|c| c.is_finite() && *c > 0.0) {
        Some(c) => {
            let n = beats_per_cycle(c, bpm);
            (c / n as f64, n, clock_s.rem_euclid(c))
        }
        None => (60.0 / bpm, 4, clock_s),
    };
    // Strictly after now: a click exactly at `clock_s` has already been scheduled.
    let k = (origin / period_s + 1e-9).floor() + 1.0;
    Beat {
        in_s: k * period_s - origin,
        index: (k as i64).rem_euclid(of as i64) as u32,
        of,
        period_s,
    }
}
