//! Deterministic baking and the exports built on it: the loop's length and closure, byte-identical
//! reruns, pins following their motions, the animated GLB decoded back against the baked frames,
//! OBJ sequences, bounds and bad input.

mod common;

use common::mm;
use glam::{DVec2, DVec3};
use monster_mash::bake::{bake_loop, bake_pose, BakeError, BakeParams, BakedClip, Baker, Prepared};
use monster_mash::formats::animated_glb::{write_animated_glb, AnimatedGlbOptions};
use monster_mash::formats::obj::read_obj;
use monster_mash::formats::space::{space_from_model, Space};
use monster_mash::reconstruct::ReconstructParams;
use monster_mash::sketch::{format, Sketch};
use serde_json::Value;
use std::path::PathBuf;
use std::sync::OnceLock;

const WALK: &str = include_str!("fixtures/quadruped-walk.json");
const WALK_PATH: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/fixtures/quadruped-walk.json"
);
const STILL_PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/quadruped.json");
/// A coarse mesh keeps these tests fast; every property checked holds at any density.
const DENSITY_PX: f64 = 30.0;

fn walk() -> Sketch {
    format::parse(WALK).expect("fixture parses")
}

fn params(fps: f64) -> BakeParams {
    BakeParams {
        reconstruct: ReconstructParams::with_density(DENSITY_PX),
        fps,
        ..Default::default()
    }
}

/// The walk fixture's loop at 30 fps, baked once for the tests that only read it.
fn clip() -> &'static BakedClip {
    static CLIP: OnceLock<BakedClip> = OnceLock::new();
    CLIP.get_or_init(|| bake_loop(&walk(), &params(30.0), &mut |_| true).expect("bakes"))
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mm-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn max_distance(a: &[DVec3], b: &[DVec3]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| p.distance(*q))
        .fold(0.0, f64::max)
}

#[test]
fn the_loop_lasts_one_master_cycle_at_the_chosen_frame_rate() {
    let c = clip();
    assert!((c.cycle_s - 2.0).abs() < 1e-12, "cycle {}", c.cycle_s);
    assert!((c.duration_s - c.cycle_s).abs() < 1e-12);
    assert_eq!(c.frame_count(), 60, "2 s at 30 fps");
    assert_eq!(c.frames.len(), 61, "the closing frame is kept");
    assert_eq!(c.times_s.len(), 61);
    assert_eq!(c.times_s[0], 0.0);
    assert!((c.times_s[60] - 2.0).abs() < 1e-12);
    for w in c.times_s.windows(2) {
        assert!((w[1] - w[0] - 1.0 / 30.0).abs() < 1e-9, "even steps");
    }
    // A rate that does not divide the cycle keeps the clip's length and rounds the frames.
    let odd = bake_loop(&walk(), &params(7.3), &mut |_| true).unwrap();
    assert_eq!(odd.frame_count(), 15, "round(2 s × 7.3 fps)");
    assert!((odd.duration_s - 2.0).abs() < 1e-12);
    assert!((odd.fps - 7.5).abs() < 1e-12);
}

#[test]
fn the_last_frame_is_the_first_and_the_loop_closes_by_itself() {
    let c = clip();
    assert_eq!(c.frames[0], c.frames[c.frame_count()]);
    // Thanks to the pre-roll, the simulated pose one cycle on is the first one again (the
    // copy hides no jump): far below the size of one frame's step.
    let step = max_distance(&c.frames[1], &c.frames[0]);
    assert!(step > 0.5, "the model moves between frames ({step} px)");
    assert!(
        c.closing_gap_px < 0.05,
        "the loop misses its start by {} px",
        c.closing_gap_px
    );
    // Without a pre-roll the capture starts in the transient: the gap is real, and reported.
    let cold = BakeParams {
        preroll_loops: 0,
        ..params(30.0)
    };
    let cold = bake_loop(&walk(), &cold, &mut |_| true).unwrap();
    assert!(cold.closing_gap_px > c.closing_gap_px);
}

