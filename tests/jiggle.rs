//! Jiggle (`parts[].jiggle = { "stiffness", "damping" }`): a jiggling part lags its host while
//! the host moves and swings past it when the host stops, as the damped spring of
//! `sketch::jiggle` says (measured against its closed-form solution), then settles; stiffer lags
//! less, critically damped does not overshoot, a still model does not move; in the bake the
//! depth order holds on the jiggled frames, the loop closes and the result differs from the
//! same project without jiggle; the field survives files and share links, and bad values get a
//! message naming the part.

mod common;

use common::*;
use glam::{DVec2, DVec3};
use monster_mash::animation::Track;
use monster_mash::bake::{bake_loop, BakeParams, BakedClip};
use monster_mash::formats::project::{self, Project};
use monster_mash::formats::share_link::{self, ShareOptions};
use monster_mash::reconstruct::ReconstructParams;
use monster_mash::sketch::format::{self, FormatError};
use monster_mash::sketch::jiggle::Jiggle;
use monster_mash::sketch::{PinSpec, Sketch};
use monster_mash::solver::jiggle::Springs;
use monster_mash::solver::layer_order::LayerOrder;
use monster_mash::solver::layering::LayerSearch;
use monster_mash::solver::{RestModel, SolverParams};

/// Coarse meshes keep these fast; the spring does not depend on the density.
const DENSITY_PX: f64 = 20.0;
/// The master clock's sample rate (Hz).
const RATE: f64 = 60.0;

/// A body and a long tail hanging from its underside (an open stroke from inside it, so the
/// tail joins it by a seam).
fn body_and_tail(jiggle: Option<Jiggle>) -> Sketch {
    let mut tail = part("tail", limb(DVec2::new(480.0, 440.0), 40.0, 160.0));
    tail.jiggle = jiggle;
    sketch(vec![
        part(
            "body",
            ellipse(DVec2::new(400.0, 400.0), DVec2::new(150.0, 90.0), 96),
        ),
        tail,
    ])
}

/// The body's pin: moves right by 80 px over 0.5 s (eased), holds 0.5 s, back over 0.5 s,
/// holds 0.5 s (a loop of 2 s).
fn with_motion(mut s: Sketch) -> Sketch {
    let at = DVec2::new(360.0, 420.0);
    let ease = |t: f64| t * t * (3.0 - 2.0 * t);
    let samples = (0..120)
        .map(|i| {
            let t = i as f64 / RATE;
            let x = match t {
                t if t < 0.5 => ease(t / 0.5),
                t if t < 1.0 => 1.0,
                t if t < 1.5 => 1.0 - ease((t - 1.0) / 0.5),
                _ => 0.0,
            };
            at + DVec2::new(80.0 * x, 0.0)
        })
        .collect();
    s.pins.push(PinSpec {
        name: Some("body".into()),
        motion: Some(Track::new(samples, 0)),
        ..PinSpec::at(at)
    });
    s
}

fn rest_of(s: &Sketch) -> RestModel {
    let rec = monster_mash::reconstruct::reconstruct(
        s,
        &ReconstructParams::with_density(DENSITY_PX),
        &monster_mash::clock::NoClock,
    )
    .expect("models");
    RestModel::new(rec.model, SolverParams::default())
}

/// The tail vertex its spring moves most (weight 1: the farthest from the seam).
fn tip(rest: &RestModel, springs: &Springs) -> usize {
    // Displace nothing but read the weights through a unit lag: jiggle a still copy by hand.
    let probe = {
        let mut s = springs.clone();
        let n = rest.rest_xy.len();
        s.reset();
        s.advance(&[DVec2::ZERO], 0.0);
        // A driver jump with no time passing leaves the spring where it was: a lag of −1 px.
        s.advance(&[DVec2::new(1.0, 0.0)], 0.0);
        s.jiggled(&vec![DVec2::ZERO; n])
    };
    (0..probe.len())
        .min_by(|&a, &b| probe[a].x.total_cmp(&probe[b].x))
        .unwrap()
}

