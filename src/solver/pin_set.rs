//! The pins a solver holds, as the editor states them: pins by where they were pressed on the
//! settled model (`at`, side, part — bound here, once, and kept while the model stays), and
//! temporary pulls already bound to a face by the editor. Turned into vertex targets with
//! [`super::pins::targets`], which holds each vertex once.

use super::pins::{bind, pick_grid, targets, PinBinding, VertexTarget};
use crate::geometry::triangle_grid::TriangleGrid;
use crate::mesh::Model;
use crate::sketch::{PinSpec, Side};
use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// A pin as the editor sends it (canvas px).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PinRequest {
    pub id: u64,
    pub at: [f64; 2],
    pub to: [f64; 2],
    #[serde(default = "front")]
    pub side: Side,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub part: Option<String>,
}

fn front() -> Side {
    Side::Front
}

/// A pull of inflate mode: bound by the editor to `face` at barycentric `weights`, whose
/// corners were at `corners` (xy px) when it was pressed; dragged to `to`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PullRequest {
    pub id: u64,
    pub face: u32,
    pub weights: [f64; 3],
    pub corners: [[f64; 2]; 3],
    pub to: [f64; 2],
}

/// Everything the xy solver should hold now.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PinsMessage {
    #[serde(default)]
    pub pins: Vec<PinRequest>,
    #[serde(default)]
    pub pulls: Vec<PullRequest>,
}

/// Binds pins on one settled model and keeps the bindings (a pin is bound again only when
/// where it was pressed, its side or its part change).
pub struct PinSet {
    settled: Model,
    grid: TriangleGrid,
    bound: HashMap<u64, (PinKey, Option<PinBinding>)>,
}

#[derive(Debug, Clone, PartialEq)]
struct PinKey {
    at: [f64; 2],
    side: Side,
    part: Option<String>,
}

/// The targets of one message, and what could not be held.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Targets {
    /// (vertex, target xy px), each vertex once.
    pub targets: Vec<(u32, DVec2)>,
    /// Pins with no surface under them on the settled model (their part is gone).
    pub lost: Vec<u64>,
}

impl PinSet {
    /// Pins for `settled`: the model at rest with its depth order settled (binding picks the
    /// front-most or back-most surface, so it must see the settled depths).
    pub fn new(settled: Model) -> Self {
        PinSet {
            grid: pick_grid(&settled),
            settled,
            bound: HashMap::new(),
        }
    }

    pub fn model(&self) -> &Model {
        &self.settled
    }

    /// The vertex targets for `msg`.
    pub fn targets(&mut self, msg: &PinsMessage) -> Targets {
        let mut pairs: Vec<(PinBinding, Option<DVec2>)> = Vec::new();
        let mut lost = Vec::new();
        let mut seen = Vec::with_capacity(msg.pins.len());
        for p in &msg.pins {
            seen.push(p.id);
            let key = PinKey {
                at: p.at,
                side: p.side,
                part: p.part.clone(),
            };
            let fresh = self.bound.get(&p.id).is_none_or(|(k, _)| *k != key);
            if fresh {
                let spec = PinSpec {
                    part: p.part.clone(),
                    side: p.side,
                    ..PinSpec::at(DVec2::from(p.at))
                };
                let b = bind(&self.settled, &self.grid, &spec).ok();
                self.bound.insert(p.id, (key, b));
            }
            match self.bound.get(&p.id).and_then(|(_, b)| *b) {
                Some(b) if finite(p.to) => pairs.push((b, Some(DVec2::from(p.to)))),
                Some(_) => {}
                None => lost.push(p.id),
            }
        }
        self.bound.retain(|id, _| seen.contains(id));
        for q in &msg.pulls {
            let n = self.settled.faces.len();
            if q.face as usize >= n || !finite(q.to) || !q.weights.iter().all(|w| w.is_finite()) {
                continue;
            }
            let corners = q.corners.map(|c| DVec2::from(c).extend(0.0));
            if !corners.iter().all(|c| c.is_finite()) {
                continue;
            }
            let point: DVec3 = (0..3).map(|k| corners[k] * q.weights[k]).sum();
            pairs.push((
                PinBinding {
                    face: q.face,
                    weights: q.weights,
                    point,
                    corners,
                },
                Some(DVec2::from(q.to)),
            ));
        }
        let (t, _) = targets(&self.settled, &pairs);
        Targets {
            targets: t
                .into_iter()
                .map(|(v, xy, _): VertexTarget| (v, xy))
                .collect(),
            lost,
        }
    }
}

fn finite(p: [f64; 2]) -> bool {
    p[0].is_finite() && p[1].is_finite()
}