#[test]
fn every_frame_converges_and_pinned_points_follow_their_motions_within_a_pixel() {
    let c = clip();
    assert_eq!(c.stats.unconverged_frames, 0, "{:?}", c.stats);
    let sketch = walk();
    assert_eq!(c.pins.len(), sketch.pins.len(), "every pin binds");
    let animated = c.pins.iter().filter(|p| p.motion.is_some()).count();
    assert_eq!(animated, 1);
    for (k, frame) in c.frames.iter().enumerate() {
        for pin in &c.pins {
            let face = c.model.faces[pin.binding.face as usize];
            let at: DVec3 = (0..3)
                .map(|i| frame[face[i] as usize] * pin.binding.weights[i])
                .sum();
            let want = match &pin.motion {
                Some(t) => t.at_cycles(c.times_s[k] / c.cycle_s),
                None => pin.held_at,
            };
            let miss = at.truncate().distance(want);
            assert!(
                miss < 1.0,
                "frame {k}: pin {} is {miss} px from its target",
                pin.name
            );
        }
    }
    // The animated pin really goes round its 20 px circle.
    let head = c.pins.iter().find(|p| p.motion.is_some()).unwrap();
    let face = c.model.faces[head.binding.face as usize];
    let xs: Vec<DVec2> = c
        .frames
        .iter()
        .map(|f| {
            (0..3)
                .map(|i| f[face[i] as usize].truncate() * head.binding.weights[i])
                .sum()
        })
        .collect();
    let span = xs.iter().map(|p| p.distance(xs[0])).fold(0.0, f64::max);
    assert!((span - 40.0).abs() < 1.0, "the head's path spans {span} px");
}

#[test]
fn a_pose_at_a_time_is_the_clip_frame_at_that_time() {
    let c = clip();
    // Frame 15 is at 0.5 s; a pose baked alone at 0.5 s (its own pre-roll) lands on it.
    let pose = bake_pose(&walk(), &params(30.0), 0.5, &mut |_| true).unwrap();
    let d = max_distance(&pose.model.positions, &c.frames[15]);
    assert!(d < 0.5, "pose and clip frame differ by {d} px");
    assert_eq!(pose.rest_positions, c.model.positions);
}

#[test]
fn the_same_input_bakes_to_the_same_bits_and_a_cancel_stops_it() {
    let again = bake_loop(&walk(), &params(30.0), &mut |_| true).unwrap();
    assert_eq!(again.frames, clip().frames);
    // Progress goes up to the total; returning false cancels.
    let mut seen = Vec::new();
    let r = bake_loop(&walk(), &params(30.0), &mut |p| {
        seen.push(p);
        p.done < 5
    });
    assert_eq!(r.err(), Some(BakeError::Cancelled));
    assert!(seen.windows(2).all(|w| w[1].done == w[0].done + 1));
    assert_eq!(seen.last().unwrap().done, 5);
    assert!(seen[0].total > 60);
}

#[test]
fn a_bake_from_a_model_prepared_ahead_is_the_same_bits_and_only_fits_its_sketch() {
    // The app builds the model when the Export dialog opens, before the options are chosen:
    // a bake at another frame rate from it must equal one from the sketch.
    let p = params(20.0);
    let prepared = Prepared::new(&walk(), &params(30.0)).unwrap();
    assert!(
        prepared.fits(&walk(), &p),
        "frame rate is the bake's, not the model's"
    );
    let from_prepared = Baker::loop_from(prepared, &p)
        .unwrap()
        .finish_loop()
        .unwrap();
    let direct = bake_loop(&walk(), &p, &mut |_| true).unwrap();
    assert_eq!(from_prepared.frames, direct.frames);
    assert_eq!(
        from_prepared.frames.len(),
        41,
        "2 s at 20 fps, and the first frame again"
    );
    // The pose too.
    let prepared = Prepared::new(&walk(), &p).unwrap();
    let pose = Baker::pose_from(prepared, &p, 0.5)
        .unwrap()
        .finish_pose()
        .unwrap();
    let direct = bake_pose(&walk(), &p, 0.5, &mut |_| true).unwrap();
    assert_eq!(pose.model.positions, direct.model.positions);
    // Another sketch, or other model settings, do not fit, and a bake refuses them.
    let prepared = Prepared::new(&walk(), &p).unwrap();
    let mut moved = walk();
    moved.pins[0].at.x += 1.0;
    assert!(!prepared.fits(&moved, &p));
    let denser = BakeParams {
        reconstruct: ReconstructParams::with_density(20.0),
        ..p.clone()
    };
    assert!(!prepared.fits(&walk(), &denser));
    assert!(matches!(
        Baker::loop_from(prepared, &denser),
        Err(BakeError::BadParameter(_))
    ));
}

