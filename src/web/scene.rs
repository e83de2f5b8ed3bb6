//! The page's wasm object: the renderer plus the model the workers solve (for picking pins and
//! drawing), composing each frame from the latest xy and z.

use crate::render::{Renderer, MESH_FLOATS};
use glam::{DVec3, Mat4};
use wasm_bindgen::prelude::*;

/// Part colours (linear-ish RGB), cycled.
const PALETTE: [[f32; 3]; 8] = [
    [0.93, 0.55, 0.36],
    [0.45, 0.72, 0.42],
    [0.40, 0.58, 0.88],
    [0.90, 0.78, 0.35],
    [0.78, 0.47, 0.80],
    [0.38, 0.78, 0.78],
    [0.85, 0.45, 0.52],
    [0.62, 0.62, 0.66],
];

#[wasm_bindgen]
pub struct Scene {
    renderer: Renderer,
    positions: Vec<DVec3>,
    faces: Vec<[u32; 3]>,
    colors: Vec<[f32; 3]>,
    vertex_buffer: Vec<f32>,
}

#[wasm_bindgen]
impl Scene {
    /// Creates the renderer on `canvas` (WebGPU, or WebGL2 with `force_webgl`).
    pub async fn create(
        canvas: web_sys::HtmlCanvasElement,
        force_webgl: bool,
    ) -> Result<Scene, JsValue> {
        super::panic::install();
        let renderer = Renderer::new(canvas, force_webgl)
            .await
            .map_err(|e| JsValue::from_str(&e))?;
        Ok(Scene {
            renderer,
            positions: Vec::new(),
            faces: Vec::new(),
            colors: Vec::new(),
            vertex_buffer: Vec::new(),
        })
    }

    /// "webgpu" or "webgl2".
    #[wasm_bindgen(getter)]
    pub fn backend(&self) -> String {
        self.renderer.backend.to_string()
    }

    /// The GPU device was lost: the page should replace the canvas and create a new scene.
    #[wasm_bindgen(getter, js_name = deviceLost)]
    pub fn device_lost(&self) -> bool {
        self.renderer.is_lost()
    }

    /// Loses the device on purpose (`?test` recovery tests).
    #[wasm_bindgen(js_name = loseDevice)]
    pub fn lose_device(&self) {
        self.renderer.lose_device();
    }

    pub fn resize(&mut self, w: u32, h: u32) {
        self.renderer.resize(w, h);
    }

