//! Key poses and motion parenting (issue 13, items 3 and 7): the curve through keys hits each key
//! at its time and is C¹ round the loop; a parented pin's motion is added to its parent's; the
//! file, the share link and the bake all carry and honour both; bad input is refused by name.

mod common;

use common::mm_export_glb;
use glam::{DVec2, DVec3};
use monster_mash::animation::keys::{self, Key};
use monster_mash::animation::played::{self, validate_parents};
use monster_mash::animation::{Played, Track};
use monster_mash::bake::{bake_loop, BakeParams, BakedClip};
use monster_mash::formats::project::Project;
use monster_mash::formats::share_link::{self, ShareOptions};
use monster_mash::reconstruct::ReconstructParams;
use monster_mash::sketch::{format, PinSpec, Sketch};
use std::f64::consts::TAU;

const WALK: &str = include_str!("fixtures/quadruped-walk.json");

fn key(t: f64, x: f64, y: f64) -> Key {
    Key::new(t, DVec2::new(x, y))
}

/// Three keys on a 2 s loop, unevenly spaced.
fn three() -> Vec<Key> {
    keys::normalized(&[
        key(0.0, 0.0, 0.0),
        key(0.5, 40.0, 0.0),
        key(1.25, 10.0, -30.0),
    ])
}

fn velocity(k: &[Key], cycle_s: f64, t: f64, h: f64) -> DVec2 {
    (keys::at(k, cycle_s, t + h).unwrap() - keys::at(k, cycle_s, t - h).unwrap()) / (2.0 * h)
}

#[test]
fn keys_are_hit_exactly_at_their_times() {
    let k = three();
    let cycle = keys::loop_s(&k);
    assert_eq!(
        cycle, 2.0,
        "the last key at 1.25 s plus half a second, in whole seconds"
    );
    for kk in &k {
        let p = keys::at(&k, cycle, kk.t).unwrap();
        assert!(
            p.distance(kk.at()) < 1e-9,
            "at {} s: {p} vs {:?}",
            kk.t,
            kk.to
        );
        // And a loop later (the clock runs over several cycles).
        let p = keys::at(&k, cycle, kk.t + 3.0 * cycle).unwrap();
        assert!(p.distance(kk.at()) < 1e-9);
    }
    // Between keys it moves (not a step function).
    let mid = keys::at(&k, cycle, 0.25).unwrap();
    assert!(mid.x > 5.0 && mid.x < 40.0, "{mid}");
}

#[test]
fn the_keyed_loop_is_c1_across_its_seam_and_at_every_key() {
    let k = three();
    let cycle = 2.0;
    let h = 1e-5;
    // Value and velocity just before the seam equal those just after it.
    let before = keys::at(&k, cycle, cycle - 1e-9).unwrap();
    let after = keys::at(&k, cycle, 0.0).unwrap();
    assert!(before.distance(after) < 1e-6, "{before} vs {after}");
    let v_before = (keys::at(&k, cycle, cycle - h).unwrap()
        - keys::at(&k, cycle, cycle - 2.0 * h).unwrap())
        / h;
    let v_after = (keys::at(&k, cycle, h).unwrap() - keys::at(&k, cycle, 0.0).unwrap()) / h;
    assert!(
        v_before.distance(v_after) < 0.05 * v_after.length().max(1.0),
        "velocity jumps at the seam: {v_before} vs {v_after}"
    );
    // At an interior key too (one-sided velocities agree).
    for kk in &k[1..] {
        let l = (keys::at(&k, cycle, kk.t).unwrap() - keys::at(&k, cycle, kk.t - h).unwrap()) / h;
        let r = (keys::at(&k, cycle, kk.t + h).unwrap() - keys::at(&k, cycle, kk.t).unwrap()) / h;
        assert!(
            l.distance(r) < 0.05 * r.length().max(1.0),
            "at {}: {l} vs {r}",
            kk.t
        );
    }
    // The velocity at the first key is the neighbours' difference over their time apart
    // (Catmull-Rom in time), taken round the loop.
    let want = (k[1].at() - k[2].at()) / (k[1].t - (k[2].t - cycle));
    let got = velocity(&k, cycle, 0.0, h);
    assert!(got.distance(want) < 1e-2, "{got} vs {want}");
}

