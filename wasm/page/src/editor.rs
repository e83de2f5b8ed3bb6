//! The page's handle on the editor: translates DOM events and worker messages into
//! [`Input`]s and hands back the editor's [`Effect`]s as JSON for the page to carry out. It
//! decides nothing.
//!
//! Positions are screen px (CSS px of the canvas, origin top-left), times `performance.now()`
//! milliseconds.

use glam::DVec2;
use monster_mash::editor::gallery;
use monster_mash::editor::input::PointerSample;
use monster_mash::editor::{
    BuiltModel, Button, Command, Editor, Effect, Input, Modifiers, PointerDown, PointerKind, Start,
};
use monster_mash::sketch::Side;
use serde::Serialize;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
pub struct WebEditor {
    core: Editor,
}

fn json(effects: &[Effect]) -> String {
    serde_json::to_string(effects).unwrap_or_else(|_| "[]".into())
}

fn to_json<T: Serialize>(v: &T) -> String {
    serde_json::to_string(v).unwrap_or_else(|_| "null".into())
}

fn modifiers(shift: bool, ctrl: bool, alt: bool) -> Modifiers {
    Modifiers { shift, ctrl, alt }
}

fn strings(v: &js_sys::Array) -> Vec<String> {
    v.iter().filter_map(|s| s.as_string()).collect()
}

#[wasm_bindgen]
impl WebEditor {
    /// `example`: start with the example character (a first visit), else empty.
    #[wasm_bindgen(constructor)]
    pub fn new(example: bool) -> WebEditor {
        mm_bridge::install();
        WebEditor {
            core: Editor::new(if example {
                Start::Example
            } else {
                Start::Empty
            }),
        }
    }

    fn handle(&mut self, input: Input, now: f64) -> String {
        json(&self.core.handle(input, now))
    }

    /// Restores autosaved work (a project file's bytes, or a sketch file's from before projects).
    pub fn restore(&mut self, bytes: &[u8]) -> String {
        json(&self.core.restore(bytes))
    }

    /// `button`: 0 primary, 1 middle, 2 secondary; `kind`: "mouse", "pen" or "touch".
    #[allow(clippy::too_many_arguments)]
    #[wasm_bindgen(js_name = pointerDown)]
    pub fn pointer_down(
        &mut self,
        id: i32,
        x: f64,
        y: f64,
        button: u8,
        kind: &str,
        pressure: f64,
        shift: bool,
        ctrl: bool,
        alt: bool,
        now: f64,
    ) -> String {
        let button = match button {
            1 => Button::Middle,
            2 => Button::Secondary,
            _ => Button::Primary,
        };
        let kind = match kind {
            "pen" => PointerKind::Pen,
            "touch" => PointerKind::Touch,
            _ => PointerKind::Mouse,
        };
        self.handle(
            Input::PointerDown(PointerDown {
                id,
                at: DVec2::new(x, y),
                button,
                kind,
                pressure,
                modifiers: modifiers(shift, ctrl, alt),
            }),
            now,
        )
    }

    /// `samples`: x, y, pressure for each coalesced position.
    #[wasm_bindgen(js_name = pointerMove)]
    pub fn pointer_move(&mut self, id: i32, samples: &[f64], now: f64) -> String {
        let samples = samples
            .chunks_exact(3)
            .map(|c| PointerSample {
                at: DVec2::new(c[0], c[1]),
                pressure: c[2],
            })
            .collect();
        self.handle(Input::PointerMove { id, samples }, now)
    }

    #[wasm_bindgen(js_name = pointerUp)]
    pub fn pointer_up(&mut self, id: i32, now: f64) -> String {
        self.handle(Input::PointerUp { id }, now)
    }

    #[wasm_bindgen(js_name = pointerCancel)]
    pub fn pointer_cancel(&mut self, id: i32, now: f64) -> String {
        self.handle(Input::PointerCancel { id }, now)
    }

    pub fn wheel(&mut self, x: f64, y: f64, delta_y: f64, now: f64) -> String {
        self.handle(
            Input::Wheel {
                at: DVec2::new(x, y),
                delta_y,
            },
            now,
        )
    }

    /// Whether a key press is the editor's (the page then prevents its default).
    #[wasm_bindgen(js_name = isShortcut)]
    pub fn is_shortcut(key: &str, shift: bool, ctrl: bool, alt: bool) -> bool {
        Editor::is_shortcut(key, modifiers(shift, ctrl, alt))
    }

