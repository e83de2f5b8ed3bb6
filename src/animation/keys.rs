//! Key poses of one pin: positions at times of the loop, played as a smooth closed curve.
//!
//! Performance (recorded motion) is the paper's way in; keys are what its artists asked for
//! beside it (paper §7's user feedback: "a timeline with keyframes"). A pin with keys and no
//! recorded motion plays the looping cubic Hermite curve through them whose tangents are
//! Catmull-Rom's in time (the difference of the neighbours over the time between them): it
//! passes through every key exactly at its time, and its velocity is continuous everywhere,
//! across the loop's seam too, because the neighbours of the first and last keys are taken
//! round the loop. Two keys ease in and out (their tangents are zero).
//!
//! Times are **seconds** from the start of the loop, on the 60 Hz sample grid of recorded motions
//! ([`super::SAMPLE_RATE_HZ`]), so a key is hit at a played sample and not only between two.
//! Positions are pin targets in **canvas px**.

use super::SAMPLE_RATE_HZ;
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::fmt;

/// Most keys one pin may hold (a key a frame for 8 s at 60 Hz: no one sets more by hand).
pub const MAX_KEYS: usize = 512;
/// The latest key time (s): the longest recorded motion (10 minutes).
pub const MAX_KEY_S: f64 = 600.0;
/// The loop of keys when nothing is recorded is at least this long (s).
pub const MIN_KEYED_LOOP_S: f64 = 2.0;

/// One key pose: the pin's target `to` (canvas px) at `t` (s from the loop's start).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Key {
    pub t: f64,
    pub to: [f64; 2],
}

impl Key {
    pub fn new(t: f64, to: DVec2) -> Self {
        Key {
            t: snap_s(t),
            to: to.to_array(),
        }
    }

    pub fn at(&self) -> DVec2 {
        DVec2::from_array(self.to)
    }
}

/// `t` (s) on the 60 Hz sample grid.
pub fn snap_s(t: f64) -> f64 {
    (t * SAMPLE_RATE_HZ).round() / SAMPLE_RATE_HZ
}

#[derive(Debug, Clone, PartialEq)]
pub enum KeysError {
    TooMany(usize),
    /// Key `index`'s time is not a number within 0..[`MAX_KEY_S`].
    Time {
        index: usize,
        t: f64,
    },
    NonFinite(usize),
}

impl fmt::Display for KeysError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            KeysError::TooMany(n) => write!(f, "it has {n} keys; at most {MAX_KEYS} are allowed"),
            KeysError::Time { index, t } => write!(
                f,
                "key {index} is at {t} s; key times must lie within 0–{MAX_KEY_S} s"
            ),
            KeysError::NonFinite(i) => write!(f, "key {i}'s position is not a finite number"),
        }
    }
}

impl std::error::Error for KeysError {}

/// Checks keys read from a file.
pub fn validate(keys: &[Key]) -> Result<(), KeysError> {
    if keys.len() > MAX_KEYS {
        return Err(KeysError::TooMany(keys.len()));
    }
    for (index, k) in keys.iter().enumerate() {
        if !(k.t.is_finite() && (0.0..=MAX_KEY_S).contains(&k.t)) {
            return Err(KeysError::Time { index, t: k.t });
        }
        if !(k.to[0].is_finite() && k.to[1].is_finite()) {
            return Err(KeysError::NonFinite(index));
        }
    }
    Ok(())
}

/// Keys as a file or an edit leaves them, made ready to play: times on the sample grid, sorted,
/// one key per time (of keys at the same time the last given wins, as the last edit does).
pub fn normalized(keys: &[Key]) -> Vec<Key> {
    let mut out: Vec<Key> = Vec::with_capacity(keys.len());
    let mut sorted: Vec<(usize, Key)> = keys
        .iter()
        .map(|k| Key {
            t: snap_s(k.t),
            ..*k
        })
        .enumerate()
        .collect();
    sorted.sort_by(|a, b| a.1.t.total_cmp(&b.1.t).then(a.0.cmp(&b.0)));
    for (_, k) in sorted {
        match out.last_mut() {
            Some(last) if last.t == k.t => *last = k,
            _ => out.push(k),
        }
    }
    out
}

/// How long a loop of keys alone is (s): long enough to hold the last key and half a second
/// back to the first, in whole seconds, at least [`MIN_KEYED_LOOP_S`].
pub fn loop_s(keys: &[Key]) -> f64 {
    let last = keys.iter().map(|k| k.t).fold(0.0, f64::max);
    (last + 0.5).ceil().max(MIN_KEYED_LOOP_S)
}

