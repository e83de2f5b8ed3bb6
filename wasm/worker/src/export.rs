//! The export worker's wasm object: bakes the open project (`crate::bake` in the core, the same
//! deterministic bake as `mm export`) in slices of a time budget, so `web/worker-export.js` can
//! post progress and take a Cancel message between slices, then encodes the file.
//!
//! Formats: `glb` (animated GLB of the loop), `obj-sequence` (one OBJ per frame; the core has no
//! zip writer, so the page gets the files and saves them into a folder), `obj-pose` (one OBJ at a
//! time of motion time) and `frames` (the baked positions themselves, model px, for the page to
//! render the video and GIF frames with its own renderer). Times are seconds of motion time,
//! positions model px (canvas px, z into the screen), files in export space (metres, +Y up, +Z
//! toward the viewer) like `mm export`'s default. With `texture`, the GLB carries the tracing
//! image and UVs, and the OBJs `vt`s, a material file and the image beside them.

use monster_mash::bake::{BakeParams, BakedClip, Baker, Prepared};
use monster_mash::editor::BuiltModel;
use monster_mash::formats::animated_glb::{write_animated_glb, AnimatedGlbOptions};
use monster_mash::formats::obj::{write_mtl, write_obj_with, ObjTexture};
use monster_mash::formats::project::{self, Rotations};
use monster_mash::formats::space::{space_from_model, Space};
use monster_mash::formats::texture::Texture;
use std::cell::RefCell;
use wasm_bindgen::prelude::*;

fn set(o: &js_sys::Object, k: &str, v: impl Into<JsValue>) {
    let _ = js_sys::Reflect::set(o, &JsValue::from_str(k), &v.into());
}

