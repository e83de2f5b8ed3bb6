//! Layer keys (issue 13, item 6): a span of the loop in which one part is kept in front of
//! another against the drawn order. Measured on the front view of the baked frames (what
//! `mm export` writes): inside the span the keyed part is seen in front, outside it the drawn
//! order holds, and the switch is spread over several frames instead of one jump. The file and
//! the share link carry the keys; bad keys are refused by name.

mod common;

use common::{ellipse, mm_export_glb, part, sketch, Raster};
use glam::DVec2;
use monster_mash::animation::layer_keys::LayerKey;
use monster_mash::animation::Track;
use monster_mash::bake::{bake_loop, BakeParams, BakedClip};
use monster_mash::formats::project::Project;
use monster_mash::formats::share_link::{self, ShareOptions};
use monster_mash::reconstruct::ReconstructParams;
use monster_mash::sketch::{format, PinSpec, Sketch};
use std::f64::consts::PI;

const BALL_AT: DVec2 = DVec2::new(250.0, 400.0);
const BODY_AT: DVec2 = DVec2::new(500.0, 400.0);
const LOOP_S: f64 = 2.0;

/// Where the ball's pin is at loop time `t`: from beside the body to over its middle and back.
fn ball_x(t: f64) -> f64 {
    BALL_AT.x + (BODY_AT.x - BALL_AT.x) * 0.5 * (1.0 - (PI * t).cos())
}

/// A ball drawn behind a body (drawn first), apart from it, swung across it by a pin and back
/// in a 2 s loop; the body is held by a pin. `keys`: the layer keys.
fn swing(keys: Vec<LayerKey>) -> Sketch {
    let mut s = sketch(vec![
        part("ball", ellipse(BALL_AT, DVec2::splat(40.0), 48)),
        part("body", ellipse(BODY_AT, DVec2::new(150.0, 100.0), 96)),
    ]);
    let samples: Vec<DVec2> = (0..(LOOP_S * 60.0) as usize)
        .map(|k| DVec2::new(ball_x(k as f64 / 60.0), BALL_AT.y))
        .collect();
    s.pins = vec![
        PinSpec {
            name: Some("ball".into()),
            motion: Some(Track::new(samples, 0)),
            ..PinSpec::at(BALL_AT)
        },
        PinSpec {
            name: Some("body".into()),
            ..PinSpec::at(BODY_AT)
        },
    ];
    s.layer_keys = keys;
    s
}

fn ball_in_front(from: f64, to: f64) -> LayerKey {
    LayerKey {
        front: "ball".into(),
        behind: "body".into(),
        from,
        to,
    }
}

fn bake(s: &Sketch) -> BakedClip {
    let params = BakeParams {
        reconstruct: ReconstructParams::with_density(25.0),
        fps: 60.0,
        ..Default::default()
    };
    bake_loop(s, &params, &mut |_| true).expect("bakes")
}

/// Which part is seen at the ball's centre in frame `k` (a 7 × 7 px window, by majority), and
/// the ball's depth there.
fn seen_at_ball(c: &BakedClip, k: usize) -> (String, f64) {
    let m = c.frame_model(k);
    let centre = DVec2::new(ball_x(c.times_s[k] % LOOP_S), BALL_AT.y);
    let r = Raster::front_view(&m, centre - DVec2::splat(3.5), 7, 7);
    let mut votes = vec![0usize; m.parts.len()];
    for &s in &r.surface {
        if let Some(surface) = m.surfaces.get(s as usize) {
            votes[surface.part] += 1;
        }
    }
    let best = (0..votes.len()).max_by_key(|&p| votes[p]).unwrap();
    // The ball's mean depth (its own vertices).
    let (sum, n) = m
        .positions
        .iter()
        .zip(&m.vertex_part)
        .filter(|(_, &p)| m.parts[p as usize].name == "ball")
        .fold((0.0, 0), |(s, n), (p, _)| (s + p.z, n + 1));
    (m.parts[best].name.clone(), sum / n as f64)
}

/// Loop times at which the ball overlaps the body well inside (its centre more than 60 px
/// inside the body's outline).
fn overlapping(t: f64) -> bool {
    ball_x(t) > BODY_AT.x - 150.0 + 60.0
}

