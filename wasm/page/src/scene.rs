//! The page's renderer object: draws what the editor shows — the background image, its model
//! at the newest solved positions (textured with the tracing image when asked), the tracing
//! image and the overlay — with its view's transforms.

use crate::editor::WebEditor;
use crate::render::{overlay, Renderer, MESH_FLOATS};
use glam::{DVec2, DVec3, Mat4};
use monster_mash::editor::{Editor, ModelView};
use monster_mash::formats::texture::Placement;
use wasm_bindgen::prelude::*;

const BACKGROUND: [f64; 3] = [0.94, 0.94, 0.95];

#[wasm_bindgen]
pub struct Scene {
    renderer: Renderer,
    /// (generation, revision) of the editor's model last uploaded.
    synced: Option<(u64, u64)>,
    positions: Vec<DVec3>,
    faces: Vec<[u32; 3]>,
    colors: Vec<[f32; 3]>,
    /// Per vertex: the tracing image's uv of its rest xy (the x-ray projection).
    uvs: Vec<[f32; 2]>,
    vertex_buffer: Vec<f32>,
    overlay_buffer: Vec<f32>,
    /// `renderPixels` clears to a transparent background (PNG exports).
    transparent: bool,
}

#[wasm_bindgen]
impl Scene {
    /// Creates the renderer on `canvas` (WebGPU, or WebGL2 with `force_webgl`).
    pub async fn create(
        canvas: web_sys::HtmlCanvasElement,
        force_webgl: bool,
    ) -> Result<Scene, JsValue> {
        mm_bridge::install();
        let renderer = Renderer::new(canvas, force_webgl)
            .await
            .map_err(|e| JsValue::from_str(&e))?;
        Ok(Scene {
            renderer,
            synced: None,
            positions: Vec::new(),
            faces: Vec::new(),
            colors: Vec::new(),
            uvs: Vec::new(),
            vertex_buffer: Vec::new(),
            overlay_buffer: Vec::new(),
            transparent: false,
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

    /// The drawing buffer's size (device px).
    pub fn resize(&mut self, w: u32, h: u32) {
        self.renderer.resize(w, h);
    }

    /// The image to trace over (RGBA8, `w × h`); an empty array clears it.
    #[wasm_bindgen(js_name = setImage)]
    pub fn set_image(&mut self, w: u32, h: u32, rgba: &[u8]) {
        self.renderer
            .set_image((!rgba.is_empty()).then_some((w, h, rgba)));
    }

    /// The image behind the model and the sketch (RGBA8, `w × h`, fitted to the canvas like
    /// the tracing image); an empty array clears it.
    #[wasm_bindgen(js_name = setBackground)]
    pub fn set_background(&mut self, w: u32, h: u32, rgba: &[u8]) {
        self.renderer
            .set_background((!rgba.is_empty()).then_some((w, h, rgba)));
    }

    /// Draws a frame of what `editor` shows.
    pub fn draw(&mut self, editor: &mut WebEditor) -> Result<(), JsValue> {
        let e = editor.core_mut();
        self.sync_surface(e);
        self.renderer
            .place_background(e.background_placement().unwrap_or([0.0; 4]));
        overlay::tessellate(&e.overlay(), e.view(), &mut self.overlay_buffer);
        self.renderer.set_overlay(&self.overlay_buffer);
        match e.image_placement() {
            Some((rect, opacity)) => self.renderer.place_image(rect, opacity),
            None => self.renderer.place_image([0.0; 4], 0.0),
        }
        let view = e.view();
        self.renderer
            .render(
                view.clip_from_model(),
                view.eye_from_model(),
                BACKGROUND,
                e.mesh_alpha(),
            )
            .map_err(|e| JsValue::from_str(&e))
    }

    /// Whether `renderPixels` leaves the background transparent (alpha 0) instead of the
    /// page's grey.
    #[wasm_bindgen(setter)]
    pub fn set_transparent(&mut self, on: bool) {
        self.transparent = on;
    }

    /// Gets ready for `renderPixels` of what `editor` shows, for a PNG of the view: its model at
    /// the newest positions, without the overlay (pins, strokes) and the tracing image. The next
    /// `draw` puts them back.
    #[wasm_bindgen(js_name = prepareSnapshot)]
    pub fn prepare_snapshot(&mut self, editor: &mut WebEditor) {
        let e = editor.core_mut();
        self.sync_surface(e);
        self.renderer.set_overlay(&[]);
        self.renderer.place_image([0.0; 4], 0.0);
        self.renderer.place_background([0.0; 4]);
    }

    /// Sets a model directly: rest positions (xyz px), indices, per-face part (for tests of the
    /// renderer alone).
    #[wasm_bindgen(js_name = setModel)]
    pub fn set_model(&mut self, positions: &[f32], indices: &[u32], face_part: &[u32]) {
        self.positions = positions
            .chunks_exact(3)
            .map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64))
            .collect();
        self.faces = indices
            .chunks_exact(3)
            .map(|c| [c[0], c[1], c[2]])
            .collect();
        self.colors = colors(self.positions.len(), &self.faces, face_part);
        self.uvs = vec![[0.0; 2]; self.positions.len()];
        self.fill_vertices();
        self.renderer.set_mesh(&self.vertex_buffer, indices);
        self.synced = None;
    }

    /// A baked frame of the mesh last given to `setModel`: its positions (xyz model px, as many
    /// vertices); the normals follow, the colours and uvs stay. Anything else is ignored.
    #[wasm_bindgen(js_name = setPositions)]
    pub fn set_positions(&mut self, positions: &[f32]) {
        if positions.len() != 3 * self.positions.len() {
            return;
        }
        for (p, c) in self.positions.iter_mut().zip(positions.chunks_exact(3)) {
            *p = DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64);
        }
        self.fill_vertices();
        self.renderer.update_mesh(&self.vertex_buffer);
    }