    #[wasm_bindgen(js_name = keyDown)]
    pub fn key_down(
        &mut self,
        key: &str,
        shift: bool,
        ctrl: bool,
        alt: bool,
        repeat: bool,
        now: f64,
    ) -> String {
        self.handle(
            Input::KeyDown {
                key: key.into(),
                modifiers: modifiers(shift, ctrl, alt),
                repeat,
            },
            now,
        )
    }

    #[wasm_bindgen(js_name = keyUp)]
    pub fn key_up(&mut self, key: &str, now: f64) -> String {
        self.handle(Input::KeyUp { key: key.into() }, now)
    }

    /// A toolbar command by name (see `editor::Command::name`); an unknown name does nothing.
    pub fn command(&mut self, name: &str, now: f64) -> String {
        match Command::from_name(name) {
            Some(c) => self.handle(Input::Command(c), now),
            None => "[]".into(),
        }
    }

    pub fn resize(&mut self, w: f64, h: f64, now: f64) -> String {
        self.handle(
            Input::Resize {
                size: DVec2::new(w, h),
            },
            now,
        )
    }

    pub fn wake(&mut self, now: f64) -> String {
        self.handle(Input::Wake, now)
    }

    pub fn frame(&mut self, now: f64) -> String {
        self.handle(Input::Frame, now)
    }

    /// A file the user chose (project, sketch or the reference app's `.zip`): its name and bytes.
    pub fn open(&mut self, name: &str, bytes: Vec<u8>, now: f64) -> String {
        self.handle(
            Input::Open {
                name: name.into(),
                bytes,
            },
            now,
        )
    }

    /// An image file to trace over: its name and bytes (PNG or JPEG).
    #[wasm_bindgen(js_name = tracingImage)]
    pub fn set_tracing_image(&mut self, name: &str, bytes: Vec<u8>, now: f64) -> String {
        self.handle(
            Input::TracingImage {
                name: name.into(),
                bytes,
            },
            now,
        )
    }

    /// An image file to show behind the model and the sketch: its name and bytes (PNG or JPEG).
    #[wasm_bindgen(js_name = backgroundImage)]
    pub fn set_background_image(&mut self, name: &str, bytes: Vec<u8>, now: f64) -> String {
        self.handle(
            Input::BackgroundImage {
                name: name.into(),
                bytes,
            },
            now,
        )
    }

    /// The browser could not decode the project's image.
    #[wasm_bindgen(js_name = imageUnreadable)]
    pub fn image_unreadable(&mut self, name: &str, now: f64) -> String {
        self.handle(Input::ImageUnreadable { name: name.into() }, now)
    }

    /// The title field changed.
    pub fn title(&mut self, title: &str, now: f64) -> String {
        self.handle(Input::Title(title.into()), now)
    }

    /// A share link's fragment (without `#`): opens in the viewer.
    #[wasm_bindgen(js_name = openLink)]
    pub fn open_link(&mut self, fragment: &str, now: f64) -> String {
        self.handle(Input::OpenLink(fragment.into()), now)
    }

    /// The link fragment of the current document (without `#`), if it can be made.
    #[wasm_bindgen(js_name = shareFragment)]
    pub fn share_fragment(&self) -> Option<String> {
        self.core.share_fragment()
    }

    /// The project as a project file (autosave, save): its bytes.
    #[wasm_bindgen(js_name = projectBytes)]
    pub fn project_bytes(&self) -> Vec<u8> {
        self.core.project_bytes()
    }

    /// A shared animation is being viewed (nothing is stored until "Edit a copy").
    #[wasm_bindgen(getter)]
    pub fn viewer(&self) -> bool {
        self.core.is_viewer()
    }

    /// Nothing worth storing yet (no parts, pins, title or image).
    #[wasm_bindgen(js_name = isBlank)]
    pub fn is_blank(&self) -> bool {
        self.core.is_blank()
    }

    /// The project's title ("" when untitled) and the file stem it saves under.
    #[wasm_bindgen(js_name = projectTitle)]
    pub fn project_title(&self) -> String {
        self.core.document().project.title.clone()
    }

    /// A picture of the drawing for the project list: SVG text, `width × height` px, numbers
    /// only (no names).
    #[wasm_bindgen(js_name = thumbnailSvg)]
    pub fn thumbnail_svg(&self, width: u32, height: u32) -> String {
        self.core.thumbnail_svg(width, height)
    }