/// A tiny glTF reader for what the writer emits: accessors (dense, sparse, no view; float,
/// normalized int8/int16, uint16/uint32) of one GLB.
struct Glb {
    json: Value,
    bin: Vec<u8>,
}

impl Glb {
    fn parse(bytes: &[u8]) -> Glb {
        let glb = gltf::binary::Glb::from_slice(bytes).expect("a GLB container");
        Glb {
            json: serde_json::from_slice(&glb.json).expect("JSON chunk"),
            bin: glb.bin.map(|b| b.into_owned()).unwrap_or_default(),
        }
    }

    fn read_component(&self, at: usize, ctype: u64, normalized: bool) -> f64 {
        let b = &self.bin[at..];
        match ctype {
            5126 => f32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
            5122 => {
                let x = i16::from_le_bytes([b[0], b[1]]) as f64;
                if normalized {
                    (x / 32767.0).max(-1.0)
                } else {
                    x
                }
            }
            5120 => {
                let x = b[0] as i8 as f64;
                if normalized {
                    (x / 127.0).max(-1.0)
                } else {
                    x
                }
            }
            5123 => u16::from_le_bytes([b[0], b[1]]) as f64,
            5125 => u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
            other => panic!("unexpected component type {other}"),
        }
    }

    fn size(ctype: u64) -> usize {
        match ctype {
            5126 | 5125 => 4,
            5122 | 5123 => 2,
            _ => 1,
        }
    }

    /// Accessor `i` as rows of `n` components.
    fn accessor(&self, i: usize) -> Vec<Vec<f64>> {
        let a = &self.json["accessors"][i];
        let count = a["count"].as_u64().unwrap() as usize;
        let n = match a["type"].as_str().unwrap() {
            "SCALAR" => 1,
            "VEC3" => 3,
            t => panic!("type {t}"),
        };
        let ctype = a["componentType"].as_u64().unwrap();
        let normalized = a["normalized"].as_bool().unwrap_or(false);
        let size = Self::size(ctype);
        let mut rows = vec![vec![0.0; n]; count];
        if let Some(v) = a["bufferView"].as_u64() {
            let view = &self.json["bufferViews"][v as usize];
            let start = view["byteOffset"].as_u64().unwrap_or(0) as usize
                + a["byteOffset"].as_u64().unwrap_or(0) as usize;
            let stride = view["byteStride"].as_u64().map_or(n * size, |s| s as usize);
            for (r, row) in rows.iter_mut().enumerate() {
                for (c, x) in row.iter_mut().enumerate() {
                    *x = self.read_component(start + r * stride + c * size, ctype, normalized);
                }
            }
        }
        if let Some(s) = a.get("sparse") {
            let k = s["count"].as_u64().unwrap() as usize;
            let iv =
                &self.json["bufferViews"][s["indices"]["bufferView"].as_u64().unwrap() as usize];
            let vv =
                &self.json["bufferViews"][s["values"]["bufferView"].as_u64().unwrap() as usize];
            let ityp = s["indices"]["componentType"].as_u64().unwrap();
            let istart = iv["byteOffset"].as_u64().unwrap_or(0) as usize
                + s["indices"]["byteOffset"].as_u64().unwrap_or(0) as usize;
            let vstart = vv["byteOffset"].as_u64().unwrap_or(0) as usize
                + s["values"]["byteOffset"].as_u64().unwrap_or(0) as usize;
            let mut last = None;
            for e in 0..k {
                let idx = self.read_component(istart + e * Self::size(ityp), ityp, false) as usize;
                assert!(last.is_none_or(|l| idx > l), "sparse indices increase");
                last = Some(idx);
                for (c, x) in rows[idx].iter_mut().enumerate() {
                    *x = self.read_component(vstart + (e * n + c) * size, ctype, normalized);
                }
            }
        }
        rows
    }
}