    /// Sets the model: rest positions (xyz px), indices, per-face part.
    #[wasm_bindgen(js_name = setModel)]
    pub fn set_model(&mut self, positions: &[f32], indices: &[u32], face_part: &[u32]) {
        let n = positions.len() / 3;
        self.positions = positions
            .chunks_exact(3)
            .map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64))
            .collect();
        self.faces = indices
            .chunks_exact(3)
            .map(|c| [c[0], c[1], c[2]])
            .collect();
        self.colors = vec![PALETTE[0]; n];
        for (f, &p) in self.faces.iter().zip(face_part) {
            for &v in f {
                if (v as usize) < n {
                    self.colors[v as usize] = PALETTE[p as usize % PALETTE.len()];
                }
            }
        }
        self.fill_vertices();
        self.renderer.set_mesh(&self.vertex_buffer, indices);
    }

    /// Clears the model (draw mode with nothing inflated).
    #[wasm_bindgen(js_name = clearModel)]
    pub fn clear_model(&mut self) {
        self.positions.clear();
        self.faces.clear();
        self.renderer.set_mesh(&[], &[]);
    }

    /// Composes the current positions from the latest xy (interleaved) and z.
    #[wasm_bindgen(js_name = updatePositions)]
    pub fn update_positions(&mut self, xy: &[f32], z: &[f32]) {
        let n = self.positions.len();
        if xy.len() != 2 * n || z.len() != n {
            return;
        }
        for i in 0..n {
            let (x, y, zz) = (xy[2 * i] as f64, xy[2 * i + 1] as f64, z[i] as f64);
            if x.is_finite() && y.is_finite() && zz.is_finite() {
                self.positions[i] = DVec3::new(x, y, zz);
            }
        }
        self.fill_vertices();
        self.renderer.update_mesh(&self.vertex_buffer);
    }

    fn fill_vertices(&mut self) {
        let normals = crate::formats::space::vertex_normals(&self.positions, &self.faces);
        self.vertex_buffer.clear();
        self.vertex_buffer
            .reserve(self.positions.len() * MESH_FLOATS);
        for ((p, n), c) in self.positions.iter().zip(&normals).zip(&self.colors) {
            self.vertex_buffer.extend_from_slice(&[
                p.x as f32, p.y as f32, p.z as f32, n.x as f32, n.y as f32, n.z as f32,
            ]);
            self.vertex_buffer.extend_from_slice(c);
        }
    }

    /// Current positions (xyz, px), for picking and tests.
    pub fn positions(&self) -> js_sys::Float32Array {
        let v: Vec<f32> = self
            .positions
            .iter()
            .flat_map(|p| p.as_vec3().to_array())
            .collect();
        js_sys::Float32Array::from(&v[..])
    }

    /// The image to trace over (RGBA8, `w × h`); an empty array clears it.
    #[wasm_bindgen(js_name = setImage)]
    pub fn set_image(&mut self, w: u32, h: u32, rgba: &[u8]) {
        self.renderer
            .set_image((!rgba.is_empty()).then_some((w, h, rgba)));
    }

    /// Places the image: clip-space rectangle (x0, y0, x1, y1) and opacity.
    #[wasm_bindgen(js_name = placeImage)]
    pub fn place_image(&mut self, x0: f32, y0: f32, x1: f32, y1: f32, opacity: f32) {
        self.renderer.place_image([x0, y0, x1, y1], opacity);
    }

    #[wasm_bindgen(js_name = setOverlay)]
    pub fn set_overlay(&mut self, vertices: &[f32]) {
        self.renderer.set_overlay(vertices);
    }

    /// Draws. `clip_from_model` is column-major (16 floats); the view rotation for normals is
    /// derived from it by the caller and passed as `view_from_model`.
    pub fn render(
        &mut self,
        clip_from_model: &[f32],
        view_from_model: &[f32],
        mesh_alpha: f32,
    ) -> Result<(), JsValue> {
        self.renderer
            .render(
                mat4(clip_from_model),
                mat4(view_from_model),
                [0.94, 0.94, 0.95],
                mesh_alpha,
            )
            .map_err(|e| JsValue::from_str(&e))
    }

    /// Renders offscreen at `w × h` and returns RGBA8 pixels, rows top to bottom.
    #[wasm_bindgen(js_name = renderPixels)]
    pub async fn render_pixels(
        &mut self,
        clip_from_model: Vec<f32>,
        view_from_model: Vec<f32>,
        mesh_alpha: f32,
        w: u32,
        h: u32,
    ) -> Result<Vec<u8>, JsValue> {
        self.renderer
            .render_pixels(
                mat4(&clip_from_model),
                mat4(&view_from_model),
                [0.94, 0.94, 0.95],
                mesh_alpha,
                w,
                h,
            )
            .await
            .map_err(|e| JsValue::from_str(&e))
    }

    /// Picks the surface under a model-space point (px): `[face, w0, w1, w2, depth]` of the
    /// front-most (or back-most) triangle, or `undefined`.
    pub fn pick(&self, x: f64, y: f64, back: bool) -> Option<Vec<f64>> {
        self.pick_with(glam::DVec2::new(x, y), back, |p| p)
    }

    /// Picks the surface under a point of a turned view: `view_from_model` (column-major 4×4,
    /// px, z into the screen) maps the model before the test, so the triangle found is the one
    /// the user sees under the pointer, whatever its depth. Same result layout as `pick`; the
    /// depth is the view's.
    #[wasm_bindgen(js_name = pickInView)]
    pub fn pick_in_view(
        &self,
        x: f64,
        y: f64,
        back: bool,
        view_from_model: &[f32],
    ) -> Option<Vec<f64>> {
        let m = mat4(view_from_model).as_dmat4();
        self.pick_with(glam::DVec2::new(x, y), back, |p| m.transform_point3(p))
    }

    fn pick_with(
        &self,
        p: glam::DVec2,
        back: bool,
        view_from_model: impl Fn(glam::DVec3) -> glam::DVec3,
    ) -> Option<Vec<f64>> {
        let mut best: Option<(u32, [f64; 3], f64)> = None;
        for (fi, f) in self.faces.iter().enumerate() {
            let [a, b, c] = f.map(|i| view_from_model(self.positions[i as usize]));
            let lo = a.min(b).min(c);
            let hi = a.max(b).max(c);
            if p.x < lo.x || p.y < lo.y || p.x > hi.x || p.y > hi.y {
                continue;
            }
            let Some(w) = crate::geometry::triangle_grid::barycentric(
                p,
                a.truncate(),
                b.truncate(),
                c.truncate(),
            ) else {
                continue;
            };
            if w.iter().any(|&x| x < 0.0) {
                continue;
            }
            let z = w[0] * a.z + w[1] * b.z + w[2] * c.z;
            let better = best.is_none_or(|(_, _, bz)| if back { z > bz } else { z < bz });
            if better {
                best = Some((fi as u32, w, z));
            }
        }
        best.map(|(f, w, z)| vec![f as f64, w[0], w[1], w[2], z])
    }

    /// The vertices of face `f`.
    #[wasm_bindgen(js_name = faceVertices)]
    pub fn face_vertices(&self, f: u32) -> Vec<u32> {
        self.faces
            .get(f as usize)
            .map(|t| t.to_vec())
            .unwrap_or_default()
    }
}

/// A column-major 4×4 matrix from JS (identity if malformed).
fn mat4(v: &[f32]) -> Mat4 {
    if v.len() == 16 {
        Mat4::from_cols_slice(v)
    } else {
        Mat4::IDENTITY
    }
}
