//! One pin's recorded motion: a cyclic list of positions, one per sample period.

use super::SAMPLE_RATE_HZ;
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// The longest motion kept (10 minutes at 60 Hz); a longer file is refused rather than
/// allowed to exhaust memory.
pub const MAX_SAMPLES: usize = 36_000;

/// A looping motion. Samples are canvas px; the sample after the last is the first, so the
/// loop is closed by construction (the reference's glTF export leaves it open).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Track {
    pub samples: Vec<[f64; 2]>,
    /// Phase shift in samples of this track (the reference's ±1 frame offset keys).
    #[serde(default)]
    pub offset: i64,
    /// Playback speed as a power of two (−3..=3: ⅛× to 8×), so a faster or slower motion still
    /// meets the master cycle at whole loops.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub speed_log2: i32,
    /// When it was recorded, in order: the track with the smallest is the **master**, whose
    /// length is the cycle every other track is played to. Kept in the file so the master is
    /// the same after a reload (the reference picks an arbitrary one after a deletion).
    #[serde(default)]
    pub order: u64,
}

fn is_zero(v: &i32) -> bool {
    *v == 0
}

/// The largest recording order a file may hold (JavaScript's largest exact integer, as the
/// page handles it).
pub const MAX_ORDER: u64 = (1 << 53) - 1;

/// The slowest and fastest playback speeds, as powers of two.
pub const SPEED_LOG2_RANGE: std::ops::RangeInclusive<i32> = -3..=3;

#[derive(Debug, Clone, PartialEq)]
pub enum TrackError {
    Empty,
    TooLong(usize),
    NonFinite(usize),
    Speed(i32),
    Order(u64),
}

impl std::fmt::Display for TrackError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TrackError::Empty => write!(f, "a recorded motion has no samples"),
            TrackError::TooLong(n) => write!(
                f,
                "a recorded motion has {n} samples, more than the {MAX_SAMPLES} allowed"
            ),
            TrackError::NonFinite(i) => {
                write!(f, "sample {i} of a recorded motion is not a finite number")
            }
            TrackError::Order(o) => {
                write!(f, "a recorded motion has order {o}, beyond {MAX_ORDER}")
            }
            TrackError::Speed(k) => {
                write!(f, "a recorded motion has speed 2^{k}, outside 1/8x to 8x")
            }
        }
    }
}

impl std::error::Error for TrackError {}

impl Track {
    pub fn new(samples: Vec<DVec2>, order: u64) -> Self {
        Track {
            samples: samples.iter().map(|p| [p.x, p.y]).collect(),
            offset: 0,
            speed_log2: 0,
            order,
        }
    }

    /// Checks a track read from a file.
    pub fn validate(&self) -> Result<(), TrackError> {
        if self.samples.is_empty() {
            return Err(TrackError::Empty);
        }
        if self.samples.len() > MAX_SAMPLES {
            return Err(TrackError::TooLong(self.samples.len()));
        }
        if self.order > MAX_ORDER {
            return Err(TrackError::Order(self.order));
        }
        if !SPEED_LOG2_RANGE.contains(&self.speed_log2) {
            return Err(TrackError::Speed(self.speed_log2));
        }
        if let Some(i) = self
            .samples
            .iter()
            .position(|s| !(s[0].is_finite() && s[1].is_finite()))
        {
            return Err(TrackError::NonFinite(i));
        }
        Ok(())
    }

    pub fn len(&self) -> usize {
        self.samples.len()
    }

    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Its own length in seconds (its cycle when it is the master).
    pub fn duration_s(&self) -> f64 {
        self.samples.len() as f64 / SAMPLE_RATE_HZ
    }

    pub fn sample(&self, i: usize) -> DVec2 {
        let s = self.samples[i % self.samples.len()];
        DVec2::new(s[0], s[1])
    }

    /// The position at `phase` of the master cycle (0..1), at normal speed: the track loops
    /// exactly once per master cycle, interpolating linearly between samples, the last leading
    /// into the first.
    pub fn at_phase(&self, phase: f64) -> DVec2 {
        self.at_cycles(phase.rem_euclid(1.0))
    }

    /// The position after `cycles` master cycles at this track's speed (the clock runs over
    /// several cycles so that slowed motions, which take more than one, play through).
    pub fn at_cycles(&self, cycles: f64) -> DVec2 {
        let n = self.samples.len();
        if n == 1 {
            return self.sample(0);
        }
        let tau = cycles * n as f64 * 2f64.powi(self.speed_log2) + self.offset as f64;
        let i = tau.floor();
        let t = tau - i;
        let i = (i as i64).rem_euclid(n as i64) as usize;
        self.sample(i).lerp(self.sample(i + 1), t)
    }

    /// The mean of the samples (what rotating and scaling a trajectory turns about).
    pub fn centroid(&self) -> DVec2 {
        let sum: DVec2 = (0..self.len()).map(|i| self.sample(i)).sum();
        sum / self.len().max(1) as f64
    }

    /// Turns the trajectory by `angle` (radians, clockwise on screen since y points down) and
    /// scales it by `scale` about its centroid (paper §4: adjust a curve's orientation and size).
    pub fn rotate_scale(&mut self, angle: f64, scale: f64) {
        let c = self.centroid();
        let r = DVec2::from_angle(angle) * scale;
        for s in &mut self.samples {
            let p = c + r.rotate(DVec2::new(s[0], s[1]) - c);
            *s = [p.x, p.y];
        }
        self.quantize();
    }

    /// Rounds samples to 1/100 px: far below what a pointer resolves, and a saved motion is
    /// a third the size of one in full doubles.
    pub fn quantize(&mut self) {
        for s in &mut self.samples {
            s[0] = (s[0] * 100.0).round() / 100.0;
            s[1] = (s[1] * 100.0).round() / 100.0;
        }
    }

    /// Moves the whole motion (dragging an animated pin moves its trajectory).
    pub fn translate(&mut self, d: DVec2) {
        for s in &mut self.samples {
            s[0] += d.x;
            s[1] += d.y;
        }
        self.quantize();
    }

    /// `passes` rounds of cyclic 1-2-1 averaging of the samples within `radius` of `centre`, in
    /// place (reference: 5 passes over ±5 around the seam where a recording started or ended),
    /// so the jump where the loop closes becomes a short blend.
    pub fn smooth_around(&mut self, centre: usize, radius: usize, passes: usize) {
        let n = self.samples.len();
        if n < 3 {
            return;
        }
        let radius = radius.min((n - 1) / 2);
        for _ in 0..passes {
            for k in 0..=2 * radius {
                let i = (centre + n - radius + k) % n;
                let (a, b, c) = (self.sample(i + n - 1), self.sample(i), self.sample(i + 1));
                let m = (a + 2.0 * b + c) / 4.0;
                self.samples[i] = [m.x, m.y];
            }
        }
    }
}