    /// The example gallery, as JSON: `[{key, title, what, thumb}]` (`thumb`: an SVG picture,
    /// 160 × 120 px, numbers only).
    #[wasm_bindgen(js_name = examplesJson)]
    pub fn examples_json(&self) -> String {
        #[derive(Serialize)]
        struct Entry {
            key: &'static str,
            title: &'static str,
            what: &'static str,
            thumb: String,
        }
        let list: Vec<Entry> = gallery::examples()
            .into_iter()
            .enumerate()
            .map(|(i, e)| Entry {
                key: e.key,
                title: e.title,
                what: e.what,
                thumb: gallery::example_thumbnail_svg(i, 160, 120).unwrap_or_default(),
            })
            .collect();
        to_json(&list)
    }

    /// Opens gallery example `index` as a new project, playing (undoable).
    #[wasm_bindgen(js_name = openExample)]
    pub fn open_example(&mut self, index: usize, now: f64) -> String {
        json(&self.core.open_example(index, now))
    }

    /// The tracing image's bytes, to decode and draw (`undefined` when there is none).
    #[wasm_bindgen(js_name = tracingImageBytes)]
    pub fn tracing_image_bytes(&self) -> Option<Vec<u8>> {
        self.core.tracing_image().map(|i| i.bytes.to_vec())
    }

    /// The tracing image's MIME type ("image/png" or "image/jpeg").
    #[wasm_bindgen(js_name = tracingImageType)]
    pub fn tracing_image_type(&self) -> Option<String> {
        self.core.tracing_image().map(|i| i.mime.clone())
    }

    /// The background image's bytes, to decode and draw (`undefined` when there is none).
    #[wasm_bindgen(js_name = backgroundImageBytes)]
    pub fn background_image_bytes(&self) -> Option<Vec<u8>> {
        self.core.background_image().map(|i| i.bytes.to_vec())
    }

    /// The background image's MIME type ("image/png" or "image/jpeg").
    #[wasm_bindgen(js_name = backgroundImageType)]
    pub fn background_image_type(&self) -> Option<String> {
        self.core.background_image().map(|i| i.mime.clone())
    }

    pub fn tempo(&mut self, bpm: f64, now: f64) -> String {
        self.handle(Input::Tempo(bpm), now)
    }

    /// A part panel slider ("thickness", "stiffness", "breathingAmplitude", "breathingBeats",
    /// "jiggle" (0 off, 1 on), "jiggleStiffness" or "jiggleDamping") moved to `value`; `end`
    /// when let go.
    #[wasm_bindgen(js_name = partProperty)]
    pub fn part_property(&mut self, property: &str, value: f64, end: bool, now: f64) -> String {
        match monster_mash::editor::PartProperty::from_name(property) {
            Some(property) => self.handle(
                Input::PartProperty {
                    property,
                    value,
                    end,
                },
                now,
            ),
            None => "[]".into(),
        }
    }

    pub fn scrub(&mut self, phase: f64, end: bool, now: f64) -> String {
        self.handle(Input::Scrub { phase, end }, now)
    }

    /// Key `key` of pin `pin` dragged along the loop bar to `phase` (0..1); `end` when let go.
    #[wasm_bindgen(js_name = moveKey)]
    pub fn move_key(&mut self, pin: u32, key: u32, phase: f64, end: bool, now: f64) -> String {
        self.handle(
            Input::KeyTime {
                pin: pin as usize,
                key: key as usize,
                phase,
                end,
            },
            now,
        )
    }

    /// Key `key` of pin `pin` deleted from the loop bar.
    #[wasm_bindgen(js_name = deleteKey)]
    pub fn delete_key(&mut self, pin: u32, key: u32, now: f64) -> String {
        self.handle(
            Input::DeleteKey {
                pin: pin as usize,
                key: key as usize,
            },
            now,
        )
    }

    /// Layer key `index`'s span dragged along the loop bar: its start and/or end to phases
    /// (0..1; `undefined` leaves that end); `end` when let go.
    #[wasm_bindgen(js_name = moveLayerKey)]
    pub fn move_layer_key(
        &mut self,
        index: u32,
        from: Option<f64>,
        to: Option<f64>,
        end: bool,
        now: f64,
    ) -> String {
        self.handle(
            Input::LayerKeyTime {
                index: index as usize,
                from,
                to,
                end,
            },
            now,
        )
    }