#[test]
fn two_keys_ease_in_and_out_and_keys_snap_to_the_sample_grid() {
    let k = keys::normalized(&[key(1.0, 10.0, 0.0), key(0.0, 0.0, 0.0)]);
    assert_eq!(k[0].t, 0.0, "sorted by time");
    assert!(
        velocity(&k, 2.0, 0.0, 1e-5).length() < 1e-6,
        "at rest at a key"
    );
    assert!(velocity(&k, 2.0, 1.0, 1e-5).length() < 1e-6);
    assert!(
        (keys::at(&k, 2.0, 0.5).unwrap().x - 5.0).abs() < 1e-9,
        "halfway"
    );
    // Times snap to 1/60 s; two keys at one time keep the last given.
    let k = keys::normalized(&[key(0.504, 1.0, 0.0), key(0.5, 2.0, 0.0)]);
    assert_eq!(k.len(), 1);
    assert_eq!(k[0].t, 0.5);
    assert_eq!(k[0].to, [2.0, 0.0]);
}

#[test]
fn a_recorded_motion_becomes_keys_that_follow_it_and_back() {
    // A 2 s circle of radius 30 px, 120 samples.
    let circle: Vec<DVec2> = (0..120)
        .map(|i| DVec2::from_angle(i as f64 / 120.0 * TAU) * 30.0 + DVec2::new(500.0, 400.0))
        .collect();
    let k = keys::from_samples(&circle, 1.5);
    assert!(
        k.len() >= 4 && k.len() <= 16,
        "{} keys for a circle",
        k.len()
    );
    for (i, p) in circle.iter().enumerate() {
        let q = keys::at(&k, 2.0, i as f64 / 60.0).unwrap();
        assert!(
            q.distance(*p) <= 1.5 + 1e-9,
            "sample {i} is {} px off",
            q.distance(*p)
        );
    }
    let back = keys::to_samples(&k, 2.0);
    assert_eq!(back.len(), 120);
    for kk in &k {
        let i = (kk.t * 60.0).round() as usize;
        assert!(
            back[i].distance(kk.at()) < 1e-9,
            "a key is a sample of the motion made from it"
        );
    }
}

fn pin(at: DVec2) -> PinSpec {
    PinSpec {
        to: Some(at),
        ..PinSpec::at(at)
    }
}

#[test]
fn a_parented_pin_adds_its_parents_motion_since_the_loop_started() {
    // Pin 0 flies a 1 s circle; pin 1 (a wing) flaps up and down by keys, riding on pin 0;
    // pin 2 rides on pin 1 with no motion of its own.
    let flight = Track::new(
        (0..60)
            .map(|i| DVec2::new(100.0, 100.0) + DVec2::from_angle(i as f64 / 60.0 * TAU) * 50.0)
            .collect(),
        0,
    );
    let mut pins = vec![
        pin(DVec2::new(150.0, 100.0)),
        pin(DVec2::new(150.0, 60.0)),
        pin(DVec2::new(150.0, 40.0)),
    ];
    pins[0].motion = Some(flight.clone());
    pins[1].keys = keys::normalized(&[key(0.0, 150.0, 60.0), key(0.5, 150.0, 40.0)]);
    pins[1].parent = Some(0);
    pins[2].parent = Some(1);
    validate_parents(&pins).unwrap();
    let tracks: Vec<Option<Track>> = pins.iter().map(|p| p.motion.clone()).collect();
    let play = Played {
        pins: &pins,
        tracks: &tracks,
        cycle_s: 1.0,
        recording: &[],
    };
    for k in 0..12 {
        let c = k as f64 / 12.0;
        let carry0 = flight.at_cycles(c) - flight.at_cycles(0.0);
        let wing_own = keys::at(&pins[1].keys, 1.0, c).unwrap();
        let wing = play.at(1, c).unwrap();
        assert!(wing.distance(wing_own + carry0) < 1e-9, "cycle {c}: {wing}");
        let carry1 = wing_own - keys::at(&pins[1].keys, 1.0, 0.0).unwrap();
        let tip = play.at(2, c).unwrap();
        assert!(
            tip.distance(DVec2::new(150.0, 40.0) + carry0 + carry1) < 1e-9,
            "cycle {c}: the tip rides on the wing riding on the body: {tip}"
        );
    }
    // Without the body's motion the wing only flaps, and a pin with nothing above it that moves
    // does not move.
    let still = vec![None, None, None];
    let play = Played {
        tracks: &still,
        ..play
    };
    assert!(play.at(0, 0.3).is_none());
    assert_eq!(play.at(1, 0.5).unwrap(), DVec2::new(150.0, 40.0));
}

