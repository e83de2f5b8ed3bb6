//! Layer keys: depth order that follows the motion (paper §6 leaves depth changes to future
//! work). A key says "from `from` to `to` in the loop, part `front` is in front of part
//! `behind`", so a leg swung past the body can pass in front of it for part of the loop.
//!
//! The order switches at the key's ends, and each switch is blended over [`BLEND_S`] of motion
//! time (fewer for a short key): the turned pair's layering rows start loose and tighten (see
//! [`crate::solver::layer_order`]), so the parts pass through each other instead of jumping.
//! A blend is a function of the loop's time alone, so the page and the bake agree frame for
//! frame.
//!
//! Units: times are seconds of the loop (a key may wrap round its seam: `from > to`); parts
//! are named as in the sketch and found in the model by name.

use crate::solver::layer_order::{LayerOrder, PairOrder};
use serde::{Deserialize, Serialize};
use std::fmt;

/// How long a switch of order is blended over (s of motion time): 12 frames at 60 Hz.
pub const BLEND_S: f64 = 0.2;
/// The most layer keys a sketch may hold.
pub const MAX_LAYER_KEYS: usize = 256;
/// The latest time a key may name (s; as a key pose's).
pub const MAX_LAYER_KEY_S: f64 = super::keys::MAX_KEY_S;

/// One layer key (the file's `layer_keys[]` entry).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LayerKey {
    /// The part kept in front during the key (a part's name).
    pub front: String,
    /// The part it passes in front of.
    pub behind: String,
    /// Where in the loop the key starts and ends (s).
    pub from: f64,
    pub to: f64,
}

/// Why a sketch's layer keys cannot be used.
#[derive(Debug, Clone, PartialEq)]
pub enum LayerKeyError {
    TooMany(usize),
    /// A time that is not finite or out of range (key index, the time).
    BadTime(usize, f64),
    /// A key that starts where it ends (key index).
    Empty(usize),
    /// A key whose two parts are the same (key index, the name).
    SamePart(usize, String),
    /// A key naming a part the sketch does not have (key index, the name).
    UnknownPart(usize, String),
}

impl fmt::Display for LayerKeyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LayerKeyError::TooMany(n) => {
                write!(f, "{n} layer keys, more than the {MAX_LAYER_KEYS} allowed")
            }
            LayerKeyError::BadTime(k, t) => write!(
                f,
                "layer key {k} names the time {t} s; times run from 0 to {MAX_LAYER_KEY_S} s"
            ),
            LayerKeyError::Empty(k) => write!(f, "layer key {k} starts where it ends"),
            LayerKeyError::SamePart(k, name) => {
                write!(f, "layer key {k} puts part \"{name}\" in front of itself")
            }
            LayerKeyError::UnknownPart(k, name) => {
                write!(
                    f,
                    "layer key {k} names part \"{name}\", which the sketch does not have"
                )
            }
        }
    }
}

impl std::error::Error for LayerKeyError {}

/// Checks keys against the sketch's part names.
pub fn validate(keys: &[LayerKey], part_names: &[&str]) -> Result<(), LayerKeyError> {
    if keys.len() > MAX_LAYER_KEYS {
        return Err(LayerKeyError::TooMany(keys.len()));
    }
    for (k, key) in keys.iter().enumerate() {
        for t in [key.from, key.to] {
            if !(t.is_finite() && (0.0..=MAX_LAYER_KEY_S).contains(&t)) {
                return Err(LayerKeyError::BadTime(k, t));
            }
        }
        if super::keys::snap_s(key.from) == super::keys::snap_s(key.to) {
            return Err(LayerKeyError::Empty(k));
        }
        if key.front == key.behind {
            return Err(LayerKeyError::SamePart(k, key.front.clone()));
        }
        for name in [&key.front, &key.behind] {
            if !part_names.contains(&name.as_str()) {
                return Err(LayerKeyError::UnknownPart(k, name.clone()));
            }
        }
    }
    Ok(())
}

/// A key's times on the 60 Hz sample grid (as key poses are), so played and baked frames agree
/// on which side of an end they fall.
pub fn snapped(key: &LayerKey) -> LayerKey {
    LayerKey {
        from: super::keys::snap_s(key.from),
        to: super::keys::snap_s(key.to),
        ..key.clone()
    }
}