/// The host's displacement: a ramp at `v` px/s along x until `stop` s, then still.
fn ramp(t: f64, v: f64, stop: f64) -> DVec2 {
    DVec2::new(v * t.min(stop), 0.0)
}

/// Runs the springs of `j` on the tail, the whole model carried rigidly along `host(t)`, at
/// frames `dts` apart; returns (t, the tip's lag behind the host along x) per frame.
fn run(j: Jiggle, dts: &[f64], host: impl Fn(f64) -> DVec2) -> Vec<(f64, f64)> {
    let rest = rest_of(&body_and_tail(Some(j)));
    let mut springs = Springs::new(&rest, &[None, Some(j)]).expect("the tail jiggles");
    let tip = tip(&rest, &springs);
    let mut t = 0.0;
    let mut out = Vec::new();
    for &dt in std::iter::once(&0.0).chain(dts) {
        t += dt;
        let h = host(t);
        let xy: Vec<DVec2> = rest.rest_xy.iter().map(|&p| p + h).collect();
        springs.advance(&springs.drivers(&rest.rest_xy, &xy), dt);
        let shown = springs.jiggled(&xy);
        out.push((t, shown[tip].x - xy[tip].x));
    }
    out
}

/// The closed form of x'' = −ω²(x − h) − 2ζω x' for a ramp at v stopping at `stop` from the
/// steady lag: the lag behind the host at `t` (≥ stop), along x.
fn expected_after_stop(j: Jiggle, v: f64, since_stop: f64) -> f64 {
    let w = j.omega();
    let a = j.damping * w;
    let wd = (w * w - a * a).max(0.0).sqrt();
    let (y0, u0) = (-2.0 * j.damping * v / w, v);
    let t = since_stop;
    let e = (-a * t).exp();
    if wd < 1e-9 {
        e * (y0 + (u0 + a * y0) * t)
    } else {
        e * (y0 * (wd * t).cos() + (u0 + a * y0) / wd * (wd * t).sin())
    }
}

#[test]
fn the_tip_lags_while_the_host_moves_and_overshoots_after_it_stops_then_settles() {
    let j = Jiggle::new(0.3, 0.2).unwrap();
    let v = 200.0;
    let dts = vec![1.0 / RATE; 8 * 60];
    let lag = run(j, &dts, |t| ramp(t, v, 3.0));
    // Steadily moving: behind by 2ζv/ω.
    let steady = -2.0 * j.damping * v / j.omega();
    let moving = lag
        .iter()
        .find(|(t, _)| (*t - 2.95).abs() < 1e-9)
        .unwrap()
        .1;
    println!(
        "f {:.3} Hz, steady lag {moving:.4} px (expected {steady:.4})",
        j.frequency_hz()
    );
    assert!(moving < 0.0, "the tip trails the host: {moving}");
    assert!((moving / steady - 1.0).abs() < 0.02, "{moving} vs {steady}");
    // Stopped: it swings past the host by the closed form's overshoot, then settles.
    let after: Vec<(f64, f64)> = lag
        .iter()
        .filter(|(t, _)| *t > 3.0 + 1e-9)
        .copied()
        .collect();
    let peak = after.iter().map(|p| p.1).fold(f64::MIN, f64::max);
    let want = (1..=3000)
        .map(|k| expected_after_stop(j, v, k as f64 * 1e-3))
        .fold(f64::MIN, f64::max);
    println!("overshoot {peak:.4} px (closed form {want:.4})");
    assert!(peak > 0.5, "it overshoots: {peak}");
    assert!((peak / want - 1.0).abs() < 0.03, "{peak} vs {want}");
    for &(t, l) in &after {
        let e = expected_after_stop(j, v, t - 3.0);
        assert!((l - e).abs() < 1e-3 * v, "t {t}: {l} vs {e}");
    }
    let last = after.last().unwrap().1;
    assert!(last.abs() < 0.01, "settled: {last}");
}

