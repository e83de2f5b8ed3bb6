//! Monster Mash for the web — the pure-Rust core.
//!
//! Layers, data flowing down only: [`sketch`] (strokes, depth order, clean-up, merging
//! boundaries) → [`mesh`] (triangulation, stitching, topology) → [`inflate`] (Poisson height
//! field, seam closing) → [`formats`] (OBJ, glTF). [`reconstruct`] runs the modeling pipeline
//! end to end. Nothing here touches the web; the browser layer wraps it.
//!
//! Spaces: **canvas** px (x right, y down) for sketches; **model** = canvas px with z into the
//! screen (front = smaller z) for meshes; **export** = metres, Y up, Z toward the viewer.

// Numeric code indexes several parallel arrays by one vertex or face id; iterator chains would
// hide that.
#![allow(clippy::needless_range_loop)]

pub mod animation;
pub mod bake;
#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
pub mod clock;
pub mod editor;
pub mod formats;
#[cfg(not(target_arch = "wasm32"))]
pub mod fuzz;
pub mod geometry;
pub mod inflate;
pub mod linalg;
pub mod mesh;
pub mod parallel;
pub mod reconstruct;
pub mod sketch;
pub mod solver;
