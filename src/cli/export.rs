//! `mm export`: the recorded loop baked deterministically (`crate::bake`) and written as an
//! animated GLB, an OBJ sequence (one file per frame), or one pose at a given time. Progress on
//! stderr, one JSON line of statistics on stdout.

use super::Args;
use crate::bake::{BakeParams, BakedClip, Baker, Progress};
use crate::clock::{Clock, SystemClock};
use crate::formats::animated_glb::{write_animated_glb, write_pose_glb, AnimatedGlbOptions};
use crate::formats::obj::{write_mtl, write_obj_with, ObjTexture};
use crate::formats::project::{self, Project, Rotations};
use crate::formats::space::{space_from_model, Space};
use crate::formats::texture::Texture;
use serde_json::json;
use std::path::Path;

/// The one place where `mm export` opens what the app saves: a project file (`.mmproj`, with
/// its tracing image and settings), a sketch interchange file (with the pins' recorded motions)
/// or the reference app's `.zip`, told apart by content (`formats::project::open`). The notes
/// say what was mended or left out.
pub fn open_project(path: &str) -> Result<(Project, Vec<String>), String> {
    let size = std::fs::metadata(path)
        .map_err(|e| format!("cannot read {path}: {e}"))?
        .len();
    if size > project::MAX_FILE_BYTES as u64 {
        return Err(format!(
            "{path}: the file is {size} bytes; projects of more than {} bytes are not read",
            project::MAX_FILE_BYTES
        ));
    }
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read {path}: {e}"))?;
    project::open(&bytes).map_err(|e| format!("{path}: {e}"))
}

/// Where a textured OBJ's material and image go: `STEM.mtl` and `STEM.png|jpg` in `dir`.
struct ObjFiles {
    texture: Texture,
    mtl_name: String,
    image_name: String,
}

impl ObjFiles {
    fn new(texture: Texture, stem: &str) -> ObjFiles {
        ObjFiles {
            mtl_name: format!("{stem}.mtl"),
            image_name: format!("{stem}.{}", texture.extension()),
            texture,
        }
    }

    /// Writes the material and the image into `dir`; their bytes.
    fn write(&self, dir: &Path) -> Result<usize, String> {
        let mtl = write_mtl(&self.image_name);
        let put = |name: &str, bytes: &[u8]| {
            let p = dir.join(name);
            std::fs::write(&p, bytes).map_err(|e| format!("cannot write {}: {e}", p.display()))
        };
        put(&self.mtl_name, mtl.as_bytes())?;
        put(&self.image_name, &self.texture.image.bytes)?;
        Ok(mtl.len() + self.texture.image.bytes.len())
    }

    fn uvs(&self, rest: &[glam::DVec3]) -> Vec<[f32; 2]> {
        rest.iter()
            .map(|p| self.texture.placement.obj_uv(p.truncate()))
            .collect()
    }
}

/// What `--out` names.
#[derive(Debug, Clone, PartialEq)]
enum Output {
    AnimatedGlb(String),
    ObjSequence(String),
    PoseObj(String),
    PoseGlb(String),
}

fn output(out: &str, has_time: bool) -> Result<Output, String> {
    let is_dir = out.ends_with('/') || Path::new(out).is_dir();
    if is_dir {
        if has_time {
            return Err("--time writes one pose: give --out POSE.obj or POSE.glb".into());
        }
        return Ok(Output::ObjSequence(out.to_string()));
    }
    if out.ends_with(".glb") {
        return Ok(if has_time {
            Output::PoseGlb(out.to_string())
        } else {
            Output::AnimatedGlb(out.to_string())
        });
    }
    if out.ends_with(".obj") {
        return Ok(Output::PoseObj(out.to_string()));
    }
    Err(format!(
        "--out must be ANIM.glb, a folder (ending in /) for an OBJ per frame, or POSE.obj, not \
         \"{out}\""
    ))
}

/// Prints progress on stderr every tenth of the way.
struct Reporter {
    last_tenth: usize,
}

impl Reporter {
    fn report(&mut self, p: Progress) -> bool {
        let tenth = (p.fraction() * 10.0).floor() as usize;
        if tenth > self.last_tenth || p.done == 0 {
            eprintln!(
                "export: baking {:>3}% ({}/{} solver frames)",
                tenth * 10,
                p.done,
                p.total
            );
            self.last_tenth = tenth;
        }
        true
    }
}

