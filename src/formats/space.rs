//! Output coordinate spaces.
//!
//! - **model** / `canvas`: canvas px, x right, y down, z into the screen (front = smaller z).
//! - **export**: metres (1 px = 0.01 m, the reference's scale), +Y up, +Z toward the viewer,
//!   centred on the model's bounding-box centre. The map `export_from_model` is a rotation by π
//!   about x plus scale and translation, so windings (outward normals) are kept.

use crate::mesh::Model;
use glam::{DMat4, DVec3};

/// Metres per canvas pixel in export space.
pub const METRES_PER_PX: f64 = 0.01;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Space {
    Canvas,
    Export,
}

impl Space {
    pub fn parse(s: &str) -> Option<Space> {
        match s {
            "canvas" => Some(Space::Canvas),
            "export" => Some(Space::Export),
            _ => None,
        }
    }
}

/// The transform from model space to `space` for this model.
pub fn space_from_model(model: &Model, space: Space) -> DMat4 {
    match space {
        Space::Canvas => DMat4::IDENTITY,
        Space::Export => export_from_model(model),
    }
}

/// Model (canvas px, y down, z into screen) → export (m, Y up, Z toward viewer, centred).
pub fn export_from_model(model: &Model) -> DMat4 {
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for p in &model.positions {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let centre = if lo.x <= hi.x {
        0.5 * (lo + hi)
    } else {
        DVec3::ZERO
    };
    DMat4::from_scale(DVec3::new(METRES_PER_PX, -METRES_PER_PX, -METRES_PER_PX))
        * DMat4::from_translation(-centre)
}

/// Area-weighted vertex normals (outward), in the space the positions are in.
pub fn vertex_normals(positions: &[DVec3], faces: &[[u32; 3]]) -> Vec<DVec3> {
    let mut n = vec![DVec3::ZERO; positions.len()];
    for f in faces {
        let [a, b, c] = f.map(|i| positions[i as usize]);
        let fn_ = (b - a).cross(c - a);
        for &v in f {
            n[v as usize] += fn_;
        }
    }
    n.iter()
        .map(|v| {
            let l = v.length();
            if l > 0.0 && l.is_finite() {
                *v / l
            } else {
                DVec3::Z
            }
        })
        .collect()
}
