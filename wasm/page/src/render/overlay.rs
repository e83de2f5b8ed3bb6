//! Tessellates the editor's overlay (shapes in canvas px, widths in screen px) into triangles in
//! clip space for the overlay pipeline: (x, y, r, g, b, a) per vertex.

use glam::DVec2;
use monster_mash::editor::overlay::{Overlay, Shape};
use monster_mash::editor::View;

/// Segments a disc is drawn with.
const DISC_SEGMENTS: usize = 16;

fn push(out: &mut Vec<f32>, p: DVec2, c: [f32; 4]) {
    out.extend_from_slice(&[p.x as f32, p.y as f32, c[0], c[1], c[2], c[3]]);
}

/// The overlay's triangles for `view` (its size gives clip units per screen px).
pub fn tessellate(overlay: &Overlay, view: &View, out: &mut Vec<f32>) {
    out.clear();
    // Clip units per screen px in x and y.
    let px = DVec2::new(2.0 / view.size.x.max(1.0), 2.0 / view.size.y.max(1.0));
    for shape in &overlay.shapes {
        match *shape {
            Shape::Line {
                from,
                to,
                width,
                color,
            } => {
                let a = view.clip_from_canvas(from);
                let b = view.clip_from_canvas(to);
                // The normal in screen px, then back to clip units.
                let d = (b - a) / px;
                let len = d.length();
                if !len.is_finite() {
                    continue;
                }
                let n = if len > 0.0 {
                    DVec2::new(-d.y, d.x) / len
                } else {
                    DVec2::new(0.0, 1.0)
                };
                let o = n * (width as f64 / 2.0) * px;
                let v = [a + o, a - o, b + o, b - o];
                for i in [0, 1, 2, 2, 1, 3] {
                    push(out, v[i], color);
                }
            }
            Shape::Disc {
                centre,
                radius,
                color,
            } => {
                let c = view.clip_from_canvas(centre);
                if !c.is_finite() {
                    continue;
                }
                let r = px * radius as f64;
                for i in 0..DISC_SEGMENTS {
                    let a0 = i as f64 / DISC_SEGMENTS as f64 * std::f64::consts::TAU;
                    let a1 = (i + 1) as f64 / DISC_SEGMENTS as f64 * std::f64::consts::TAU;
                    push(out, c, color);
                    push(out, c + DVec2::new(a0.cos(), a0.sin()) * r, color);
                    push(out, c + DVec2::new(a1.cos(), a1.sin()) * r, color);
                }
            }
        }
    }
}