/// The curve through `keys` (sorted, [`normalized`]) at `t_s` on a loop of `cycle_s` seconds.
/// Keys beyond the loop are taken at their time modulo the loop. `None` without keys.
pub fn at(keys: &[Key], cycle_s: f64, t_s: f64) -> Option<DVec2> {
    let first = keys.first()?;
    if keys.len() == 1 || cycle_s.is_nan() || cycle_s <= 0.0 || !t_s.is_finite() {
        return Some(first.at());
    }
    // The keys within one loop, in time order: normalized keys inside the loop as they are (no
    // copy every played frame), else wrapped round the loop and sorted.
    let inside = keys.windows(2).all(|w| w[0].t < w[1].t)
        && keys.iter().all(|k| k.t >= 0.0 && k.t < cycle_s);
    let ks: Cow<[Key]> = if inside {
        Cow::Borrowed(keys)
    } else {
        let mut ks: Vec<Key> = keys
            .iter()
            .map(|k| Key {
                t: k.t.rem_euclid(cycle_s),
                to: k.to,
            })
            .collect();
        ks.sort_by(|a, b| a.t.total_cmp(&b.t));
        ks.dedup_by(|b, a| (b.t - a.t).abs() < 1e-9);
        Cow::Owned(ks)
    };
    let m = ks.len();
    if m == 1 {
        return Some(ks[0].at());
    }
    let t = t_s.rem_euclid(cycle_s);
    // Key i's time, continued round the loop for indices outside 0..m.
    let time = |i: isize| {
        let laps = i.div_euclid(m as isize) as f64;
        ks[i.rem_euclid(m as isize) as usize].t + laps * cycle_s
    };
    let pos = |i: isize| ks[i.rem_euclid(m as isize) as usize].at();
    // The segment [i, i + 1] holding t: i = -1 before the first key (from the last, a loop
    // earlier).
    let i = ks.iter().rposition(|k| k.t <= t).map_or(-1, |i| i as isize);
    let tangent = |j: isize| (pos(j + 1) - pos(j - 1)) / (time(j + 1) - time(j - 1));
    let (t0, t1) = (time(i), time(i + 1));
    let h = t1 - t0;
    let s = (t - t0) / h;
    let (s2, s3) = (s * s, s * s * s);
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = s3 - s2;
    Some(pos(i) * h00 + tangent(i) * (h10 * h) + pos(i + 1) * h01 + tangent(i + 1) * (h11 * h))
}

/// Keys that follow `samples` (a closed loop, one per 60 Hz period, canvas px) within
/// `tolerance_px`: the samples where the curve through the keys so far strays most are made
/// keys until none strays further (turning a recorded motion into keys to edit).
pub fn from_samples(samples: &[DVec2], tolerance_px: f64) -> Vec<Key> {
    let n = samples.len();
    if n == 0 {
        return Vec::new();
    }
    let cycle_s = n as f64 / SAMPLE_RATE_HZ;
    let time = |i: usize| i as f64 / SAMPLE_RATE_HZ;
    // Start from four evenly spaced keys (a loop needs at least that many to hold its shape).
    let mut chosen: Vec<usize> = (0..4.min(n)).map(|k| k * n / 4.min(n)).collect();
    chosen.dedup();
    loop {
        let keys: Vec<Key> = chosen
            .iter()
            .map(|&i| Key {
                t: time(i),
                to: samples[i].to_array(),
            })
            .collect();
        let worst = (0..n)
            .map(|i| {
                let p = at(&keys, cycle_s, time(i)).unwrap_or(samples[i]);
                (p.distance(samples[i]), i)
            })
            .max_by(|a, b| a.0.total_cmp(&b.0));
        match worst {
            Some((d, i)) if d > tolerance_px && keys.len() < MAX_KEYS && !chosen.contains(&i) => {
                chosen.push(i);
                chosen.sort_unstable();
            }
            _ => return keys,
        }
    }
}

/// The curve through `keys` sampled at 60 Hz over a loop of `cycle_s` (turning keys into a
/// recorded motion).
pub fn to_samples(keys: &[Key], cycle_s: f64) -> Vec<DVec2> {
    let n = ((cycle_s * SAMPLE_RATE_HZ).round() as usize).max(1);
    (0..n)
        .filter_map(|i| at(keys, cycle_s, i as f64 / SAMPLE_RATE_HZ))
        .collect()
}
