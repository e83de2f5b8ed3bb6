//! The view: how canvas px map to the screen (zoom and pan) and how the model is turned
//! (yaw and pitch about its centre), with the transforms the renderer and the input rules use.
//!
//! Spaces: **screen** = CSS px of the drawing canvas, origin top-left; **canvas** = sketch px;
//! **model** = canvas px with z into the screen; **turned** = model turned about its centre by
//! the view (still px); **clip** = WebGPU clip space (depth 0–1); **eye** = the turn alone, for
//! normals (x right, y up, z toward the viewer).

use glam::{DMat4, DVec2, Mat4};

/// How long a mode change turns the view (ms), as the reference.
pub const TURN_MS: f64 = 500.0;
/// The inflate view's turn (reference: 30° about the vertical, 15° about the horizontal).
pub const INFLATE_YAW: f64 = 30.0 * std::f64::consts::PI / 180.0;
pub const INFLATE_PITCH: f64 = 15.0 * std::f64::consts::PI / 180.0;
/// Turning by dragging: radians per screen px (reference: 0.5° per px).
pub const TURN_PER_PX: f64 = 0.5 * std::f64::consts::PI / 180.0;
/// Room the toolbar takes at the top of the screen (px), left free when fitting.
const TOOLBAR_PX: f64 = 56.0;
/// Depth range the clip transform keeps (px either side of the model centre's plane).
const DEPTH_RANGE_PX: f64 = 4000.0;

#[derive(Debug, Clone, Copy, PartialEq)]
struct Turn {
    from: (f64, f64),
    to: (f64, f64),
    start_ms: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct View {
    /// Screen px per canvas px.
    pub scale: f64,
    /// Where canvas (0, 0) is on the screen (px).
    pub offset: DVec2,
    /// Turn about the vertical and horizontal axes (radians).
    pub yaw: f64,
    pub pitch: f64,
    /// The screen's size (CSS px).
    pub size: DVec2,
    /// Where the model turns about (canvas px): its centre.
    pub centre: DVec2,
    turn: Option<Turn>,
}

impl Default for View {
    fn default() -> Self {
        View {
            scale: 1.0,
            offset: DVec2::ZERO,
            yaw: 0.0,
            pitch: 0.0,
            size: DVec2::new(1200.0, 900.0),
            centre: DVec2::new(500.0, 400.0),
            turn: None,
        }
    }
}

fn rotation(yaw: f64, pitch: f64) -> DMat4 {
    // Model space: x right, y down, z into the screen.
    let (sy, cy) = yaw.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let ry = DMat4::from_cols_array(&[
        cy, 0.0, -sy, 0.0, 0.0, 1.0, 0.0, 0.0, sy, 0.0, cy, 0.0, 0.0, 0.0, 0.0, 1.0,
    ]);
    let rx = DMat4::from_cols_array(&[
        1.0, 0.0, 0.0, 0.0, 0.0, cp, sp, 0.0, 0.0, -sp, cp, 0.0, 0.0, 0.0, 0.0, 1.0,
    ]);
    rx * ry
}

impl View {
    pub fn canvas_from_screen(&self, p: DVec2) -> DVec2 {
        (p - self.offset) / self.scale
    }

    pub fn screen_from_canvas(&self, p: DVec2) -> DVec2 {
        self.offset + p * self.scale
    }

    /// Canvas px per screen px: hit radii are given in screen px so they feel the same at any
    /// zoom.
    pub fn canvas_px(&self, screen_px: f64) -> f64 {
        screen_px / self.scale
    }

    /// Clip-space xy of a canvas point in the unturned view (strokes, pins, images).
    pub fn clip_from_canvas(&self, p: DVec2) -> DVec2 {
        let s = self.screen_from_canvas(p);
        DVec2::new(s.x / self.size.x * 2.0 - 1.0, 1.0 - s.y / self.size.y * 2.0)
    }

    /// The model turned about its centre by the view (model px → turned px).
    pub fn turned_from_model(&self) -> DMat4 {
        let c = self.centre.extend(0.0);
        DMat4::from_translation(c) * rotation(self.yaw, self.pitch) * DMat4::from_translation(-c)
    }

    /// Turned px → clip space: the zoom and pan, y flipped, depth into 0–1.
    pub fn clip_from_turned(&self) -> DMat4 {
        let (w, h, s) = (self.size.x, self.size.y, self.scale);
        DMat4::from_cols_array(&[
            2.0 * s / w,
            0.0,
            0.0,
            0.0,
            0.0,
            -2.0 * s / h,
            0.0,
            0.0,
            0.0,
            0.0,
            0.5 / DEPTH_RANGE_PX,
            0.0,
            2.0 * self.offset.x / w - 1.0,
            1.0 - 2.0 * self.offset.y / h,
            0.5,
            1.0,
        ])
    }

    pub fn clip_from_model(&self) -> Mat4 {
        (self.clip_from_turned() * self.turned_from_model()).as_mat4()
    }

    /// The turn alone, into eye space (y up, z toward the viewer), for normals.
    pub fn eye_from_model(&self) -> Mat4 {
        let flip = DMat4::from_cols_array(&[
            1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
        ]);
        (flip * rotation(self.yaw, self.pitch)).as_mat4()
    }

    /// Fits the drawing area (`area`, canvas px) to the screen, below the toolbar.
    pub fn fit(&mut self, area: DVec2) {
        let (w, h) = (self.size.x, self.size.y);
        let s = ((w - 24.0) / area.x).min((h - TOOLBAR_PX - 16.0) / area.y);
        let s = if s.is_finite() && s > 0.0 { s } else { 1.0 };
        self.scale = s;
        self.offset = DVec2::new(
            (w - area.x * s) / 2.0,
            TOOLBAR_PX + (h - TOOLBAR_PX - 16.0 - area.y * s) / 2.0,
        );
    }

    /// Zooms by `factor` keeping the canvas point under `at` (screen px) where it is.
    pub fn zoom_about(&mut self, at: DVec2, factor: f64) {
        let f = factor.clamp(0.2, 5.0);
        let scale = (self.scale * f).clamp(0.05, 40.0);
        let f = scale / self.scale;
        self.offset = at - (at - self.offset) * f;
        self.scale = scale;
    }

    /// Starts turning toward (yaw, pitch) over [`TURN_MS`] from `now_ms`.
    pub fn turn_to(&mut self, yaw: f64, pitch: f64, now_ms: f64) {
        self.turn = Some(Turn {
            from: (self.yaw, self.pitch),
            to: (yaw, pitch),
            start_ms: now_ms,
        });
    }

    /// Moves a turn in progress on to `now_ms`; whether it is still turning.
    pub fn animate(&mut self, now_ms: f64) -> bool {
        let Some(t) = self.turn else { return false };
        let k = ((now_ms - t.start_ms) / TURN_MS).clamp(0.0, 1.0);
        let k = if k.is_finite() { k } else { 1.0 };
        self.yaw = t.from.0 + (t.to.0 - t.from.0) * k;
        self.pitch = t.from.1 + (t.to.1 - t.from.1) * k;
        if k >= 1.0 {
            self.turn = None;
        }
        self.turn.is_some()
    }

    pub fn is_turning(&self) -> bool {
        self.turn.is_some()
    }

    /// Stops a turn where it is (the user took the view).
    pub fn stop_turning(&mut self) {
        self.turn = None;
    }
}