/// The depth order at loop time `t_s` of a loop of `cycle_s` seconds: each key whose span holds
/// `t_s` turns its pair round (loose at first), and a pair a key has just let go is on its way
/// back (loose at first too). `part(name)` gives a part's model index, or `None` for a part
/// the model lacks (the key is then skipped). With no loop (`cycle_s` ≤ 0) nothing is keyed.
pub fn order_at(
    keys: &[LayerKey],
    t_s: f64,
    cycle_s: f64,
    part: impl Fn(&str) -> Option<u32>,
) -> LayerOrder {
    let mut order = LayerOrder::drawn();
    if !(cycle_s > 0.0 && t_s.is_finite()) || keys.is_empty() {
        return order;
    }
    let t = t_s.rem_euclid(cycle_s);
    for key in keys {
        let (Some(front), Some(behind)) = (part(&key.front), part(&key.behind)) else {
            continue;
        };
        let (from, to) = (key.from.rem_euclid(cycle_s), key.to.rem_euclid(cycle_s));
        let span = (to - from).rem_euclid(cycle_s);
        if span <= 0.0 {
            continue;
        }
        // A third of the span at most, and of the gap after it, so both blends finish.
        let blend = BLEND_S.min(span / 3.0).min((cycle_s - span) / 3.0);
        let since_from = (t - from).rem_euclid(cycle_s);
        let since_to = (t - to).rem_euclid(cycle_s);
        let slack = |since: f64| {
            if blend > 0.0 {
                (1.0 - since / blend).max(0.0)
            } else {
                0.0
            }
        };
        if since_from < span {
            order.pairs.push(PairOrder {
                front,
                behind,
                slack: slack(since_from),
            });
        } else if since_to < blend && front < behind {
            // Back to the drawn order (`behind` in front), loose at first. A key that keeps
            // the drawn order changes nothing, so there is nothing to blend back from.
            order.pairs.push(PairOrder {
                front: behind,
                behind: front,
                slack: slack(since_to),
            });
        }
    }
    order
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(from: f64, to: f64) -> LayerKey {
        LayerKey {
            front: "leg".into(),
            behind: "body".into(),
            from,
            to,
        }
    }

    fn part(name: &str) -> Option<u32> {
        match name {
            "leg" => Some(0),
            "body" => Some(1),
            _ => None,
        }
    }

    #[test]
    fn the_order_turns_inside_the_span_only_and_blends_at_both_ends() {
        let keys = [key(0.5, 1.0)];
        let at = |t: f64| order_at(&keys, t, 2.0, part);
        assert!(at(0.25).is_drawn());
        assert!(at(1.5).is_drawn());
        let start = at(0.5);
        assert!(start.in_front(0, 1) && start.slack(0, 1) == 1.0);
        let mid = at(0.55);
        assert!((mid.slack(0, 1) - 0.7).abs() < 1e-9, "{mid:?}");
        assert_eq!(at(0.8).slack(0, 1), 0.0);
        assert!(at(0.8).in_front(0, 1));
        // Let go at 1.0: the drawn order returns, loose, over the blend.
        let back = at(1.1);
        assert!(
            back.in_front(1, 0) && (back.slack(0, 1) - 0.4).abs() < 1e-9,
            "{back:?}"
        );
        assert!(at(1.25).is_drawn());
        // A later loop plays the same.
        let later = at(0.55 + 4.0);
        assert!(later.in_front(0, 1) && (later.slack(0, 1) - 0.7).abs() < 1e-9);
    }

    #[test]
    fn a_key_may_wrap_round_the_seam_and_short_keys_blend_faster() {
        let keys = [key(1.8, 0.2)];
        let at = |t: f64| order_at(&keys, t, 2.0, part);
        assert!(at(1.9).in_front(0, 1));
        assert!(at(0.1).in_front(0, 1) && at(0.1).slack(0, 1) == 0.0);
        assert!(at(1.0).is_drawn());
        let short = [key(0.5, 0.56)];
        let s = order_at(&short, 0.52, 2.0, part);
        assert!(
            (s.slack(0, 1) - 0.0).abs() < 1e-9,
            "a 60 ms key blends over 20 ms"
        );
    }

    #[test]
    fn bad_keys_are_refused_with_a_reason() {
        let names = ["leg", "body"];
        assert!(validate(&[key(0.5, 1.0)], &names).is_ok());
        let e = validate(&[key(0.5, f64::NAN)], &names).unwrap_err();
        assert!(e.to_string().contains("layer key 0"), "{e}");
        assert!(matches!(
            validate(&[key(0.5, 0.5)], &names),
            Err(LayerKeyError::Empty(0))
        ));
        let mut k = key(0.1, 0.2);
        k.behind = "tail".into();
        assert!(validate(&[k], &names)
            .unwrap_err()
            .to_string()
            .contains("\"tail\""));
        k = key(0.1, 0.2);
        k.behind = "leg".into();
        assert!(matches!(
            validate(&[k], &names),
            Err(LayerKeyError::SamePart(..))
        ));
        let many = vec![key(0.1, 0.2); MAX_LAYER_KEYS + 1];
        assert!(matches!(
            validate(&many, &names),
            Err(LayerKeyError::TooMany(_))
        ));
    }
}