pub fn run(args: &[String]) -> Result<(), String> {
    let a = Args::parse(
        args,
        &[
            "out",
            "fps",
            "cycles",
            "space",
            "time",
            "density",
            "rotations",
            "tolerance",
        ],
        &["float", "texture"],
    )?;
    let [input] = a.positional.as_slice() else {
        return Err(format!("export needs one project file\n{}", super::USAGE));
    };
    let out = a
        .value("out")
        .ok_or("export needs --out ANIM.glb, --out FRAMES/ or --out POSE.obj")?;
    let space = a.space()?;
    let time_s = match a.value("time") {
        None => None,
        Some(v) => match v.parse::<f64>() {
            Ok(t) if t.is_finite() && t >= 0.0 => Some(t),
            _ => {
                return Err(format!(
                    "--time must be a number of seconds ≥ 0, not \"{v}\""
                ))
            }
        },
    };
    let target = output(out, time_s.is_some())?;
    let clock = SystemClock::default();
    let t0 = clock.now_ms();
    let (project, notes) = open_project(input)?;
    let texture = if a.has("texture") {
        Some(Texture::of_project(&project).map_err(|e| format!("--texture: {input}: {e}"))?)
    } else {
        None
    };
    let mut params = BakeParams {
        reconstruct: a.reconstruct_params()?,
        ..Default::default()
    };
    params.solver.full_rotations = project.settings.rotations == Rotations::Full;
    // Breathing counts in beats of the project's tempo.
    params.tempo_bpm = project.settings.clamp_tempo(project.settings.tempo_bpm);
    match a.value("rotations") {
        None => {}
        Some("planar") => params.solver.full_rotations = false,
        Some("full") => params.solver.full_rotations = true,
        Some(other) => {
            return Err(format!(
                "--rotations must be planar or full, not \"{other}\""
            ))
        }
    }
    if let Some(fps) = a.number("fps")? {
        params.fps = fps;
    }
    if let Some(c) = a.number("cycles")? {
        if c.fract() != 0.0 {
            return Err(format!("--cycles must be a whole number, not {c}"));
        }
        params.cycles = Some(c.min(u32::MAX as f64) as u32);
    }
    let mut glb_options = AnimatedGlbOptions {
        space,
        quantize: !a.has("float"),
        texture: texture.clone(),
        ..Default::default()
    };
    if let Some(t) = a.number("tolerance")? {
        glb_options.tolerance_px = t;
    }
    let sketch = &project.sketch;
    let mut reporter = Reporter { last_tenth: 0 };
    let mut on_progress = |p: Progress| reporter.report(p);
    let mut stats = json!({});
    let mut warnings: Vec<String> = notes;
    let bake_ms;
    let setup_ms;
    let mut files = 1usize;
    let mut files_extra = 0usize;
    let bytes: usize;
    match &target {
        Output::PoseObj(path) | Output::PoseGlb(path) => {
            let t = time_s.unwrap_or(0.0);
            let b = Baker::new_pose(sketch, &params, t).map_err(|e| format!("{input}: {e}"))?;
            setup_ms = clock.now_ms() - t0;
            let pose = drive(b, &mut on_progress)?
                .finish_pose()
                .map_err(|e| e.to_string())?;
            bake_ms = clock.now_ms() - t0;
            let mut rest = pose.model.clone();
            rest.positions = pose.rest_positions.clone();
            let m = space_from_model(&rest, space);
            let mut extra = 0;
            let data = if matches!(target, Output::PoseGlb(_)) {
                write_pose_glb(
                    &pose.model,
                    m,
                    texture
                        .as_ref()
                        .map(|t| (t, pose.rest_positions.as_slice())),
                )?
            } else if let Some(t) = &texture {
                let p = Path::new(path);
                let stem = p.file_stem().and_then(|s| s.to_str()).unwrap_or("pose");
                let files = ObjFiles::new(t.clone(), stem);
                let uvs = files.uvs(&pose.rest_positions);
                let obj = ObjTexture {
                    uvs: &uvs,
                    mtl_file: &files.mtl_name,
                };
                extra = files.write(p.parent().unwrap_or(Path::new(".")))?;
                files_extra = 2;
                write_obj_with(&pose.model, m, space, Some(obj)).into_bytes()
            } else {
                write_obj_with(&pose.model, m, space, None).into_bytes()
            };
            bytes = data.len() + extra;
            std::fs::write(path, &data).map_err(|e| format!("cannot write {path}: {e}"))?;
            warnings.extend(pose.warnings);
            stats["frames"] = json!(1);
            stats["time_s"] = json!(pose.time_s);
            stats["solver"] = json!(pose.stats);
        }
        Output::AnimatedGlb(path) | Output::ObjSequence(path) => {
            let b = Baker::new_loop(sketch, &params).map_err(|e| format!("{input}: {e}"))?;
            setup_ms = clock.now_ms() - t0;
            let clip = drive(b, &mut on_progress)?
                .finish_loop()
                .map_err(|e| e.to_string())?;
            bake_ms = clock.now_ms() - t0;
            warnings.extend(clip.warnings.iter().cloned());
            clip_stats(&clip, &mut stats);
            if matches!(target, Output::AnimatedGlb(_)) {
                eprintln!("export: encoding the GLB");
                let glb = write_animated_glb(&clip, &glb_options)?;
                bytes = glb.bytes.len();
                std::fs::write(path, &glb.bytes)
                    .map_err(|e| format!("cannot write {path}: {e}"))?;
                warnings.extend(glb.warnings);
                stats["targets"] = json!(glb.targets);
                stats["keyframes"] = json!(glb.keyframes);
                stats["quantized"] = json!(glb_options.quantize);
                stats["max_error_px"] = json!(glb.max_error_px);
                stats["max_normal_error_deg"] = json!(glb.max_normal_error_deg);
            } else {
                let obj_files = texture.clone().map(|t| ObjFiles::new(t, "texture"));
                let (n, total) =
                    write_sequence(&clip, path, space, obj_files.as_ref(), &mut warnings)?;
                files = n;
                files_extra = if obj_files.is_some() { 2 } else { 0 };
                bytes = total;
            }
        }
    }
    stats["out"] = json!(out);
    stats["files"] = json!(files + files_extra);
    stats["textured"] = json!(texture.is_some());
    stats["bytes"] = json!(bytes);
    // setup: reading, modeling, settling and binding; bake: that and the solver frames.
    stats["ms"] = json!({
        "setup": setup_ms,
        "bake": bake_ms,
        "encode": clock.now_ms() - t0 - bake_ms,
        "total": clock.now_ms() - t0,
    });
    stats["warnings"] = json!(warnings);
    for w in &warnings {
        eprintln!("export: warning: {w}");
    }
    super::emit(&stats.to_string())
}

