//! The depth order the layering constraints keep, when it is not the drawn one.
//!
//! Parts are drawn back to front, and by default a part is in front of every part drawn before
//! it. A layer key (see [`crate::animation::layer_keys`]) turns one pair round for part of the
//! loop. Turning a pair round cannot be done in one frame without a jump: the part in front has
//! to pass through the other in depth. So each turned pair carries a *slack* in [0, 1]: its rows
//! are loosened by that share of the pair's depth reach (both parts' thicknesses and the margin,
//! enough that nothing binds at 1), and the slack falls to 0 over a few frames, so the depth
//! QP moves the parts through each other smoothly instead of at once.
//!
//! Units: parts are model part indices (the drawn order); the slack is a pure number.

/// One pair in an order other than the drawn one, or on its way back to the drawn one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairOrder {
    /// The part kept in front (model part index).
    pub front: u32,
    /// The part kept behind it.
    pub behind: u32,
    /// How loose the pair's rows are: 0 = hard, 1 = loosened by the pair's whole depth reach.
    pub slack: f64,
}

/// Every pair's order: drawn order except for the pairs listed.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LayerOrder {
    pub pairs: Vec<PairOrder>,
}

impl LayerOrder {
    /// The drawn order.
    pub fn drawn() -> LayerOrder {
        LayerOrder::default()
    }

    pub fn is_drawn(&self) -> bool {
        self.pairs.is_empty()
    }

    /// From a flat list `[front, behind, slack, …]` (the page's message); entries that are not
    /// finite, not parts of a model of `parts` parts, or pair a part with itself are dropped.
    pub fn from_flat(flat: &[f64], parts: usize) -> LayerOrder {
        let part = |x: f64| {
            (x.is_finite() && x >= 0.0 && (x as usize) < parts && x.fract() == 0.0)
                .then_some(x as u32)
        };
        let pairs = flat
            .chunks_exact(3)
            .filter_map(|c| {
                let (front, behind) = (part(c[0])?, part(c[1])?);
                (front != behind && c[2].is_finite()).then_some(PairOrder {
                    front,
                    behind,
                    slack: c[2].clamp(0.0, 1.0),
                })
            })
            .collect();
        LayerOrder { pairs }
    }

    /// The flat form [`LayerOrder::from_flat`] reads.
    pub fn to_flat(&self) -> Vec<f64> {
        self.pairs
            .iter()
            .flat_map(|p| [p.front as f64, p.behind as f64, p.slack])
            .collect()
    }

    /// The listed order of the pair {p, q}, if it is listed (the last listing wins).
    fn pair(&self, p: u32, q: u32) -> Option<&PairOrder> {
        self.pairs
            .iter()
            .rev()
            .find(|o| (o.front == p && o.behind == q) || (o.front == q && o.behind == p))
    }

    /// Whether part `p` is kept in front of part `q`.
    pub fn in_front(&self, p: u32, q: u32) -> bool {
        if self.pairs.is_empty() {
            return p > q;
        }
        match self.pair(p, q) {
            Some(o) => o.front == p,
            None => p > q,
        }
    }

    /// The slack of the pair {p, q} (0 for a pair in drawn order).
    pub fn slack(&self, p: u32, q: u32) -> f64 {
        if self.pairs.is_empty() {
            return 0.0;
        }
        self.pair(p, q).map_or(0.0, |o| o.slack)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drawn_order_is_index_order_and_a_listed_pair_turns() {
        let d = LayerOrder::drawn();
        assert!(d.in_front(2, 1) && !d.in_front(1, 2));
        let o = LayerOrder::from_flat(&[0.0, 2.0, 0.25], 3);
        assert!(o.in_front(0, 2) && !o.in_front(2, 0));
        assert!(o.in_front(2, 1), "other pairs keep the drawn order");
        assert_eq!(o.slack(2, 0), 0.25);
        assert_eq!(o.slack(1, 0), 0.0);
    }

    #[test]
    fn bad_entries_are_dropped() {
        let o = LayerOrder::from_flat(
            &[
                0.0,
                0.0,
                0.0,
                1.0,
                9.0,
                0.0,
                f64::NAN,
                1.0,
                0.0,
                1.5,
                0.0,
                0.0,
            ],
            3,
        );
        assert!(o.is_drawn());
        let o = LayerOrder::from_flat(&[1.0, 0.0, 7.0], 3);
        assert_eq!(o.pairs[0].slack, 1.0);
        assert_eq!(LayerOrder::from_flat(&o.to_flat(), 3), o);
    }
}
