//! The mesh layer: per-side triangulations stitched into closed, oriented, manifold surfaces.
//!
//! A [`Model`] lives in **model space**: canvas pixels, x right, y down, z into the screen (the
//! front surface has the smaller z), faces wound so normals point out of the solid.

pub mod crease;
pub mod packet;
pub mod rim;
pub mod stitch;
pub mod topology;
pub mod triangulate;
pub mod unfold;

use crate::sketch::Side;
use glam::{DVec2, DVec3};

/// What a vertex is to the inflation and the solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VertexRole {
    /// On a part's drawn contour (shared by its front and back): height 0 at inflation, and the
    /// vertices the layering constraints act on.
    Contour,
    /// On a seam where a part joins its host (including the closed other-side seam).
    Seam,
    Interior,
    /// On a part's drawn contour within [`stitch::JOINING_CONTOUR_PX`] of a seam end, where the
    /// part grows out of its host: height 0 at inflation like any contour, but no layering
    /// constraint holds it in front of (or behind) the host, because there the host's surface
    /// *is* the joint. Held in front of the host's surface dimpled round the seam end, these
    /// vertices dragged the child's other side through the host's lip and folded it.
    Joining,
}

impl VertexRole {
    /// On a drawn contour (shared by the part's front and back), joining or not.
    pub fn is_contour(self) -> bool {
        matches!(self, VertexRole::Contour | VertexRole::Joining)
    }
}

/// One named surface: a part's front or back.
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    pub part: usize,
    pub side: Side,
}

/// One part of the model, in sketch order (back to front).
#[derive(Debug, Clone, PartialEq)]
pub struct ModelPart {
    pub name: String,
    /// Index of the part in the sketch.
    pub sketch_index: usize,
    pub inflation: f64,
    /// Factor on the part's ARAP energy (see [`crate::sketch::PartStroke::stiffness`]).
    pub stiffness: f64,
    /// Its breathing, if it breathes (see [`crate::sketch::breathing`]).
    pub breathing: Option<crate::sketch::breathing::Breathing>,
}

/// A seam where `child` joins `host`'s surface on `side`, as merged vertex ids along the run
/// (first and last are the shared end points).
#[derive(Debug, Clone, PartialEq)]
pub struct Seam {
    pub child: usize,
    pub host: usize,
    pub side: Side,
    pub vertices: Vec<u32>,
    /// The other-side seam, closed onto the host's other lip (same end points).
    pub closed: Vec<u32>,
}

/// A closed part lying on another part: each anchor ties one of the part's contour vertices to a
/// barycentric point of a host triangle (rest pose) for the solver's equality constraints.
#[derive(Debug, Clone, PartialEq)]
pub struct Attachment {
    pub part: usize,
    pub host: usize,
    pub host_side: Side,
    /// (vertex, host face, barycentric weights).
    pub anchors: Vec<(u32, u32, [f64; 3])>,
}

/// An inflated model in model space (see the module docs).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Model {
    pub positions: Vec<DVec3>,
    pub faces: Vec<[u32; 3]>,
    /// Per face: index into `surfaces`.
    pub face_surface: Vec<u32>,
    pub surfaces: Vec<Surface>,
    pub parts: Vec<ModelPart>,
    /// Per vertex: index into `parts` of the part that owns it.
    pub vertex_part: Vec<u32>,
    pub vertex_role: Vec<VertexRole>,
    pub seams: Vec<Seam>,
    pub attachments: Vec<Attachment>,
}

impl Model {
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// The planar (x, y) positions, px.
    pub fn positions_2d(&self) -> Vec<DVec2> {
        self.positions.iter().map(|p| p.truncate()).collect()
    }

    /// Index of the surface of `part` on `side`, if it has faces.
    pub fn surface_index(&self, part: usize, side: Side) -> Option<usize> {
        self.surfaces
            .iter()
            .position(|s| s.part == part && s.side == side)
    }

    /// Signed volume Σ p0·(p1×p2)/6 (px³); positive for outward-wound closed surfaces.
    pub fn volume(&self) -> f64 {
        topology::signed_volume(&self.positions, &self.faces)
    }
}