fn drive(mut b: Baker, on_progress: &mut dyn FnMut(Progress) -> bool) -> Result<Baker, String> {
    on_progress(b.progress());
    while !b.advance().map_err(|e| e.to_string())? {
        on_progress(b.progress());
    }
    on_progress(b.progress());
    Ok(b)
}

fn clip_stats(clip: &BakedClip, stats: &mut serde_json::Value) {
    stats["frames"] = json!(clip.frame_count());
    stats["fps"] = json!(clip.fps);
    stats["duration_s"] = json!(clip.duration_s);
    stats["cycle_s"] = json!(clip.cycle_s);
    stats["cycles"] = json!(clip.cycles);
    stats["closing_gap_px"] = json!(clip.closing_gap_px);
    stats["vertices"] = json!(clip.model.vertex_count());
    stats["solver"] = json!(clip.stats);
}

/// One OBJ per frame in `dir`: `frame-0000.obj`…, the clip's frames without the closing copy
/// (the sequence loops: the frame after the last is the first). All share the rest pose's
/// transform, so the same vertices come in the same order at consistent places. Textured, they
/// share one material file and image (`texture.mtl`, `texture.png|jpg`) and one set of `vt`s.
fn write_sequence(
    clip: &BakedClip,
    dir: &str,
    space: Space,
    texture: Option<&ObjFiles>,
    warnings: &mut Vec<String>,
) -> Result<(usize, usize), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {dir}: {e}"))?;
    let n = clip.frame_count();
    let digits = n.saturating_sub(1).to_string().len().max(4);
    let m = space_from_model(&clip.model, space);
    let mut total = 0;
    let uvs = texture.map(|t| t.uvs(&clip.model.positions));
    if let Some(t) = texture {
        total += t.write(Path::new(dir))?;
    }
    for k in 0..n {
        let name = Path::new(dir).join(format!("frame-{k:0digits$}.obj"));
        let obj = texture.zip(uvs.as_ref()).map(|(t, uvs)| ObjTexture {
            uvs,
            mtl_file: &t.mtl_name,
        });
        let text = write_obj_with(&clip.frame_model(k), m, space, obj);
        total += text.len();
        std::fs::write(&name, text).map_err(|e| format!("cannot write {}: {e}", name.display()))?;
    }
    let stale = Path::new(dir).join(format!("frame-{n:0digits$}.obj"));
    if stale.exists() {
        warnings.push(format!(
            "{dir} holds frames from a longer export after frame {}: remove them before playing \
             the sequence",
            n.saturating_sub(1)
        ));
    }
    Ok((n, total))
}