fn strings(v: &[String]) -> js_sys::Array {
    let a = js_sys::Array::new();
    for s in v {
        a.push(&JsValue::from_str(s));
    }
    a
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Format {
    Glb,
    ObjSequence,
    ObjPose,
    Frames,
}

impl Format {
    fn parse(s: &str) -> Option<Format> {
        match s {
            "glb" => Some(Format::Glb),
            "obj-sequence" => Some(Format::ObjSequence),
            "obj-pose" => Some(Format::ObjPose),
            "frames" => Some(Format::Frames),
            _ => None,
        }
    }
}

thread_local! {
    /// The model [`prepare_export`] built for the project the Export dialog has open.
    static PREPARED: RefCell<Option<Prepared>> = const { RefCell::new(None) };
}

/// The parameters of the model a project's bake uses (its rotations and tempo), before the
/// export's own options.
fn model_params(project: &project::Project) -> BakeParams {
    let mut params = BakeParams::default();
    params.solver.full_rotations = project.settings.rotations == Rotations::Full;
    params.tempo_bpm = project.settings.clamp_tempo(project.settings.tempo_bpm);
    params
}

/// Builds, settles and binds the model of `project_bytes` (as the next export's first part) and
/// keeps it for the next [`ExportBaker`] of the same project, which then starts from it: the
/// Export dialog calls this when it opens, so the build runs while the user picks the options
/// (and the worker's code is warm when the export starts). `false` when the project cannot be
/// prepared: the export itself then says why.
#[wasm_bindgen(js_name = prepareExport)]
pub fn prepare_export(project_bytes: &[u8]) -> bool {
    mm_bridge::install();
    let prepared = project::open(project_bytes)
        .ok()
        .and_then(|(project, _)| Prepared::new(&project.sketch, &model_params(&project)).ok());
    let ok = prepared.is_some();
    PREPARED.with(|p| *p.borrow_mut() = prepared);
    ok
}

/// One export in progress.
#[wasm_bindgen]
pub struct ExportBaker {
    baker: Option<Baker>,
    format: Format,
    title: String,
    notes: Vec<String>,
    texture: Option<Texture>,
}

#[wasm_bindgen]
impl ExportBaker {
    /// Reads the project (`WebEditor.projectBytes()`, or any file the app opens) and prepares the
    /// bake: builds the model, settles it and binds the pins (the slow first part, one call).
    /// `fps`: frames per second of motion time; `cycles`: master cycles (0: one whole loop of
    /// every motion); `time_s`: the pose's motion time (`obj-pose` only); `texture`: the
    /// tracing image as the model's texture (refused when the project has none).
    #[wasm_bindgen(constructor)]
    pub fn new(
        project_bytes: &[u8],
        format: &str,
        fps: f64,
        cycles: f64,
        time_s: f64,
        texture: bool,
    ) -> Result<ExportBaker, JsValue> {
        mm_bridge::install();
        let format = Format::parse(format).ok_or_else(|| {
            JsValue::from_str(&format!(
                "unknown export format \"{format}\" (glb, obj-sequence, obj-pose or frames)"
            ))
        })?;
        let (project, notes) = project::open(project_bytes).map_err(mm_bridge::err)?;
        let texture = if texture && format != Format::Frames {
            Some(Texture::of_project(&project).map_err(mm_bridge::err)?)
        } else {
            None
        };
        let mut params = model_params(&project);
        if fps.is_finite() && fps > 0.0 {
            params.fps = fps;
        }
        if cycles.is_finite() && cycles >= 1.0 {
            if cycles.fract() != 0.0 {
                return Err(JsValue::from_str(&format!(
                    "the number of cycles must be whole, not {cycles}"
                )));
            }
            params.cycles = Some(cycles.min(u32::MAX as f64) as u32);
        }
        // The model prepared when the dialog opened, when it is this project's.
        let prepared = PREPARED
            .with(|p| p.borrow_mut().take())
            .filter(|p| p.fits(&project.sketch, &params));
        let prepared = match prepared {
            Some(p) => p,
            None => Prepared::new(&project.sketch, &params).map_err(mm_bridge::err)?,
        };
        let baker = if format == Format::ObjPose {
            let t = if time_s.is_finite() && time_s >= 0.0 {
                time_s
            } else {
                0.0
            };
            Baker::pose_from(prepared, &params, t)
        } else {
            Baker::loop_from(prepared, &params)
        }
        .map_err(mm_bridge::err)?;
        let title = file_stem(&project.title);
        Ok(ExportBaker {
            baker: Some(baker),
            format,
            title,
            notes,
            texture,
        })
    }

    /// Runs solver frames for about `budget_ms` (at least one); `true` when the bake is done.
    pub fn step(&mut self, budget_ms: f64) -> Result<bool, JsValue> {
        let Some(b) = self.baker.as_mut() else {
            return Ok(true);
        };
        let t0 = mm_bridge::now_ms();
        loop {
            if b.advance().map_err(mm_bridge::err)? {
                return Ok(true);
            }
            if mm_bridge::now_ms() - t0 >= budget_ms {
                return Ok(false);
            }
        }
    }

    /// Solver frames run so far (pre-roll included).
    #[wasm_bindgen(getter)]
    pub fn done(&self) -> u32 {
        self.baker.as_ref().map_or(0, |b| b.progress().done as u32)
    }

    /// Solver frames the bake takes in all.
    #[wasm_bindgen(getter)]
    pub fn total(&self) -> u32 {
        self.baker.as_ref().map_or(0, |b| b.progress().total as u32)
    }

    /// Finishes the bake and encodes: `{files: [{name, mime, bytes}], warnings, stats}`, and for
    /// `frames` also `{indices, facePart, positions (all frames, model px), rest (model px), vertexCount,
    /// frameCount, fps, durationS, cycleS}`.
    pub fn finish(&mut self) -> Result<JsValue, JsValue> {
        let b = self
            .baker
            .take()
            .ok_or_else(|| JsValue::from_str("this export has already finished"))?;
        let out = js_sys::Object::new();
        let files = js_sys::Array::new();
        let mut warnings = self.notes.clone();
        let stats = js_sys::Object::new();
        let file = |name: String, mime: &str, bytes: &[u8]| {
            let f = js_sys::Object::new();
            set(&f, "name", name);
            set(&f, "mime", mime);
            set(&f, "bytes", js_sys::Uint8Array::from(bytes));
            f
        };
        if self.format == Format::ObjPose {
            let pose = b.finish_pose().map_err(mm_bridge::err)?;
            let mut rest = pose.model.clone();
            rest.positions = pose.rest_positions.clone();
            let m = space_from_model(&rest, Space::Export);
            let uvs = self.obj_uvs(&pose.rest_positions);
            let obj = uvs
                .as_ref()
                .map(|(uvs, mtl)| ObjTexture { uvs, mtl_file: mtl });
            let text = write_obj_with(&pose.model, m, Space::Export, obj);
            let name = format!("{}-{:.2}s.obj", self.title, pose.time_s);
            files.push(&file(name, "model/obj", text.as_bytes()));
            self.push_material(&files, &file);
            set(&stats, "timeS", pose.time_s);
            set(&stats, "frames", 1);
            set(&stats, "vertices", pose.model.vertex_count() as u32);
            warnings.extend(pose.warnings);
        } else {
            let clip = b.finish_loop().map_err(mm_bridge::err)?;
            clip_stats(&clip, &stats);
            warnings.extend(clip.warnings.iter().cloned());
            match self.format {
                Format::Glb => {
                    let options = AnimatedGlbOptions {
                        texture: self.texture.clone(),
                        ..Default::default()
                    };
                    let glb =
                        write_animated_glb(&clip, &options).map_err(|e| JsValue::from_str(&e))?;
                    set(&stats, "targets", glb.targets as u32);
                    set(&stats, "maxErrorPx", glb.max_error_px);
                    warnings.extend(glb.warnings);
                    files.push(&file(
                        format!("{}.glb", self.title),
                        "model/gltf-binary",
                        &glb.bytes,
                    ));
                }
                Format::ObjSequence => {
                    let n = clip.frame_count();
                    let digits = n.saturating_sub(1).to_string().len().max(4);
                    let m = space_from_model(&clip.model, Space::Export);
                    let uvs = self.obj_uvs(&clip.model.positions);
                    for k in 0..n {
                        let obj = uvs
                            .as_ref()
                            .map(|(uvs, mtl)| ObjTexture { uvs, mtl_file: mtl });
                        let text = write_obj_with(&clip.frame_model(k), m, Space::Export, obj);
                        files.push(&file(
                            format!("{}-{k:0digits$}.obj", self.title),
                            "model/obj",
                            text.as_bytes(),
                        ));
                    }
                    self.push_material(&files, &file);
                }
                Format::Frames => frames_object(&clip, &out),
                Format::ObjPose => {}
            }
        }
        set(&out, "files", files);
        set(&out, "warnings", strings(&warnings));
        set(&out, "stats", stats);
        Ok(out.into())
    }
}

impl ExportBaker {
    /// With a texture: OBJ uvs of `rest` (model px) and the material file's name.
    fn obj_uvs(&self, rest: &[glam::DVec3]) -> Option<(Vec<[f32; 2]>, String)> {
        let t = self.texture.as_ref()?;
        let uvs = rest
            .iter()
            .map(|p| t.placement.obj_uv(p.truncate()))
            .collect();
        Some((uvs, format!("{}.mtl", self.title)))
    }

    /// With a texture: the material file and the image, named after the project.
    fn push_material(
        &self,
        files: &js_sys::Array,
        file: &dyn Fn(String, &str, &[u8]) -> js_sys::Object,
    ) {
        if let Some(t) = &self.texture {
            let image = format!("{}.{}", self.title, t.extension());
            let mtl = write_mtl(&image);
            files.push(&file(
                format!("{}.mtl", self.title),
                "model/mtl",
                mtl.as_bytes(),
            ));
            files.push(&file(image, &t.image.mime, &t.image.bytes));
        }
    }
}

fn clip_stats(clip: &BakedClip, stats: &js_sys::Object) {
    set(stats, "frames", clip.frame_count() as u32);
    set(stats, "fps", clip.fps);
    set(stats, "durationS", clip.duration_s);
    set(stats, "cycleS", clip.cycle_s);
    set(stats, "cycles", clip.cycles);
    set(stats, "vertices", clip.model.vertex_count() as u32);
    set(stats, "closingGapPx", clip.closing_gap_px);
}

/// The loop's frames (without the closing copy) for the page's renderer.
fn frames_object(clip: &BakedClip, out: &js_sys::Object) {
    let b = BuiltModel::from_model(0, &clip.model, Vec::new());
    let n = clip.frame_count();
    let mut positions: Vec<f32> = Vec::with_capacity(n * b.positions.len());
    for f in clip.frames.iter().take(n) {
        positions.extend(f.iter().flat_map(|p| p.as_vec3().to_array()));
    }
    set(out, "indices", js_sys::Uint32Array::from(&b.indices[..]));
    set(out, "facePart", js_sys::Uint32Array::from(&b.face_part[..]));
    set(out, "positions", js_sys::Float32Array::from(&positions[..]));
    // The settled rest pose, whose xy are the texture's uvs (as the page's own model has them).
    set(out, "rest", js_sys::Float32Array::from(&b.positions[..]));
    set(out, "vertexCount", clip.model.vertex_count() as u32);
    set(out, "frameCount", n as u32);
    set(out, "fps", clip.fps);
    set(out, "durationS", clip.duration_s);
}

/// A file name from the project's title: letters, digits, `-` and `_` kept, the rest `-`.
fn file_stem(title: &str) -> String {
    let s: String = title
        .trim()
        .chars()
        .map(|c| {
            if c.is_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '-'
            }
        })
        .take(60)
        .collect();
    let s = s.trim_matches('-');
    if s.is_empty() {
        "monster-mash".into()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_stems_are_safe() {
        assert_eq!(file_stem(""), "monster-mash");
        assert_eq!(file_stem("  My dog / v2 "), "My-dog---v2");
        assert_eq!(file_stem("../.."), "monster-mash");
    }

    #[test]
    fn formats_parse() {
        assert_eq!(Format::parse("glb"), Some(Format::Glb));
        assert_eq!(Format::parse("obj-sequence"), Some(Format::ObjSequence));
        assert_eq!(Format::parse("obj-pose"), Some(Format::ObjPose));
        assert_eq!(Format::parse("frames"), Some(Format::Frames));
        assert_eq!(Format::parse("fbx"), None);
    }
}