    /// Layer key `index` deleted from the loop bar.
    #[wasm_bindgen(js_name = deleteLayerKey)]
    pub fn delete_layer_key(&mut self, index: u32, now: f64) -> String {
        self.handle(
            Input::DeleteLayerKey {
                index: index as usize,
            },
            now,
        )
    }

    /// The metronome's audio started (creating it can take a while): beat one is now.
    #[wasm_bindgen(js_name = metronomeStarted)]
    pub fn metronome_started(&mut self, now: f64) -> String {
        self.handle(Input::MetronomeStarted, now)
    }

    #[wasm_bindgen(js_name = metronomeFailed)]
    pub fn metronome_failed(&mut self, message: &str, now: f64) -> String {
        self.handle(Input::MetronomeFailed(message.into()), now)
    }

    /// A worker's build: rest positions (xyz px), indices, per face part and side (0 front, 1
    /// back), part names, warnings.
    #[allow(clippy::too_many_arguments)]
    #[wasm_bindgen(js_name = modelBuilt)]
    pub fn model_built(
        &mut self,
        generation: f64,
        positions: Vec<f32>,
        indices: Vec<u32>,
        face_part: Vec<u32>,
        face_side: Vec<u8>,
        parts: js_sys::Array,
        warnings: js_sys::Array,
        now: f64,
    ) -> String {
        self.handle(
            Input::ModelBuilt(BuiltModel {
                generation: generation as u64,
                positions,
                indices,
                face_part,
                face_side,
                parts: strings(&parts),
                warnings: strings(&warnings),
            }),
            now,
        )
    }

    #[wasm_bindgen(js_name = buildFailed)]
    pub fn build_failed(&mut self, generation: f64, message: &str, now: f64) -> String {
        self.handle(
            Input::BuildFailed {
                generation: generation as u64,
                message: message.into(),
            },
            now,
        )
    }

    #[wasm_bindgen(js_name = solverFailed)]
    pub fn solver_failed(&mut self, worker: &str, message: &str, now: f64) -> String {
        self.handle(
            Input::SolverFailed {
                worker: worker.into(),
                message: message.into(),
            },
            now,
        )
    }

    pub fn xy(&mut self, generation: f64, xy: Vec<f32>, now: f64) -> String {
        self.handle(
            Input::Xy {
                generation: generation as u64,
                xy,
            },
            now,
        )
    }

    pub fn z(&mut self, generation: f64, z: Vec<f32>, now: f64) -> String {
        self.handle(
            Input::Z {
                generation: generation as u64,
                z,
            },
            now,
        )
    }

    #[wasm_bindgen(js_name = pinsLost)]
    pub fn pins_lost(&mut self, generation: f64, ids: Vec<f64>, now: f64) -> String {
        self.handle(
            Input::PinsLost {
                generation: generation as u64,
                ids: ids.iter().map(|&i| i as u64).collect(),
            },
            now,
        )
    }

    /// Whether frames should keep coming (something moves).
    #[wasm_bindgen(js_name = wantsFrames)]
    pub fn wants_frames(&self) -> bool {
        self.core.wants_frames()
    }

    /// The document as a sketch file (autosave, tests).
    #[wasm_bindgen(js_name = documentJson)]
    pub fn document_json(&self) -> String {
        self.core.document_json()
    }

    /// The drawing area (canvas px): `[width, height]`.
    #[wasm_bindgen(js_name = canvasSize)]
    pub fn canvas_size(&self) -> Vec<f64> {
        self.core.canvas_size().to_array().to_vec()
    }

    #[wasm_bindgen(getter)]
    pub fn mode(&self) -> String {
        self.core.mode().name().into()
    }

    #[wasm_bindgen(js_name = toolbarJson)]
    pub fn toolbar_json(&self) -> String {
        to_json(&self.core.toolbar())
    }

    #[wasm_bindgen(js_name = motionJson)]
    pub fn motion_json(&self) -> String {
        to_json(&self.core.motion_state())
    }

    /// The key table for the shortcut sheet: `[{keys, also?, what}]`.
    #[wasm_bindgen(js_name = shortcutsJson)]
    pub fn shortcuts_json() -> String {
        to_json(&monster_mash::editor::keys::shortcuts())
    }

