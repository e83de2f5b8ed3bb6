//! Control pins bound to the surface of the settled model, and the vertex targets they impose.
//!
//! A pin binds to a barycentric point of a triangle: the front-most triangle under the pressed
//! point (the back-most with `side: back`, or one of a named part's). Dragging it translates the
//! triangle's three vertices with it, so the pin point follows the pointer exactly, with no snap
//! to a vertex.

use crate::geometry::triangle_grid::TriangleGrid;
use crate::mesh::Model;
use crate::sketch::{PinSpec, Side};
use glam::{DVec2, DVec3};
use std::fmt;

/// Where a pin holds the surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PinBinding {
    pub face: u32,
    pub weights: [f64; 3],
    /// The bound point at binding time (model px).
    pub point: DVec3,
    /// The triangle's vertices at binding time.
    pub corners: [DVec3; 3],
}

/// Why a pin could not be bound.
#[derive(Debug, Clone, PartialEq)]
pub enum PinError {
    /// No surface under the point (canvas px).
    OffMesh(DVec2),
    /// The named part does not exist or has no surface under the point.
    NotOnPart(String),
}

impl fmt::Display for PinError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PinError::OffMesh(p) => write!(f, "no surface under ({:.1}, {:.1})", p.x, p.y),
            PinError::NotOnPart(n) => write!(f, "part \"{n}\" has no surface under the pin"),
        }
    }
}

/// Binds a pin on `model` (its current, settled positions).
pub fn bind(model: &Model, grid: &TriangleGrid, spec: &PinSpec) -> Result<PinBinding, PinError> {
    let xy = model.positions_2d();
    let part = match &spec.part {
        Some(name) => Some(
            model
                .parts
                .iter()
                .position(|p| &p.name == name)
                .ok_or_else(|| PinError::NotOnPart(name.clone()))?,
        ),
        None => None,
    };
    let mut best: Option<(u32, [f64; 3], f64)> = None;
    for (f, w) in grid.locate_all(spec.at, &xy, &model.faces, 1e-9) {
        let surface = &model.surfaces[model.face_surface[f as usize] as usize];
        if part.is_some_and(|p| p != surface.part) {
            continue;
        }
        let t = model.faces[f as usize];
        let z: f64 = (0..3)
            .map(|k| w[k] * model.positions[t[k] as usize].z)
            .sum();
        let better = match best {
            None => true,
            Some((_, _, bz)) => match spec.side {
                Side::Front => z < bz,
                Side::Back => z > bz,
            },
        };
        if better {
            best = Some((f, w, z));
        }
    }
    let (face, weights, _) = best.ok_or_else(|| match &spec.part {
        Some(n) => PinError::NotOnPart(n.clone()),
        None => PinError::OffMesh(spec.at),
    })?;
    let corners = model.faces[face as usize].map(|v| model.positions[v as usize]);
    let point = corners[0] * weights[0] + corners[1] * weights[1] + corners[2] * weights[2];
    Ok(PinBinding {
        face,
        weights,
        point,
        corners,
    })
}

/// A grid for binding pins on `model` (xy of its current positions).
pub fn pick_grid(model: &Model) -> TriangleGrid {
    TriangleGrid::build(&model.positions_2d(), &model.faces, 16.0)
}

/// (vertex, target xy px, target depth for xyz pins).
pub type VertexTarget = (u32, DVec2, Option<f64>);

/// The usable vertex targets of a pin set given to a solver: in-range vertices with finite
/// targets, one per vertex, the first winning (as [`targets`] does). A vertex listed twice would
/// otherwise have its couplings eliminated twice from the right-hand side and wreck the pose.
pub fn first_per_vertex<T: Copy>(
    pins: &[(u32, T)],
    vertex_count: usize,
    finite: impl Fn(&T) -> bool,
) -> Vec<(u32, T)> {
    let mut seen = vec![false; vertex_count];
    let mut out = Vec::with_capacity(pins.len());
    for &(v, t) in pins {
        if let Some(s) = seen.get_mut(v as usize) {
            if !*s && finite(&t) {
                *s = true;
                out.push((v, t));
            }
        }
    }
    out
}

/// Vertex targets for pins moved to `to` (xy px; `None` = held where bound). When two pins hold
/// one vertex the first wins and the pair is reported as conflicting (indices into `pins`).
pub fn targets(
    model: &Model,
    pins: &[(PinBinding, Option<DVec2>)],
) -> (Vec<VertexTarget>, Vec<(usize, usize)>) {
    let mut owner: std::collections::HashMap<u32, (usize, DVec2)> = Default::default();
    let mut out = Vec::new();
    let mut conflicts = Vec::new();
    for (i, (b, to)) in pins.iter().enumerate() {
        let shift = to.map(|t| t - b.point.truncate()).unwrap_or(DVec2::ZERO);
        for (k, &v) in model.faces[b.face as usize].iter().enumerate() {
            let target = b.corners[k].truncate() + shift;
            match owner.get(&v) {
                Some(&(j, other)) => {
                    if other.distance(target) > 1e-6 && !conflicts.contains(&(j, i)) {
                        conflicts.push((j, i));
                    }
                }
                None => {
                    owner.insert(v, (i, target));
                    out.push((v, target, None));
                }
            }
        }
    }
    (out, conflicts)
}
