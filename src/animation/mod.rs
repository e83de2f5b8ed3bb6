//! Looping pin motions (paper §4 "animation by performance", reference §3.7), on a fixed time
//! base: samples are taken at [`SAMPLE_RATE_HZ`] of wall time while recording and played back
//! by wall time, so motion speed never depends on the display's refresh rate or on load (the
//! reference counts rendered frames, so a 120 Hz screen plays twice as fast).
//!
//! Spaces and units: positions are pin targets in **canvas px** (x right, y down; pins are 2D
//! constraints, depth is always the solver's); times are **seconds**.

pub mod keys;
pub mod layer_keys;
pub mod metronome;
pub mod played;
pub mod timeline;
pub mod track;

pub use keys::Key;
pub use played::Played;
pub use timeline::{RecordError, RecordMode, Timeline};
pub use track::{Track, TrackError};

/// Samples per second of a recorded motion.
pub const SAMPLE_RATE_HZ: f64 = 60.0;