/// The clip's frames in export space (the GLB's space), and the GLB decoded at each keyframe
/// as a player would: node name → per-keyframe positions of its vertices.
fn decode(glb: &Glb) -> Vec<(String, Vec<Vec<DVec3>>)> {
    let j = &glb.json;
    let weights = j["animations"][0]["samplers"][0]["output"]
        .as_u64()
        .map(|o| glb.accessor(o as usize));
    let keys = j["animations"][0]["samplers"][0]["input"]
        .as_u64()
        .map(|i| glb.accessor(i as usize).len())
        .unwrap_or(1);
    let mut out = Vec::new();
    for node in j["nodes"].as_array().unwrap() {
        let mesh = &j["meshes"][node["mesh"].as_u64().unwrap() as usize];
        let prim = &mesh["primitives"][0];
        let base = glb.accessor(prim["attributes"]["POSITION"].as_u64().unwrap() as usize);
        let targets: Vec<Vec<Vec<f64>>> = prim["targets"]
            .as_array()
            .map(|t| {
                t.iter()
                    .map(|t| glb.accessor(t["POSITION"].as_u64().unwrap() as usize))
                    .collect()
            })
            .unwrap_or_default();
        let mut frames = Vec::new();
        for key in 0..keys {
            let frame: Vec<DVec3> = (0..base.len())
                .map(|v| {
                    let mut p = DVec3::new(base[v][0], base[v][1], base[v][2]);
                    for (k, t) in targets.iter().enumerate() {
                        let w = weights.as_ref().unwrap()[key * targets.len() + k][0];
                        p += DVec3::new(t[v][0], t[v][1], t[v][2]) * w as f32 as f64;
                    }
                    p
                })
                .collect();
            frames.push(frame);
        }
        out.push((node["name"].as_str().unwrap().to_string(), frames));
    }
    out
}