#[test]
fn stiffer_lags_less_critical_damping_does_not_overshoot_and_frames_do_not_matter() {
    let v = 200.0;
    let dts = vec![1.0 / RATE; 4 * 60];
    let peak_lag = |j: Jiggle| {
        run(j, &dts, |t| ramp(t, v, 1.0))
            .iter()
            .map(|p| p.1)
            .fold(0.0f64, |m, l| m.max(-l))
    };
    let soft = peak_lag(Jiggle::new(0.2, 0.3).unwrap());
    let stiff = peak_lag(Jiggle::new(0.8, 0.3).unwrap());
    println!("lag: soft {soft:.3} px, stiff {stiff:.3} px");
    assert!(stiff < 0.5 * soft, "{stiff} vs {soft}");
    // Critically damped: it catches up without passing the host.
    let critical = run(Jiggle::new(0.3, 1.0).unwrap(), &dts, |t| ramp(t, v, 1.0));
    let over = critical.iter().map(|p| p.1).fold(f64::MIN, f64::max);
    println!("critically damped overshoot {over:.2e} px");
    assert!(over < 1e-6, "{over}");
    assert!(critical.iter().any(|p| p.1 < -1.0), "but it lags");
    // Uneven frames (as the page's) follow the same curve: exact between frames.
    let j = Jiggle::new(0.5, 0.1).unwrap();
    let even = run(j, &vec![1.0 / 60.0; 180], |t| ramp(t, v, 1.0));
    let uneven_dts: Vec<f64> = (0..120)
        .map(|k| if k % 2 == 0 { 1.0 / 90.0 } else { 1.0 / 45.0 })
        .collect();
    let uneven = run(j, &uneven_dts, |t| ramp(t, v, 1.0));
    let mut compared = 0;
    for (t, l) in &uneven {
        if let Some((_, e)) = even.iter().find(|(te, _)| (te - t).abs() < 1e-9) {
            assert!((l - e).abs() < 1e-6, "t {t}: {l} vs {e}");
            compared += 1;
        }
    }
    assert!(compared > 50, "{compared}");
}

#[test]
fn a_jiggling_part_on_a_still_model_does_not_move() {
    let j = Jiggle::new(0.1, 0.05).unwrap();
    let lag = run(j, &vec![1.0 / RATE; 120], |_| DVec2::ZERO);
    assert!(lag.iter().all(|p| p.1 == 0.0), "{lag:?}");
    // Nor on one carried at a constant offset: only motion drives it.
    let lag = run(j, &vec![1.0 / RATE; 120], |_| DVec2::new(30.0, -12.0));
    assert!(lag.iter().all(|p| p.1 == 0.0), "{lag:?}");
}

#[test]
fn a_spring_settled_into_a_loop_comes_round_to_where_it_started() {
    // The lightest damping at the lowest frequency: one warm-up loop alone would leave the
    // wobble dying out over some 20 s.
    let j = Jiggle::new(0.0, 0.05).unwrap();
    let rest = rest_of(&body_and_tail(Some(j)));
    let mut springs = Springs::new(&rest, &[None, Some(j)]).unwrap();
    let n = 60;
    let dt = 1.0 / 30.0;
    let drivers: Vec<Vec<DVec2>> = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            vec![DVec2::new(60.0 * a.sin(), 20.0 * (2.0 * a).cos())]
        })
        .collect();
    let (laps, change) = springs.settle_loop(&drivers, dt);
    let start = springs.lags()[0];
    let mut swing: f64 = 0.0;
    for d in &drivers {
        springs.advance(d, dt);
        swing = swing.max(springs.lags()[0].length());
    }
    let seam = (springs.lags()[0] - start).length();
    println!("settled in {laps} laps (last change {change:.1e} px); lag up to {swing:.2} px, seam {seam:.2e} px");
    assert!(swing > 1.0, "{swing}");
    assert!(seam < 1e-5, "{seam}");
}

fn params() -> BakeParams {
    BakeParams {
        reconstruct: ReconstructParams::with_density(DENSITY_PX),
        fps: 30.0,
        // Tight, so the loop's own seam (the solver's) is small beside the springs'.
        tolerance_px: 0.001,
        ..Default::default()
    }
}

