//! What is drawn over the model, as shapes in canvas px with widths in screen px: strokes and
//! their merging stretches, the stroke being drawn, pins, trajectories and the rubber band. The
//! renderer tessellates them; the rules of what to show and how live here.

use glam::DVec2;

pub type Rgba = [f32; 4];

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A segment `width` screen px wide.
    Line {
        from: DVec2,
        to: DVec2,
        width: f32,
        color: Rgba,
    },
    /// A filled disc of `radius` screen px.
    Disc {
        centre: DVec2,
        radius: f32,
        color: Rgba,
    },
}

/// Shapes in drawing order (later ones over earlier ones).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overlay {
    pub shapes: Vec<Shape>,
}

pub const INK: Rgba = [0.12, 0.12, 0.14, 1.0];
pub const SELECTED: Rgba = [0.1, 0.3, 0.95, 1.0];
pub const BEHIND_INK: Rgba = [0.55, 0.55, 0.6, 1.0];
pub const BORDER: Rgba = [0.7, 0.7, 0.75, 1.0];
pub const MERGING: Rgba = [0.2, 0.65, 0.3, 0.8];
pub const MERGING_SELECTED: Rgba = [0.05, 0.7, 0.2, 1.0];
pub const MASTER: Rgba = [0.1, 0.6, 0.25, 0.95];
pub const TRAJECTORY: Rgba = [0.15, 0.15, 0.2, 0.9];
pub const PIN_RING: Rgba = [0.05, 0.05, 0.05, 1.0];
pub const PIN_FRONT: Rgba = [0.9, 0.15, 0.15, 1.0];
pub const PIN_BACK: Rgba = [0.95, 0.55, 0.2, 1.0];
pub const BAND: Rgba = [0.05, 0.05, 0.05, 0.9];

impl Overlay {
    pub fn line(&mut self, from: DVec2, to: DVec2, width: f32, color: Rgba) {
        self.shapes.push(Shape::Line {
            from,
            to,
            width,
            color,
        });
    }

    pub fn disc(&mut self, centre: DVec2, radius: f32, color: Rgba) {
        self.shapes.push(Shape::Disc {
            centre,
            radius,
            color,
        });
    }

    /// A closed rectangle outline between two corners.
    pub fn rect(&mut self, a: DVec2, b: DVec2, width: f32, color: Rgba) {
        let c = [a, DVec2::new(b.x, a.y), b, DVec2::new(a.x, b.y)];
        for k in 0..4 {
            self.line(c[k], c[(k + 1) % 4], width, color);
        }
    }

    /// A polyline; with `pressures`, each segment's width follows the pen (1–2.6 px around the
    /// 1.5 px of a mouse).
    pub fn stroke(&mut self, points: &[DVec2], pressures: Option<&[f64]>, color: Rgba) {
        for k in 0..points.len().saturating_sub(1) {
            self.line(points[k], points[k + 1], stroke_width(pressures, k), color);
        }
    }

    /// A trajectory: segments shorter than `min_step` canvas px are merged (a minutes-long take
    /// costs a few hundred segments, not tens of thousands); the segment after `gap` is left
    /// out; closed unless there is a gap.
    pub fn trajectory(
        &mut self,
        points: &[DVec2],
        gap: Option<usize>,
        min_step: f64,
        width: f32,
        color: Rgba,
    ) {
        let n = points.len();
        if n < 2 {
            return;
        }
        let closed = gap.is_none();
        let segments = if closed { n } else { n - 1 };
        let mut from = points[0];
        for k in 0..segments {
            let next = points[(k + 1) % n];
            if Some(k) == gap {
                from = next;
                continue;
            }
            let last = k + 1 == segments || Some(k + 1) == gap;
            if !last && next.distance(from) < min_step {
                continue;
            }
            self.line(from, next, width, color);
            from = next;
        }
    }
}

/// Width (screen px) of segment `k` of a stroke: 1.5 px, or with pen pressure about 1–2.6 px
/// (0.5, a mouse's nominal pressure, draws the usual 1.5 px).
fn stroke_width(pressures: Option<&[f64]>, k: usize) -> f32 {
    let Some(p) = pressures else { return 1.5 };
    let a = p.get(k).copied().unwrap_or(0.5);
    let b = p.get(k + 1).copied().unwrap_or(0.5);
    (1.5 * (0.6 + 0.8 * (a + b) / 2.0)) as f32
}