#[test]
fn the_animated_glb_decodes_to_the_baked_frames_and_stays_closed() {
    let c = clip();
    let glb = write_animated_glb(c, &AnimatedGlbOptions::default()).unwrap();
    assert!(
        glb.targets >= 2 && glb.targets <= 32,
        "{} targets",
        glb.targets
    );
    assert_eq!(glb.keyframes, 61);
    assert!(glb.max_error_px <= 0.25, "error {} px", glb.max_error_px);
    let g = Glb::parse(&glb.bytes);
    let j = &g.json;
    assert_eq!(j["extensionsRequired"][0], "KHR_mesh_quantization");
    // One node per part side, named; a material per part.
    let names: Vec<&str> = j["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n["name"].as_str().unwrap())
        .collect();
    assert_eq!(names.len(), c.model.surfaces.len());
    for s in &c.model.surfaces {
        let want = format!("{}/{}", c.model.parts[s.part].name, s.side.name());
        assert!(
            names.contains(&want.as_str()),
            "{want} missing from {names:?}"
        );
    }
    let materials: Vec<&str> = j["materials"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    assert_eq!(materials.len(), c.model.parts.len());
    // The animation lasts the cycle and its first and last keyframes are equal.
    let anim = &j["animations"][0];
    let input = g.accessor(anim["samplers"][0]["input"].as_u64().unwrap() as usize);
    assert!((input[60][0] - 2.0).abs() < 1e-6);
    assert_eq!(
        j["accessors"][anim["samplers"][0]["input"].as_u64().unwrap() as usize]["max"][0],
        input[60][0]
    );
    let w = g.accessor(anim["samplers"][0]["output"].as_u64().unwrap() as usize);
    let k = glb.targets;
    assert_eq!(w.len(), 61 * k);
    assert_eq!(w[..k], w[60 * k..], "first and last keyframe weights");
    // Decoded frames match the baked ones within the tolerance, in the export space.
    let m = space_from_model(&c.model, Space::Export);
    let decoded = decode(&g);
    let mut worst: f64 = 0.0;
    // Each node's vertices are its faces' vertices in model order.
    let mut by_vertex: Vec<Option<Vec<DVec3>>> = vec![None; c.model.vertex_count()];
    for (name, frames) in &decoded {
        let si = c
            .model
            .surfaces
            .iter()
            .position(|s| format!("{}/{}", c.model.parts[s.part].name, s.side.name()) == *name)
            .unwrap();
        let mut verts: Vec<u32> = c
            .model
            .faces
            .iter()
            .zip(&c.model.face_surface)
            .filter(|(_, &s)| s as usize == si)
            .flat_map(|(f, _)| *f)
            .collect();
        verts.sort_unstable();
        verts.dedup();
        assert_eq!(frames[0].len(), verts.len(), "{name}: its own vertices");
        for (key, frame) in frames.iter().enumerate() {
            for (l, &v) in verts.iter().enumerate() {
                let want = m.transform_point3(c.frames[key][v as usize]);
                worst = worst.max(frame[l].distance(want) / 0.01);
            }
        }
        // A vertex shared by two part sides decodes to the same place in both, every frame.
        for (l, &v) in verts.iter().enumerate() {
            let track: Vec<DVec3> = frames.iter().map(|f| f[l]).collect();
            match &by_vertex[v as usize] {
                Some(other) => assert!(
                    max_distance(other, &track) < 1e-6,
                    "{name}: vertex {v} splits from its other side"
                ),
                None => by_vertex[v as usize] = Some(track),
            }
        }
    }
    assert!(worst <= 0.25 + 1e-3, "decoded frames are {worst} px off");
    assert!(
        (worst - glb.max_error_px).abs() < 0.01,
        "reported {} px",
        glb.max_error_px
    );
}

#[test]
fn long_clips_are_subsampled_and_targets_are_bounded_with_warnings() {
    let mut sketch = walk();
    // A second pin on another rhythm (its own jittery path) makes the loop much richer.
    let n = 120;
    let samples: Vec<DVec2> = (0..n)
        .map(|k| {
            let a = k as f64 / n as f64 * std::f64::consts::TAU;
            DVec2::new(
                500.0 + 12.0 * (3.0 * a).sin(),
                340.0 + 9.0 * (5.0 * a).cos(),
            )
        })
        .collect();
    sketch.pins[4].motion = Some(monster_mash::animation::Track::new(samples, 1));
    let p = BakeParams {
        max_frames: 20,
        ..params(30.0)
    };
    let c = bake_loop(&sketch, &p, &mut |_| true).unwrap();
    assert_eq!(c.frame_count(), 20);
    assert!((c.duration_s - 2.0).abs() < 1e-12, "still one whole cycle");
    assert!(
        c.warnings
            .iter()
            .any(|w| w.contains("sampled at 10.00 fps")),
        "{:?}",
        c.warnings
    );
    let glb = write_animated_glb(
        &c,
        &AnimatedGlbOptions {
            max_targets: 3,
            tolerance_px: 0.01,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(glb.targets, 3);
    assert!(
        glb.warnings
            .iter()
            .any(|w| w.contains("more independent motion than 3 morph targets")),
        "{:?}",
        glb.warnings
    );
}

#[test]
fn mm_export_writes_identical_files_twice_with_a_statistics_line() {
    let (a, b) = (tmp("a.glb"), tmp("b.glb"));
    let density = DENSITY_PX.to_string();
    for out in [&a, &b] {
        let (code, stdout, stderr) = mm(&[
            "export",
            WALK_PATH,
            "--out",
            out.to_str().unwrap(),
            "--fps",
            "15",
            "--density",
            &density,
        ]);
        assert_eq!(code, 0, "{stderr}");
        assert!(
            stderr.contains("baking 100%"),
            "progress on stderr: {stderr}"
        );
        let stats: Value = serde_json::from_str(stdout.trim()).expect("one JSON line");
        assert_eq!(stats["frames"], 30);
        assert_eq!(stats["keyframes"], 31);
        assert!(stats["targets"].as_u64().unwrap() >= 2);
        assert_eq!(
            stats["bytes"].as_u64().unwrap(),
            std::fs::metadata(out).unwrap().len()
        );
        assert!(stats["ms"]["total"].as_f64().unwrap() > 0.0);
        assert_eq!(stats["warnings"], Value::Array(vec![]));
    }
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}

#[test]
fn mm_export_writes_an_obj_per_frame_with_the_same_vertices_in_the_same_order() {
    let dir = tmp("frames");
    let _ = std::fs::remove_dir_all(&dir);
    let density = DENSITY_PX.to_string();
    let dir_arg = format!("{}/", dir.display());
    let (code, stdout, stderr) = mm(&[
        "export",
        WALK_PATH,
        "--out",
        &dir_arg,
        "--fps",
        "10",
        "--density",
        &density,
        "--space",
        "canvas",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let stats: Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(stats["files"], 20);
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names.len(), 20);
    assert_eq!(names[0], "frame-0000.obj");
    assert_eq!(names[19], "frame-0019.obj");
    let frames: Vec<_> = names
        .iter()
        .map(|n| read_obj(&std::fs::read_to_string(dir.join(n)).unwrap()))
        .collect();
    let c = bake_loop(&walk(), &params(10.0), &mut |_| true).unwrap();
    for (k, (v, f, groups)) in frames.iter().enumerate() {
        assert_eq!(v.len(), frames[0].0.len(), "frame {k}: vertex count");
        assert_eq!(f, &frames[0].1, "frame {k}: same faces, same order");
        assert_eq!(groups, &frames[0].2, "frame {k}: same groups");
        // Canvas space: the baked positions themselves (printed to 6 decimals).
        let d = max_distance(v, &c.frames[k]);
        assert!(d < 1e-5, "frame {k} is {d} px from the bake");
    }
    assert!(frames[0].2.iter().any(|(g, _)| g == "head/front"));
    assert!(
        max_distance(&frames[5].0, &frames[0].0) > 1.0,
        "frames differ"
    );
}

#[test]
fn mm_export_writes_a_pose_at_a_time() {
    let out = tmp("pose.obj");
    let density = DENSITY_PX.to_string();
    let (code, stdout, stderr) = mm(&[
        "export",
        WALK_PATH,
        "--out",
        out.to_str().unwrap(),
        "--time",
        "0.5",
        "--density",
        &density,
        "--space",
        "canvas",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let stats: Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(stats["frames"], 1);
    let (v, _, _) = read_obj(&std::fs::read_to_string(&out).unwrap());
    let d = max_distance(&v, &clip().frames[15]);
    assert!(d < 0.5, "the pose at 0.5 s is {d} px from frame 15");
    // A still sketch has a pose too (its pins held), and a GLB of it is a still model.
    let glb = tmp("still.glb");
    let (code, _, stderr) = mm(&[
        "export",
        STILL_PATH,
        "--out",
        glb.to_str().unwrap(),
        "--time",
        "0",
        "--density",
        &density,
    ]);
    assert_eq!(code, 0, "{stderr}");
    let g = Glb::parse(&std::fs::read(&glb).unwrap());
    assert!(g.json.get("animations").is_none());
}

#[test]
fn bad_input_gets_a_clear_message() {
    // Nothing recorded.
    let e = bake_loop(
        &format::parse(include_str!("fixtures/quadruped.json")).unwrap(),
        &params(30.0),
        &mut |_| true,
    )
    .unwrap_err();
    assert_eq!(e, BakeError::NoMotion);
    assert!(e.to_string().contains("no pin has a recorded motion"));
    let out = tmp("x.glb");
    let out = out.to_str().unwrap();
    let (code, _, stderr) = mm(&["export", STILL_PATH, "--out", out]);
    assert_ne!(code, 0);
    assert!(
        stderr.contains("quadruped.json") && stderr.contains("no pin has a recorded motion"),
        "{stderr}"
    );
    // A corrupt file.
    let broken = tmp("broken.json");
    std::fs::write(&broken, &WALK[..WALK.len() / 2]).unwrap();
    let (code, _, stderr) = mm(&["export", broken.to_str().unwrap(), "--out", out]);
    assert_ne!(code, 0);
    assert!(stderr.contains("broken.json"), "{stderr}");
    // A damaged motion.
    let damaged = tmp("damaged.json");
    std::fs::write(
        &damaged,
        WALK.replace(
            "\"motion\":{\"samples\":[",
            "\"motion\":{\"speed_log2\":9,\"samples\":[",
        ),
    )
    .unwrap();
    let (code, _, stderr) = mm(&["export", damaged.to_str().unwrap(), "--out", out]);
    assert_ne!(code, 0);
    assert!(stderr.contains("motion"), "{stderr}");
    // Bad options.
    for (args, says) in [
        (vec!["--fps", "0"], "--fps"),
        (vec!["--fps", "1000"], "frame rate"),
        (vec!["--cycles", "1.5"], "--cycles"),
        (vec!["--time", "-1"], "--time"),
        (vec!["--space", "paper"], "--space"),
    ] {
        let mut a = vec!["export", WALK_PATH, "--out", out];
        a.extend(args);
        let (code, _, stderr) = mm(&a);
        assert_ne!(code, 0, "{a:?}");
        assert!(stderr.contains(says), "{a:?}: {stderr}");
    }
    let (code, _, stderr) = mm(&["export", WALK_PATH, "--out", "anim.gif"]);
    assert_ne!(code, 0);
    assert!(stderr.contains("--out must be"), "{stderr}");
    assert!(!std::path::Path::new("anim.gif").exists());
}
