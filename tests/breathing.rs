//! Breathing (`parts[].breathing = { "amplitude", "beats" }`): a breathing part's volume swings
//! by its amplitude over each breath and comes back at the period — in the solver, in the bake
//! and in the GLB `mm export` writes — while a part that does not breathe keeps its volume; the
//! field survives the sketch format, projects and share links, and bad values get a message.

mod common;

use common::*;
use glam::{DVec2, DVec3};
use monster_mash::bake::{bake_loop, BakeParams, BakedClip};
use monster_mash::formats::project::{self, Project};
use monster_mash::formats::share_link::{self, ShareOptions};
use monster_mash::mesh::Model;
use monster_mash::reconstruct::ReconstructParams;
use monster_mash::sketch::breathing::Breathing;
use monster_mash::sketch::format::{self, FormatError};
use monster_mash::sketch::{PinSpec, Sketch};

/// Coarse meshes keep these fast; volume ratios hold at any density.
const DENSITY_PX: f64 = 20.0;
/// At 120 bpm a beat is 0.5 s: a breath of 4 beats lasts 2 s.
const TEMPO_BPM: f64 = 120.0;

fn params() -> BakeParams {
    BakeParams {
        reconstruct: ReconstructParams::with_density(DENSITY_PX),
        tempo_bpm: TEMPO_BPM,
        fps: 20.0,
        ..Default::default()
    }
}

/// Two separate blobs (nothing joins them): "lung" breathes with `breathing`, "rock" never.
fn lung_and_rock(breathing: Option<Breathing>) -> Sketch {
    let mut lung = part(
        "lung",
        ellipse(DVec2::new(300.0, 400.0), DVec2::new(110.0, 80.0), 96),
    );
    lung.breathing = breathing;
    sketch(vec![
        lung,
        part(
            "rock",
            ellipse(DVec2::new(700.0, 400.0), DVec2::new(90.0, 90.0), 96),
        ),
    ])
}

