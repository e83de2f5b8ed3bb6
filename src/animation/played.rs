//! Where each pin is played at a time of the loop: its own motion (recorded, or the curve through
//! its keys) carried along by its parent's.
//!
//! Motion parenting (the paper's artists asked for it: "wings on a bee that flies"): a pin may
//! name a parent pin (`PinSpec::parent`), and then its own motion is relative to the parent's —
//! it is added to how far the parent (and the parent's parent, and so on) has moved since the
//! start of the loop. A parented pin with no motion of its own rides along where it is held. The
//! playback in the page, the bake behind every export and share links all play pins through
//! this one rule.
//!
//! Spaces and units: positions are pin targets in **canvas px**; times are master cycles
//! (`cycles`, as [`Track::at_cycles`]) and seconds (`cycle_s`, key times).

use super::keys;
use super::Track;
use crate::sketch::PinSpec;
use glam::DVec2;
use std::fmt;

/// A pin's parent that cannot be: missing, itself, or a loop of parents.
#[derive(Debug, Clone, PartialEq)]
pub enum ParentError {
    Missing { pin: usize, parent: usize },
    Loop(Vec<usize>),
}

impl fmt::Display for ParentError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParentError::Missing { pin, parent } => {
                write!(
                    f,
                    "pin {pin}'s parent is pin {parent}, which does not exist"
                )
            }
            ParentError::Loop(chain) => {
                let names: Vec<String> = chain.iter().map(|i| i.to_string()).collect();
                write!(
                    f,
                    "pins {} are each other's parents (a pin cannot ride on itself)",
                    names.join(" → ")
                )
            }
        }
    }
}

impl std::error::Error for ParentError {}

/// Checks the pins' parents: each names another pin, and following them always ends.
pub fn validate_parents(pins: &[PinSpec]) -> Result<(), ParentError> {
    for (i, p) in pins.iter().enumerate() {
        let Some(parent) = p.parent else { continue };
        if parent >= pins.len() {
            return Err(ParentError::Missing { pin: i, parent });
        }
        let mut chain = vec![i];
        let mut at = parent;
        loop {
            if chain.contains(&at) {
                chain.push(at);
                return Err(ParentError::Loop(chain));
            }
            chain.push(at);
            match pins[at].parent {
                Some(next) if next < pins.len() => at = next,
                _ => break,
            }
        }
    }
    Ok(())
}

/// The loop's length when no motion is recorded but some pin has keys (s): the sketch's
/// `loop_s` if it has one, else as long as the keys need.
pub fn keyed_loop_s(pins: &[PinSpec], loop_s: Option<f64>) -> Option<f64> {
    let need = pins
        .iter()
        .filter(|p| !p.keys.is_empty())
        .map(|p| keys::loop_s(&p.keys))
        .reduce(f64::max)?;
    Some(loop_s.unwrap_or(need))
}

/// The pins and what plays them.
#[derive(Debug, Clone, Copy)]
pub struct Played<'a> {
    pub pins: &'a [PinSpec],
    /// The recorded motions, one per pin (the timeline's, which an edit may have changed before
    /// the pins have them). A pin being recorded has `None` here and no keys played.
    pub tracks: &'a [Option<Track>],
    /// The master cycle (s); 0 when nothing moves.
    pub cycle_s: f64,
    /// Pins being recorded: the pointer drives them, so they play nothing (and carry nothing).
    pub recording: &'a [usize],
}

impl Played<'_> {
    /// The pin's own motion at `cycles`: recorded, else keyed.
    fn own(&self, i: usize, cycles: f64) -> Option<DVec2> {
        if self.recording.contains(&i) {
            return None;
        }
        if let Some(t) = self.tracks.get(i).and_then(Option::as_ref) {
            return Some(t.at_cycles(cycles));
        }
        let pin = self.pins.get(i)?;
        keys::at(&pin.keys, self.cycle_s, cycles * self.cycle_s)
    }

    /// The pin's parents, nearest first (stopping at a loop or a missing one: files are checked
    /// before they get here, this only keeps a bad list from hanging).
    fn ancestors(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        let mut at = self.pins.get(i).and_then(|p| p.parent);
        let mut left = self.pins.len();
        std::iter::from_fn(move || {
            let a = at.filter(|&a| a < self.pins.len() && a != i && left > 0)?;
            left -= 1;
            at = self.pins[a].parent;
            Some(a)
        })
    }

    /// How far the pin's parents carry it at `cycles` since the loop's start.
    fn carried(&self, i: usize, cycles: f64) -> DVec2 {
        self.ancestors(i)
            .filter_map(|a| Some(self.own(a, cycles)? - self.own(a, 0.0)?))
            .sum()
    }

    /// Whether the pin moves as the loop plays.
    pub fn is_animated(&self, i: usize) -> bool {
        self.own(i, 0.0).is_some()
            || (!self.recording.contains(&i)
                && self.ancestors(i).any(|a| self.own(a, 0.0).is_some()))
    }

    /// The pin's played target at `cycles` master cycles (canvas px); `None` for a pin that
    /// does not move (it stays where it is held) or is being recorded.
    pub fn at(&self, i: usize, cycles: f64) -> Option<DVec2> {
        if !self.is_animated(i) {
            return None;
        }
        let pin = self.pins.get(i)?;
        let own = self
            .own(i, cycles)
            .or_else(|| pin.parent.map(|_| pin.to.unwrap_or(pin.at)))?;
        Some(own + self.carried(i, cycles))
    }

    /// The parents' carry at `cycles`, to take off a position seen on screen to get the pin's
    /// own (a key set or a take recorded while the parent plays).
    pub fn carry(&self, i: usize, cycles: f64) -> DVec2 {
        self.carried(i, cycles)
    }
}
