//! A small picture of a project for the list of stored projects: the parts' outlines filled
//! in their colours, back to front, as SVG. Built here from the document so the page never
//! reads a drawing itself; it holds numbers only (no names), so it is safe to show as an image.

use super::Editor;
use crate::formats::palette::part_color;
use glam::DVec2;
use std::fmt::Write;

/// Points kept per outline: enough for a thumbnail, small enough to store hundreds of them.
const MAX_POINTS_PER_PART: usize = 64;

impl Editor {
    /// The drawing fitted into `width × height` px (aspect kept, centred) as an SVG document.
    /// An empty drawing gives an empty picture of that size.
    pub fn thumbnail_svg(&self, width: u32, height: u32) -> String {
        let (w, h) = (f64::from(width.max(1)), f64::from(height.max(1)));
        let parts = self.doc.parts();
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        for p in parts.iter().flat_map(|p| &p.points) {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        let mut svg = format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">"
        );
        let extent = hi - lo;
        if extent.x.is_finite() && extent.y.is_finite() && extent.max_element() > 0.0 {
            let margin = 0.08 * w.min(h);
            let s = ((w - 2.0 * margin) / extent.x.max(1e-9))
                .min((h - 2.0 * margin) / extent.y.max(1e-9));
            let offset = DVec2::new(w, h) * 0.5 - (lo + hi) * 0.5 * s;
            for (i, p) in parts.iter().enumerate() {
                if p.points.len() < 3 {
                    continue;
                }
                let step = p.points.len().div_ceil(MAX_POINTS_PER_PART);
                let [r, g, b] = part_color(i).map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8);
                let _ = write!(svg, "<polygon fill=\"rgb({r},{g},{b})\" stroke=\"#333\" stroke-width=\"1\" stroke-linejoin=\"round\" points=\"");
                for q in p.points.iter().step_by(step) {
                    let q = *q * s + offset;
                    let _ = write!(svg, "{:.1},{:.1} ", q.x, q.y);
                }
                svg.push_str("\"/>");
            }
        }
        svg.push_str("</svg>");
        svg
    }
}