fn tail_tip_track(clip: &BakedClip) -> (usize, Vec<DVec3>) {
    let tail = clip
        .model
        .parts
        .iter()
        .position(|p| p.name == "tail")
        .unwrap();
    let v = (0..clip.model.vertex_count())
        .filter(|&v| clip.model.vertex_part[v] == tail as u32)
        .max_by(|&a, &b| {
            clip.model.positions[a]
                .x
                .total_cmp(&clip.model.positions[b].x)
        })
        .unwrap();
    (v, clip.frames.iter().map(|f| f[v]).collect())
}

#[test]
fn the_bake_jiggles_the_tail_keeps_the_depth_order_and_closes_the_loop() {
    let plain = bake_loop(&with_motion(body_and_tail(None)), &params(), &mut |_| true).unwrap();
    let jiggly = with_motion(body_and_tail(Some(Jiggle::new(0.2, 0.15).unwrap())));
    let clip = bake_loop(&jiggly, &params(), &mut |_| true).unwrap();
    assert_eq!(clip.model.seams.len(), 1, "the tail joins the body");
    assert_eq!(clip.frames.len(), plain.frames.len());
    assert!(clip.frames.iter().flatten().all(|p| p.is_finite()));
    let (_, a) = tail_tip_track(&plain);
    let (_, b) = tail_tip_track(&clip);
    let diff = a
        .iter()
        .zip(&b)
        .map(|(p, q)| (p.x - q.x).abs())
        .fold(0.0, f64::max);
    println!("tail tip: largest difference from the plain bake {diff:.2} px; closing gap {:.2e} px (plain {:.2e})", clip.closing_gap_px, plain.closing_gap_px);
    assert!(diff > 5.0, "{diff}");
    // The body is carried as before (its far side barely moves off the plain bake).
    let body = clip
        .model
        .parts
        .iter()
        .position(|p| p.name == "body")
        .unwrap();
    let left = (0..clip.model.vertex_count())
        .filter(|&v| clip.model.vertex_part[v] == body as u32)
        .min_by(|&a, &b| {
            clip.model.positions[a]
                .x
                .total_cmp(&clip.model.positions[b].x)
        })
        .unwrap();
    let body_diff = plain
        .frames
        .iter()
        .zip(&clip.frames)
        .map(|(p, q)| p[left].distance(q[left]))
        .fold(0.0, f64::max);
    assert!(body_diff < 0.05 * diff, "{body_diff}");
    // The loop closes: the springs start the capture in their periodic state, so the clip's
    // seam is the solver's own (the plain bake's, from depth), not widened by the wobble.
    println!("body's far side off the plain bake by {body_diff:.3} px");
    assert!(
        clip.closing_gap_px < plain.closing_gap_px + 0.02,
        "{} px (plain {} px)",
        clip.closing_gap_px,
        plain.closing_gap_px
    );
    // Depth order holds on every jiggled frame (the rows found at its xy).
    let rest = RestModel::new(clip.model.clone(), SolverParams::default());
    let mut search = LayerSearch::new(&rest);
    let mut worst = f64::MIN;
    let mut rows = Vec::new();
    for f in &clip.frames {
        let xy: Vec<DVec2> = f.iter().map(|p| p.truncate()).collect();
        let z: Vec<f64> = f.iter().map(|p| p.z).collect();
        search.rows(&rest, &xy, &z, &LayerOrder::drawn(), &mut rows);
        // Rim rows are the solve's alone (the depth shown may ease a ring past them, and the
        // tail's springs turn it).
        for r in rows.iter().filter(|r| !r.is_rim()) {
            worst = worst.max(r.violation(&z));
        }
    }
    println!("worst layering row on the jiggled frames {worst:.2e} px");
    assert!(worst < 0.05, "{worst}");
}