#[test]
fn parents_that_loop_or_are_missing_are_refused_with_the_pins_named() {
    let mut pins = vec![pin(DVec2::ZERO), pin(DVec2::ONE), pin(DVec2::X)];
    pins[0].parent = Some(2);
    pins[2].parent = Some(1);
    pins[1].parent = Some(0);
    let e = validate_parents(&pins).unwrap_err().to_string();
    assert!(e.contains("0 → 2 → 1 → 0"), "{e}");
    pins[1].parent = Some(7);
    let e = validate_parents(&pins).unwrap_err().to_string();
    assert!(e.contains("pin 1's parent is pin 7"), "{e}");
    // In a file.
    let mut s: serde_json::Value = serde_json::from_str(WALK).unwrap();
    s["pins"][0]["parent"] = 0.into();
    let e = format::parse(&s.to_string()).unwrap_err().to_string();
    assert!(e.contains("parents") && e.contains("0 → 0"), "{e}");
    let mut s: serde_json::Value = serde_json::from_str(WALK).unwrap();
    s["pins"][0]["keys"] = serde_json::json!([{"t": -1.0, "to": [0, 0]}]);
    let e = format::parse(&s.to_string()).unwrap_err().to_string();
    assert!(e.contains("key 0 is at -1 s"), "{e}");
    let mut s: serde_json::Value = serde_json::from_str(WALK).unwrap();
    s["pins"][0]["keys"] =
        serde_json::json!([{"t": 0.5, "to": [1e308, 0]}, {"t": 1.0, "to": [1e9, 0]}]);
    assert!(
        format::parse(&s.to_string()).is_err(),
        "far keys are refused"
    );
}

/// The index of the pin called `name`.
fn pin_named(s: &Sketch, name: &str) -> usize {
    s.pins
        .iter()
        .position(|p| p.name.as_deref() == Some(name))
        .unwrap()
}

/// The walk fixture with the head's circle replaced by keys (0 s, 0.5 s, 1 s: a 2 s loop) and a
/// body pin riding on the head.
fn keyed_walk() -> Sketch {
    let mut s = format::parse(WALK).unwrap();
    let head = pin_named(&s, "head");
    let body = pin_named(&s, "body");
    let h = s.pins[head].at;
    s.pins[head].motion = None;
    s.pins[head].keys = keys::normalized(&[
        Key::new(0.0, h),
        Key::new(0.5, h + DVec2::new(12.0, 0.0)),
        Key::new(1.0, h + DVec2::new(0.0, -12.0)),
    ]);
    s.pins[body].parent = Some(head);
    s
}