    /// What the end-to-end tests read (`window.__mm`).
    #[wasm_bindgen(js_name = testStateJson)]
    pub fn test_state_json(&self) -> String {
        let e = &self.core;
        let d = e.document();
        let parts: Vec<_> = d
            .parts()
            .iter()
            .enumerate()
            .map(|(i, p)| {
                serde_json::json!({
                    "name": p.name,
                    "depth": i,
                    "inflation": p.inflation,
                    "stiffness": p.stiffness,
                    "breathing": p.breathing.map(|b| b.to_json()),
                    "jiggle": p.jiggle.map(|j| j.to_json()),
                })
            })
            .collect();
        let pins: Vec<_> = d
            .pins()
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let to = p.to.unwrap_or(p.at);
                serde_json::json!({
                    "name": p.name.clone().unwrap_or_else(|| format!("pin-{i}")),
                    "at": [p.at.x, p.at.y],
                    "to": [to.x, to.y],
                    "side": p.side.name(),
                    "part": p.part,
                    "animated": p.motion.is_some(),
                    "samples": p.motion.as_ref().map_or(0, |m| m.len()),
                    "keys": p.keys.iter().map(|k| serde_json::json!({"t": k.t, "to": k.to})).collect::<Vec<_>>(),
                    "parent": p.parent,
                })
            })
            .collect();
        let m = e.model();
        to_json(&serde_json::json!({
            "mode": e.mode().name(),
            "parts": parts,
            "pins": pins,
            "selectedParts": e.selected_parts(),
            "selectedPins": e.selected_pins(),
            "motion": e.motion_state(),
            "pulls": e.pull_parts(),
            "vertexCount": m.map_or(0, |m| m.vertex_count()),
            "generation": e.generation(),
            "settled": m.is_some_and(|m| m.settled),
            // The build the model on screen came from: `generation` counts builds asked for, so
            // a test waiting for a rebuild waits for the two to be equal.
            "modelGeneration": m.map(|m| m.generation),
            "viewAnimating": e.view().is_turning(),
            "canUndo": e.history().can_undo(),
            "undoDepth": e.history().depth(),
            "lastError": e.last_error(),
            "redrawTarget": e.redraw_target(),
            "pinsShown": e.pins_shown().iter().map(|p| [p.x, p.y]).collect::<Vec<_>>(),
            "yaw": e.view().yaw,
            "pitch": e.view().pitch,
        }))
    }

    /// Screen px of a canvas point.
    #[wasm_bindgen(js_name = screenFromCanvas)]
    pub fn screen_from_canvas(&self, x: f64, y: f64) -> Vec<f64> {
        self.core
            .view()
            .screen_from_canvas(DVec2::new(x, y))
            .to_array()
            .to_vec()
    }

    /// The view's transforms, column-major: `clip_from_model` (16 floats) then `eye_from_model`
    /// (16), for rendering the view offscreen (`Scene.renderPixels`) at any size of the same
    /// aspect as the canvas (exports).
    #[wasm_bindgen(js_name = viewTransforms)]
    pub fn view_transforms(&self) -> Vec<f32> {
        let v = self.core.view();
        let mut out = v.clip_from_model().to_cols_array().to_vec();
        out.extend_from_slice(&v.eye_from_model().to_cols_array());
        out
    }

    /// Canvas px of a screen point.
    #[wasm_bindgen(js_name = canvasFromScreen)]
    pub fn canvas_from_screen(&self, x: f64, y: f64) -> Vec<f64> {
        self.core
            .view()
            .canvas_from_screen(DVec2::new(x, y))
            .to_array()
            .to_vec()
    }

    /// Where the surface point of `part`'s `side` ("front" or "back") that rested nearest
    /// (x, y) is now (canvas px).
    #[wasm_bindgen(js_name = surfacePointNow)]
    pub fn surface_point_now(&self, part: &str, side: &str, x: f64, y: f64) -> Option<Vec<f64>> {
        let side = if side == "back" {
            Side::Back
        } else {
            Side::Front
        };
        self.core
            .model()?
            .surface_point_now(part, side, DVec2::new(x, y))
            .map(|p| p.to_array().to_vec())
    }

    /// The metronome's clock: `[clock_ms, cycle_ms or NaN, bpm]`, or `undefined` while silent.
    #[wasm_bindgen(js_name = metronomeClock)]
    pub fn metronome_clock(&self, now: f64) -> Option<Vec<f64>> {
        self.core
            .metronome_clock(now)
            .map(|(clock, cycle, bpm)| vec![clock, cycle.unwrap_or(f64::NAN), bpm])
    }
}

impl WebEditor {
    pub fn core_mut(&mut self) -> &mut Editor {
        &mut self.core
    }
}