#[test]
fn jiggle_round_trips_and_files_without_it_stay_as_they_were() {
    let plain = format::to_json(&body_and_tail(None));
    assert!(!plain.contains("jiggle"));
    let s = body_and_tail(Some(Jiggle::new(0.35, 0.4).unwrap()));
    let text = format::to_json(&s);
    assert!(
        text.contains("\"jiggle\":{\"damping\":0.4,\"stiffness\":0.35}")
            || text.contains("\"jiggle\":{\"stiffness\":0.35,\"damping\":0.4}"),
        "{text}"
    );
    let back = format::parse(&text).unwrap();
    assert_eq!(back.parts[1].jiggle, s.parts[1].jiggle);
    assert_eq!(back.parts[0].jiggle, None);
    let p = Project::from_sketch(s);
    let (opened, _) = project::open(&project::save(&p).unwrap()).unwrap();
    assert_eq!(opened.sketch.parts[1].jiggle, back.parts[1].jiggle);
    let link = share_link::encode(&p, ShareOptions::default()).unwrap();
    let (shared, _) = share_link::decode(&link.fragment).unwrap();
    assert_eq!(shared.sketch.parts[1].jiggle, back.parts[1].jiggle);
    assert_eq!(shared.sketch.parts[0].jiggle, None);
    assert_eq!(
        share_link::encode(&shared, ShareOptions::default())
            .unwrap()
            .fragment,
        link.fragment
    );
    // Without jiggle the link is the one made before the field existed.
    let none = share_link::encode(
        &Project::from_sketch(body_and_tail(None)),
        ShareOptions::default(),
    )
    .unwrap();
    let (opened, _) = share_link::decode(&none.fragment).unwrap();
    assert!(opened.sketch.parts.iter().all(|p| p.jiggle.is_none()));
    assert!(none.fragment.len() < link.fragment.len());
}

