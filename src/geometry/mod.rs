//! Plane geometry shared by the sketch and mesh layers: orientation tests, polygons and a
//! triangle-location grid. Everything here is in canvas pixels (x right, y down).

pub mod band_index;
pub mod polygon;
pub mod triangle_grid;