/// The volume (px³) enclosed by `part`'s faces, closed over the loop where the part joins
/// others by a fan from that loop's mean point (exact for a part that joins nothing).
fn part_volume(m: &Model, positions: &[DVec3], part: usize) -> f64 {
    let faces: Vec<[u32; 3]> = m
        .faces
        .iter()
        .zip(&m.face_surface)
        .filter(|(_, &s)| m.surfaces[s as usize].part == part)
        .map(|(f, _)| *f)
        .collect();
    // Edges used once by the part's faces are where it opens onto its host.
    let mut count = std::collections::HashMap::new();
    for f in &faces {
        for k in 0..3 {
            let (a, b) = (f[k], f[(k + 1) % 3]);
            *count.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    let open: std::collections::BTreeSet<u32> = count
        .iter()
        .filter(|(_, &n)| n == 1)
        .flat_map(|(&(a, b), _)| [a, b])
        .collect();
    let c = if open.is_empty() {
        DVec3::ZERO
    } else {
        open.iter().map(|&v| positions[v as usize]).sum::<DVec3>() / open.len() as f64
    };
    faces
        .iter()
        .map(|f| {
            let [a, b, d] = f.map(|i| positions[i as usize] - c);
            a.dot(b.cross(d)) / 6.0
        })
        .sum()
}

/// Per frame, `part`'s volume over its rest volume, minus 1.
fn swings(clip: &BakedClip, part: usize) -> Vec<f64> {
    let v0 = part_volume(&clip.model, &clip.model.positions, part);
    clip.frames
        .iter()
        .map(|f| part_volume(&clip.model, f, part) / v0 - 1.0)
        .collect()
}

/// Half the peak-to-peak swing.
fn measured_amplitude(s: &[f64]) -> f64 {
    let max = s.iter().copied().fold(f64::MIN, f64::max);
    let min = s.iter().copied().fold(f64::MAX, f64::min);
    (max - min) / 2.0
}

#[test]
fn a_breathing_part_swings_its_volume_by_the_amplitude_and_comes_back_at_the_period() {
    let b = Breathing::new(0.2, 4).unwrap();
    let clip = bake_loop(&lung_and_rock(Some(b)), &params(), &mut |_| true).expect("bakes");
    // No pin moves: the breath is the loop (4 beats of 0.5 s).
    assert!((clip.duration_s - 2.0).abs() < 1e-9, "{}", clip.duration_s);
    assert_eq!(clip.frame_count(), 40);
    let lung = swings(&clip, 0);
    let a = measured_amplitude(&lung);
    println!("lung: amplitude {a:.4}; per frame {lung:.3?}");
    assert!(
        (0.16..=0.24).contains(&a),
        "amplitude {a} (want 0.2 ± 20 %)"
    );
    // In phase with the sine: up at a quarter, down at three quarters, back at the period.
    assert!(lung[10] > 0.16, "quarter: {}", lung[10]);
    assert!(lung[30] < -0.16, "three quarters: {}", lung[30]);
    assert!(lung[0].abs() < 0.01 && lung[20].abs() < 0.02, "{lung:?}");
    assert!(
        clip.closing_gap_px < 0.5,
        "the breath comes back to its first pose by itself: {} px",
        clip.closing_gap_px
    );
    // The part that does not breathe keeps its volume throughout.
    let rock = swings(&clip, 1);
    let r = measured_amplitude(&rock);
    assert!(r < 1e-3, "rock swings by {r}");
    // It is the whole rest shape that scales: the outline widens too, not only the depth.
    let width = |f: &[DVec3]| {
        let xs = clip
            .model
            .vertex_part
            .iter()
            .zip(f)
            .filter(|(&p, _)| p == 0)
            .map(|(_, q)| q.x);
        let (lo, hi) = xs.fold((f64::MAX, f64::MIN), |(l, h), x| (l.min(x), h.max(x)));
        hi - lo
    };
    let w0 = width(&clip.frames[0]);
    let grown = width(&clip.frames[10]) / w0;
    assert!(
        (grown - 1.2f64.cbrt()).abs() < 0.02,
        "width grew {grown}x at the top of the breath (want about {})",
        1.2f64.cbrt()
    );
}

#[test]
fn a_breathing_part_joined_to_a_body_swings_its_own_volume_by_the_amplitude() {
    // The quadruped's body breathes; legs and head join it and do not.
    let mut s = quadruped();
    let body = s.parts.iter().position(|p| p.name == "body").unwrap();
    let head = s.parts.iter().position(|p| p.name == "head").unwrap();
    s.parts[body].breathing = Some(Breathing::new(0.3, 2).unwrap());
    let clip = bake_loop(&s, &params(), &mut |_| true).expect("bakes");
    assert!((clip.duration_s - 1.0).abs() < 1e-9, "{}", clip.duration_s);
    let a = measured_amplitude(&swings(&clip, body));
    let h = measured_amplitude(&swings(&clip, head));
    println!("body amplitude {a:.4}, head {h:.4}");
    assert!(
        (0.24..=0.36).contains(&a),
        "body amplitude {a} (want 0.3 ± 20 %)"
    );
    assert!(h < 0.1 * a, "the head swings by {h}");
    assert!(clip.closing_gap_px < 0.5, "{} px", clip.closing_gap_px);
}

#[test]
fn with_no_breathing_nothing_changes() {
    // Amplitude 0 is no breathing: the walk bakes to the same bits with or without the field.
    let walk = format::parse(QUADRUPED_WALK).unwrap();
    let mut zero = walk.clone();
    zero.parts[2].breathing = Some(Breathing::new(0.0, 4).unwrap());
    let a = bake_loop(&walk, &params(), &mut |_| true).unwrap();
    let b = bake_loop(&zero, &params(), &mut |_| true).unwrap();
    assert_eq!(a.frames, b.frames);
    // And with nothing moving and nothing breathing there is no loop to bake.
    let still = lung_and_rock(None);
    assert!(bake_loop(&still, &params(), &mut |_| true).is_err());
}

#[test]
fn breathing_follows_the_tempo_and_fits_the_master_cycle() {
    let b = Breathing::new(0.1, 3).unwrap();
    // Free: 60 / bpm a beat.
    assert!((b.period_s(monster_mash::sketch::breathing::beat_s(120.0, None)) - 1.5).abs() < 1e-12);
    // Once a master cycle of 2.1 s exists at about 120 bpm, its beats are 2.1 / 4 s.
    let beat = monster_mash::sketch::breathing::beat_s(120.0, Some(2.1));
    assert!((beat - 0.525).abs() < 1e-12, "{beat}");
    // The scale's cube is 1 + a sin: the volume factor.
    for k in 0..12 {
        let t = k as f64 * 0.125;
        let s = b.scale_at(t, 0.5);
        let want = 1.0 + 0.1 * (std::f64::consts::TAU * t / 1.5).sin();
        assert!((s.powi(3) - want).abs() < 1e-12, "t {t}: {s}");
    }
    // With a recorded motion the clip is the master cycle, and breaths are counted in its beats.
    let mut walk = format::parse(QUADRUPED_WALK).unwrap();
    walk.parts[2].breathing = Some(Breathing::new(0.2, 2).unwrap());
    let clip = bake_loop(&walk, &params(), &mut |_| true).unwrap();
    assert!(
        clip.warnings.iter().all(|w| !w.contains("breathing")),
        "{:?}",
        clip.warnings
    );
    let a = measured_amplitude(&swings(&clip, 2));
    assert!(a > 0.15, "the walking body breathes by {a}");
}

#[test]
fn breathing_round_trips_and_files_without_it_stay_as_they_were() {
    let plain = format::to_json(&lung_and_rock(None));
    assert!(!plain.contains("breathing"));
    assert_eq!(format::to_json(&format::parse(&plain).unwrap()), plain);
    let s = lung_and_rock(Some(Breathing::new(0.25, 6).unwrap()));
    let text = format::to_json(&s);
    assert!(
        text.contains("\"breathing\":{\"amplitude\":0.25,\"beats\":6}"),
        "{text}"
    );
    let back = format::parse(&text).unwrap();
    assert_eq!(
        back.parts[0].breathing,
        Some(Breathing::new(0.25, 6).unwrap())
    );
    assert_eq!(back.parts[1].breathing, None);
    let p = Project::from_sketch(s);
    let (opened, _) = project::open(&project::save(&p).unwrap()).unwrap();
    assert_eq!(opened.sketch.parts[0].breathing, back.parts[0].breathing);
    let link = share_link::encode(&p, ShareOptions::default()).unwrap();
    let (shared, _) = share_link::decode(&link.fragment).unwrap();
    assert_eq!(shared.sketch.parts[0].breathing, back.parts[0].breathing);
    assert_eq!(shared.sketch.parts[1].breathing, None);
    assert_eq!(
        share_link::encode(&shared, ShareOptions::default())
            .unwrap()
            .fragment,
        link.fragment
    );
    // A project without breathing makes the link it made before the field existed (no flag,
    // no bytes), so older links open as before.
    let none = share_link::encode(
        &Project::from_sketch(lung_and_rock(None)),
        ShareOptions::default(),
    )
    .unwrap();
    let (opened, _) = share_link::decode(&none.fragment).unwrap();
    assert!(opened.sketch.parts.iter().all(|p| p.breathing.is_none()));
    assert!(none.fragment.len() < link.fragment.len());
}

#[test]
fn a_bad_breathing_gets_a_message_naming_it() {
    let with = |b: &str| {
        let mut v: serde_json::Value =
            serde_json::from_str(&format::to_json(&lung_and_rock(None))).unwrap();
        v["parts"][1]["breathing"] = serde_json::from_str(b).unwrap();
        format::parse(&v.to_string())
    };
    assert!(with("null").unwrap().parts[1].breathing.is_none());
    assert_eq!(
        with(r#"{"amplitude":0.3,"beats":32}"#).unwrap().parts[1].breathing,
        Some(Breathing::new(0.3, 32).unwrap())
    );
    for (bad, says) in [
        (r#"{"amplitude":0.5,"beats":4}"#, "0 to 0.3"),
        (r#"{"amplitude":-0.1,"beats":4}"#, "0 to 0.3"),
        (r#"{"amplitude":"lots","beats":4}"#, "must be a number"),
        (r#"{"amplitude":0.1,"beats":0}"#, "whole number of beats"),
        (r#"{"amplitude":0.1,"beats":2.5}"#, "whole number of beats"),
        (r#"{"amplitude":0.1,"beats":33}"#, "whole number of beats"),
        (r#"{"amplitude":0.1,"beats":-3}"#, "whole number of beats"),
        (r#"{"beats":4}"#, "needs an \"amplitude\""),
        (r#"{"amplitude":0.1}"#, "needs \"beats\""),
        (
            r#"{"amplitude":0.1,"beats":4,"rate":2}"#,
            "unknown field \"rate\"",
        ),
        (r#"0.2"#, "must be an object"),
    ] {
        match with(bad) {
            Err(e @ FormatError::Breathing { part: 1, .. }) => {
                let m = e.to_string();
                assert!(m.contains("part 1") && m.contains(says), "{bad}: {m}");
            }
            other => panic!("{bad}: {:?}", other.map(|s| s.parts[1].breathing)),
        }
    }
}

/// Signed volume (export units³) of every triangle of an animated GLB at each keyframe, and
/// of the nodes whose names start with `part/` alone.
fn glb_volumes(bytes: &[u8], part: &str) -> (Vec<f64>, Vec<f64>) {
    // Without validation: gltf 1.4 takes a sparse accessor with no dense buffer view (valid
    // glTF, and what the exporter writes for targets that move few vertices) for an error.
    let g = gltf::Gltf::from_slice_without_validation(bytes).expect("a GLB");
    let blob = g.blob.as_deref().expect("a binary chunk");
    let anim = g.animations().next().expect("an animation");
    let channel = anim.channels().next().expect("a channel");
    let r = channel.reader(|_| Some(blob));
    let keys = r.read_inputs().expect("key times").count();
    let weights: Vec<f32> = match r.read_outputs().expect("weights") {
        gltf::animation::util::ReadOutputs::MorphTargetWeights(w) => w.into_f32().collect(),
        _ => panic!("not morph weights"),
    };
    let (mut all, mut own) = (vec![0.0; keys], vec![0.0; keys]);
    for node in g.nodes() {
        let Some(mesh) = node.mesh() else { continue };
        let matrix =
            glam::DMat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(f64::from)));
        let mine = node.name().unwrap_or("").starts_with(&format!("{part}/"));
        for prim in mesh.primitives() {
            let r = prim.reader(|_| Some(blob));
            let base: Vec<DVec3> = r
                .read_positions()
                .expect("positions")
                .map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64))
                .collect();
            let targets: Vec<Vec<DVec3>> = r
                .read_morph_targets()
                .map(|(p, _, _)| {
                    p.expect("position target")
                        .map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64))
                        .collect()
                })
                .collect();
            let index: Vec<u32> = r.read_indices().expect("indices").into_u32().collect();
            let k = targets.len();
            for key in 0..keys {
                let at: Vec<DVec3> = (0..base.len())
                    .map(|v| {
                        let mut p = base[v];
                        for (t, target) in targets.iter().enumerate() {
                            p += target[v] * weights[key * k + t] as f64;
                        }
                        matrix.transform_point3(p)
                    })
                    .collect();
                let v: f64 = index
                    .chunks_exact(3)
                    .map(|f| {
                        let [a, b, c] = [f[0], f[1], f[2]].map(|i| at[i as usize]);
                        a.dot(b.cross(c)) / 6.0
                    })
                    .sum();
                all[key] += v;
                if mine {
                    own[key] += v;
                }
            }
        }
    }
    (all, own)
}

#[test]
fn mm_export_writes_a_glb_whose_breathing_part_swings_its_volume_by_the_amplitude() {
    let dir = std::env::temp_dir().join(format!("mm-breathing-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut s = lung_and_rock(Some(Breathing::new(0.2, 4).unwrap()));
    // A pin held still changes nothing; it makes the file a project with pins, as users have.
    s.pins.push(PinSpec {
        name: Some("still".into()),
        ..PinSpec::at(DVec2::new(700.0, 400.0))
    });
    let sketch_path = dir.join("lung.json");
    std::fs::write(&sketch_path, format::to_json(&s)).unwrap();
    let out = dir.join("lung.glb");
    let (code, stdout, stderr) = mm(&[
        "export",
        sketch_path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--density",
        "20",
        "--fps",
        "20",
        "--float",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("\"frames\":"), "{stdout}");
    let (all, lung) = glb_volumes(&std::fs::read(&out).unwrap(), "lung");
    // Sketch files have the default tempo (100 bpm): 4 beats last 2.4 s, 48 frames at 20 fps.
    assert_eq!(all.len(), 49);
    let v0 = lung[0];
    let rel: Vec<f64> = lung.iter().map(|v| v / v0 - 1.0).collect();
    let a = measured_amplitude(&rel);
    println!("GLB lung amplitude {a:.4}");
    assert!((0.16..=0.24).contains(&a), "amplitude {a}: {rel:.3?}");
    // The whole mesh changes by the lung's change alone (the rock keeps its volume).
    for k in 0..all.len() {
        let rock = all[k] - lung[k];
        assert!(
            (rock / (all[0] - lung[0]) - 1.0).abs() < 2e-3,
            "frame {k}: rock {rock}"
        );
    }
    assert!((rel[48] - rel[0]).abs() < 1e-9, "the clip closes");
    let _ = std::fs::remove_dir_all(&dir);
}