#[test]
fn a_bad_jiggle_gets_a_message_naming_the_part() {
    let with = |j: &str| {
        let mut v: serde_json::Value =
            serde_json::from_str(&format::to_json(&body_and_tail(None))).unwrap();
        v["parts"][1]["jiggle"] = serde_json::from_str(j).unwrap();
        format::parse(&v.to_string())
    };
    assert!(with("null").unwrap().parts[1].jiggle.is_none());
    assert_eq!(
        with(r#"{"stiffness":1,"damping":0.05}"#).unwrap().parts[1].jiggle,
        Some(Jiggle::new(1.0, 0.05).unwrap())
    );
    for (bad, says) in [
        (r#"{"stiffness":1.5,"damping":0.5}"#, "0 (floppy) to 1"),
        (r#"{"stiffness":-0.1,"damping":0.5}"#, "0 (floppy) to 1"),
        (r#"{"stiffness":0.5,"damping":0}"#, "0.05 (rings long) to 1"),
        (r#"{"stiffness":0.5,"damping":2}"#, "0.05 (rings long) to 1"),
        (r#"{"stiffness":"stiff","damping":0.5}"#, "must be a number"),
        (r#"{"damping":0.5}"#, "needs a \"stiffness\""),
        (r#"{"stiffness":0.5}"#, "needs a \"damping\""),
        (
            r#"{"stiffness":0.5,"damping":0.5,"mass":2}"#,
            "unknown field \"mass\"",
        ),
        (r#"[0.5,0.5]"#, "must be an object"),
    ] {
        match with(bad) {
            Err(e @ FormatError::Jiggle { part: 1, .. }) => {
                let m = e.to_string();
                assert!(
                    m.contains("part 1 (\"tail\")") && m.contains(says),
                    "{bad}: {m}"
                );
            }
            other => panic!("{bad}: {:?}", other.map(|s| s.parts[1].jiggle)),
        }
    }
    // A share link with a hostile jiggle is refused, naming the part.
    let p = Project::from_sketch(body_and_tail(Some(Jiggle::new(0.5, 0.5).unwrap())));
    let mut bytes = share_link::payload(&p, Default::default()).unwrap();
    let good = share_link::project_from_payload(&bytes).unwrap();
    assert!(good.0.sketch.parts[1].jiggle.is_some());
    // Stiffness and damping 500 thousandths: two varints 0xF4 0x03; the damping made 2000.
    let at = bytes
        .windows(4)
        .position(|w| w == [0xF4, 0x03, 0xF4, 0x03])
        .expect("the jiggle's bytes");
    bytes[at + 2..at + 4].copy_from_slice(&[0xD0, 0x0F]);
    let e = share_link::project_from_payload(&bytes)
        .unwrap_err()
        .to_string();
    assert!(e.contains("part 1") && e.contains("jiggle damping"), "{e}");
}

/// The mean position (export units) of the vertices of the GLB's nodes named `part/…` at each
/// keyframe of its animation.
fn glb_part_centroids(bytes: &[u8], part: &str) -> Vec<DVec3> {
    // Without validation, as tests/breathing.rs: gltf 1.4 refuses sparse accessors with no
    // dense buffer view, which the exporter writes (and the validator passes).
    let g = gltf::Gltf::from_slice_without_validation(bytes).expect("a GLB");
    let blob = g.blob.as_deref().expect("a binary chunk");
    let anim = g.animations().next().expect("an animation");
    let r = anim
        .channels()
        .next()
        .expect("a channel")
        .reader(|_| Some(blob));
    let keys = r.read_inputs().expect("key times").count();
    let weights: Vec<f32> = match r.read_outputs().expect("weights") {
        gltf::animation::util::ReadOutputs::MorphTargetWeights(w) => w.into_f32().collect(),
        _ => panic!("not morph weights"),
    };
    let (mut sum, mut count) = (vec![DVec3::ZERO; keys], 0usize);
    for node in g.nodes() {
        let Some(mesh) = node.mesh() else { continue };
        if !node.name().unwrap_or("").starts_with(&format!("{part}/")) {
            continue;
        }
        let matrix =
            glam::DMat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(f64::from)));
        for prim in mesh.primitives() {
            let r = prim.reader(|_| Some(blob));
            let v3 = |p: [f32; 3]| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
            let base: Vec<DVec3> = r.read_positions().expect("positions").map(v3).collect();
            let targets: Vec<Vec<DVec3>> = r
                .read_morph_targets()
                .map(|(p, _, _)| p.expect("position target").map(v3).collect())
                .collect();
            let k = targets.len();
            for (key, s) in sum.iter_mut().enumerate() {
                for (v, b) in base.iter().enumerate() {
                    let mut p = *b;
                    for (t, target) in targets.iter().enumerate() {
                        p += target[v] * weights[key * k + t] as f64;
                    }
                    *s += matrix.transform_point3(p);
                }
            }
            count += base.len();
        }
    }
    sum.iter().map(|s| *s / count.max(1) as f64).collect()
}

#[test]
fn mm_export_writes_a_glb_whose_jiggling_tail_follows_another_path() {
    let dir = std::env::temp_dir().join(format!("mm-jiggle-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let export = |s: &Sketch, name: &str| {
        let path = dir.join(format!("{name}.json"));
        std::fs::write(&path, format::to_json(s)).unwrap();
        let out = dir.join(format!("{name}.glb"));
        let (code, _, stderr) = mm(&[
            "export",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--density",
            "20",
            "--fps",
            "20",
            "--float",
        ]);
        assert_eq!(code, 0, "{stderr}");
        glb_part_centroids(&std::fs::read(&out).unwrap(), "tail")
    };
    let plain = export(&with_motion(body_and_tail(None)), "plain");
    let jiggly = export(
        &with_motion(body_and_tail(Some(Jiggle::new(0.2, 0.15).unwrap()))),
        "jiggly",
    );
    assert_eq!(plain.len(), jiggly.len());
    assert!(jiggly.iter().all(|p| p.is_finite()));
    let travel = plain.iter().map(|p| p.x).fold(f64::MIN, f64::max)
        - plain.iter().map(|p| p.x).fold(f64::MAX, f64::min);
    let apart = plain
        .iter()
        .zip(&jiggly)
        .map(|(a, b)| a.distance(*b))
        .fold(0.0, f64::max);
    println!(
        "GLB tail centroid: travels {travel:.4}, jiggle moves it up to {apart:.4} (export units)"
    );
    assert!(apart > 0.05 * travel, "{apart} vs travel {travel}");
    // The clip still closes: the first and last keyframes are one pose.
    assert!(jiggly[0].distance(jiggly[jiggly.len() - 1]) < 1e-9);
    let _ = std::fs::remove_dir_all(&dir);
}