#[test]
fn keys_and_parents_survive_the_file_and_the_share_link() {
    let s = keyed_walk();
    let back = format::parse(&format::to_json(&s)).unwrap();
    assert_eq!(back.pins, s.pins);
    let project = Project::from_sketch(s.clone());
    let link = share_link::encode(&project, ShareOptions::default()).unwrap();
    let (opened, _) = share_link::decode(&link.fragment).unwrap();
    for (a, b) in opened.sketch.pins.iter().zip(&s.pins) {
        assert_eq!(a.parent, b.parent);
        assert_eq!(a.keys.len(), b.keys.len());
        for (x, y) in a.keys.iter().zip(&b.keys) {
            assert_eq!(x.t, y.t, "key times are exact (60 Hz samples)");
            assert!(
                x.at().distance(y.at()) <= 1.0 / 16.0,
                "positions within 1/16 px"
            );
        }
    }
    assert_eq!(
        played::keyed_loop_s(&opened.sketch.pins, opened.sketch.loop_s),
        Some(2.0)
    );
    // A loop set for the keys travels too, to the sample.
    let mut with_loop = s.clone();
    with_loop.loop_s = Some(1.5);
    let link = share_link::encode(
        &Project::from_sketch(with_loop.clone()),
        ShareOptions::default(),
    )
    .unwrap();
    let (opened, _) = share_link::decode(&link.fragment).unwrap();
    assert_eq!(opened.sketch.loop_s, Some(1.5));
    assert_eq!(
        format::parse(&format::to_json(&with_loop)).unwrap().loop_s,
        Some(1.5)
    );
    let mut bad: serde_json::Value = serde_json::from_str(&format::to_json(&with_loop)).unwrap();
    bad["loop"] = (-2.0).into();
    let e = format::parse(&bad.to_string()).unwrap_err().to_string();
    assert!(e.contains("\"loop\" is -2 s"), "{e}");
}

fn bake_keyed() -> BakedClip {
    let params = BakeParams {
        reconstruct: ReconstructParams::with_density(30.0),
        fps: 30.0,
        ..Default::default()
    };
    bake_loop(&keyed_walk(), &params, &mut |_| true).expect("bakes")
}

fn surface_point(c: &BakedClip, frame: usize, pin: usize) -> DVec3 {
    let p = c.pins.iter().find(|p| p.index == pin).unwrap();
    let face = c.model.faces[p.binding.face as usize];
    (0..3)
        .map(|i| c.frames[frame][face[i] as usize] * p.binding.weights[i])
        .sum()
}

#[test]
fn the_bake_plays_keys_at_their_times_and_carries_the_riding_pin() {
    let s = keyed_walk();
    let c = bake_keyed();
    assert_eq!(c.cycle_s, 2.0, "keys alone set a 2 s loop");
    assert_eq!(c.frame_count(), 60);
    assert_eq!(c.stats.unconverged_frames, 0, "{:?}", c.stats);
    let head = pin_named(&s, "head");
    let body = pin_named(&s, "body");
    for k in &s.pins[head].keys {
        let frame = (k.t * 30.0).round() as usize;
        assert!((c.times_s[frame] - k.t).abs() < 1e-9);
        let miss = surface_point(&c, frame, head).truncate().distance(k.at());
        assert!(
            miss < 1.0,
            "the head is {miss} px from its key at {} s",
            k.t
        );
        // The body rides on the head: moved by the head's displacement since the start.
        let carry = k.at() - s.pins[head].keys[0].at();
        let want = s.pins[body].to.unwrap() + carry;
        let miss = surface_point(&c, frame, body).truncate().distance(want);
        assert!(
            miss < 1.0,
            "the body is {miss} px from where the head carries it at {} s",
            k.t
        );
    }
}

#[test]
fn mm_export_exports_a_keyed_project() {
    let (_, stats) = mm_export_glb("keyed", &format::to_json(&keyed_walk()));
    assert_eq!(stats["frames"], 30, "a 2 s loop at 15 fps: {stats}");
    assert_eq!(stats["warnings"], serde_json::Value::Array(vec![]));
}