    /// Draws the mesh last given to `setModel` the way `editor` draws its own model (a video's
    /// frames look like the view): the tracing image projected onto it by each vertex's `rest`
    /// position (xyz model px, the x-ray uvs of the editor's model) when the editor textures,
    /// and its shading toggle.
    #[wasm_bindgen(js_name = styleLike)]
    pub fn style_like(&mut self, editor: &mut WebEditor, rest: &[f32]) {
        let e = editor.core_mut();
        let canvas = e.canvas_size();
        let rest: Vec<DVec3> = rest
            .chunks_exact(3)
            .map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64))
            .collect();
        if rest.len() == self.positions.len() {
            if let Some(p) = Placement::contain(canvas, canvas) {
                self.uvs = p.uvs(&rest);
            }
        }
        let style = e.surface_style();
        self.renderer.texture = style.texture;
        self.renderer.shading = style.shading;
        self.fill_vertices();
        self.renderer.update_mesh(&self.vertex_buffer);
    }

    /// Renders offscreen at `w × h` with the given transforms (column-major 4×4) and returns
    /// RGBA8 pixels, rows top to bottom.
    #[wasm_bindgen(js_name = renderPixels)]
    pub async fn render_pixels(
        &mut self,
        clip_from_model: Vec<f32>,
        eye_from_model: Vec<f32>,
        mesh_alpha: f32,
        w: u32,
        h: u32,
    ) -> Result<Vec<u8>, JsValue> {
        self.renderer
            .render_pixels(
                mat4(&clip_from_model),
                mat4(&eye_from_model),
                [
                    BACKGROUND[0],
                    BACKGROUND[1],
                    BACKGROUND[2],
                    if self.transparent { 0.0 } else { 1.0 },
                ],
                mesh_alpha,
                w,
                h,
            )
            .await
            .map_err(|e| JsValue::from_str(&e))
    }
}

impl Scene {
    /// The model at its newest positions and the surface style (texture, shading) the editor
    /// asks for: what both a frame and a snapshot draw.
    fn sync_surface(&mut self, e: &mut Editor) {
        let canvas = e.canvas_size();
        self.sync(e.model(), canvas);
        let style = e.surface_style();
        self.renderer.texture = style.texture;
        self.renderer.shading = style.shading;
    }

    /// Uploads the editor's model when it changed: the whole mesh for a new build, the
    /// vertices (positions, normals) for new solved positions.
    fn sync(&mut self, model: Option<&ModelView>, canvas: DVec2) {
        let Some(m) = model else {
            if self.synced.is_some() || !self.faces.is_empty() {
                self.positions.clear();
                self.faces.clear();
                self.renderer.set_mesh(&[], &[]);
                self.synced = None;
            }
            return;
        };
        let key = (m.generation, m.revision);
        if self.synced == Some(key) {
            return;
        }
        let new_mesh = self.synced.is_none_or(|(g, _)| g != m.generation);
        self.positions.clear();
        self.positions
            .extend((0..m.vertex_count() as u32).map(|v| m.position(v)));
        if new_mesh {
            self.faces = m.faces.clone();
            self.colors = colors(self.positions.len(), &self.faces, &m.face_part);
            // The page fits the image into a canvas-sized texture, so the placement here is
            // the canvas itself.
            self.uvs = match Placement::contain(canvas, canvas) {
                Some(p) => p.uvs(&m.rest),
                None => vec![[0.0; 2]; m.rest.len()],
            };
            self.fill_vertices();
            let indices: Vec<u32> = self.faces.iter().flatten().copied().collect();
            self.renderer.set_mesh(&self.vertex_buffer, &indices);
        } else {
            self.fill_vertices();
            self.renderer.update_mesh(&self.vertex_buffer);
        }
        self.synced = Some(key);
    }

    fn fill_vertices(&mut self) {
        let normals = monster_mash::formats::space::vertex_normals(&self.positions, &self.faces);
        self.vertex_buffer.clear();
        self.vertex_buffer
            .reserve(self.positions.len() * MESH_FLOATS);
        for (((p, n), c), uv) in self
            .positions
            .iter()
            .zip(&normals)
            .zip(&self.colors)
            .zip(&self.uvs)
        {
            self.vertex_buffer.extend_from_slice(&[
                p.x as f32, p.y as f32, p.z as f32, n.x as f32, n.y as f32, n.z as f32,
            ]);
            self.vertex_buffer.extend_from_slice(c);
            self.vertex_buffer.extend_from_slice(uv);
        }
    }
}

/// Per-vertex colour from the part of (one of) its faces.
fn colors(n: usize, faces: &[[u32; 3]], face_part: &[u32]) -> Vec<[f32; 3]> {
    let mut c = vec![monster_mash::formats::palette::part_color(0); n];
    for (f, &p) in faces.iter().zip(face_part) {
        for &v in f {
            if let Some(slot) = c.get_mut(v as usize) {
                *slot = monster_mash::formats::palette::part_color(p as usize);
            }
        }
    }
    c
}

/// A column-major 4×4 matrix from JS (identity if malformed).
fn mat4(v: &[f32]) -> Mat4 {
    if v.len() == 16 {
        Mat4::from_cols_slice(v)
    } else {
        Mat4::IDENTITY
    }
}