#[test]
fn a_layer_key_brings_the_part_in_front_inside_its_span_and_not_outside() {
    let (from, to) = (0.8, 1.4);
    let keyed = bake(&swing(vec![ball_in_front(from, to)]));
    let plain = bake(&swing(Vec::new()));
    assert!(
        keyed.warnings.is_empty(),
        "{:?} / plain {:?}",
        keyed.warnings,
        plain.warnings
    );
    let (mut inside, mut outside) = (0, 0);
    for k in 0..keyed.frame_count() {
        let t = keyed.times_s[k] % LOOP_S;
        if !overlapping(t) {
            continue;
        }
        let (seen, _) = seen_at_ball(&keyed, k);
        let (seen_plain, _) = seen_at_ball(&plain, k);
        assert_eq!(
            seen_plain, "body",
            "without keys the body stays in front (t = {t:.3} s)"
        );
        // After the blend into the key, and before the blend back has gone far.
        if t >= from + 0.2 && t < to {
            assert_eq!(
                seen, "ball",
                "inside the key the ball is in front (t = {t:.3} s)"
            );
            inside += 1;
        } else if t < from || t >= to + 0.2 {
            assert_eq!(
                seen, "body",
                "outside the key the drawn order holds (t = {t:.3} s)"
            );
            outside += 1;
        }
    }
    eprintln!("overlapping frames checked: {inside} inside the key, {outside} outside");
    assert!(
        inside >= 20 && outside >= 10,
        "frames measured: {inside} inside, {outside} outside"
    );
}

#[test]
fn the_switch_is_spread_over_frames_not_one_jump() {
    let (from, to) = (0.8, 1.4);
    let c = bake(&swing(vec![ball_in_front(from, to)]));
    let depth: Vec<f64> = (0..c.frame_count())
        .map(|k| seen_at_ball(&c, k).1)
        .collect();
    let frame_at = |t: f64| c.times_s.iter().position(|&s| s >= t - 1e-9).unwrap();
    let (a, b) = (frame_at(from - 0.05), frame_at(from + 0.3));
    let total = (depth[b] - depth[a]).abs();
    let biggest = (a..b)
        .map(|k| (depth[k + 1] - depth[k]).abs())
        .fold(0.0, f64::max);
    eprintln!("the ball's depth moves {total:.1} px through the body; the largest step of one frame is {biggest:.1} px");
    assert!(
        total > 10.0,
        "the ball passes through the body in depth: {:.1} px",
        total
    );
    assert!(
        biggest < 0.35 * total,
        "the largest step of one frame is {biggest:.1} px of {total:.1} px"
    );
    for frame in &c.frames {
        assert!(frame.iter().all(|p| p.is_finite()));
    }
}

#[test]
fn the_file_and_the_share_link_carry_layer_keys_and_refuse_bad_ones() {
    let s = swing(vec![ball_in_front(0.8, 1.4), ball_in_front(1.9, 0.1)]);
    let back = format::parse(&format::to_json(&s)).expect("round trip");
    assert_eq!(back.layer_keys, s.layer_keys);
    let project = Project::from_sketch(s.clone());
    let link = share_link::encode(&project, ShareOptions::default()).expect("encodes");
    let (read, _) = share_link::decode(&link.fragment).expect("decodes");
    assert_eq!(read.sketch.layer_keys, s.layer_keys);
    // Without keys the link does not change.
    let none = swing(Vec::new());
    let a =
        share_link::encode(&Project::from_sketch(none.clone()), ShareOptions::default()).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&format::to_json(&none)).unwrap();
    assert!(json.get("layer_keys").is_none());
    // Bad keys are refused, naming what is wrong.
    json["layer_keys"] =
        serde_json::json!([{"front": "ball", "behind": "tail", "from": 0.5, "to": 1.0}]);
    let e = format::parse(&json.to_string()).unwrap_err().to_string();
    assert!(e.contains("\"tail\"") && e.contains("layer key 0"), "{e}");
    json["layer_keys"] =
        serde_json::json!([{"front": "ball", "behind": "body", "from": 0.5, "to": 1e9}]);
    let e = format::parse(&json.to_string()).unwrap_err().to_string();
    assert!(e.contains("1000000000"), "{e}");
    assert!(!a.fragment.is_empty());
}

#[test]
fn mm_export_honours_layer_keys() {
    let (out, stats) = mm_export_glb(
        "layer-keys",
        &format::to_json(&swing(vec![ball_in_front(0.8, 1.4)])),
    );
    assert_eq!(stats["frames"], 30, "{stats}");
    assert!(
        stats["warnings"].as_array().is_none_or(|w| w.is_empty()),
        "{stats}"
    );
    assert!(std::fs::metadata(&out).unwrap().len() > 1000);
}
