//! Out-of-plane posing (paper Fig. 7) in the editor: the project's rotations setting switched
//! by its key, kept with the work (saved, reopened; not an undo step), handed to the workers with
//! every build; and what it does to a pose: with full 3D rotations a leg pulled shorter turns out
//! of the image plane, with planar rotations every part keeps its depth differentials (it only
//! turns about the view axis). The harness plays the page and both workers in one thread, the
//! workers solving with the rotations each build asks for.

mod common;

use common::{assert_clean, QUADRUPED};
use glam::{DMat3, DQuat, DVec2, DVec3};
use monster_mash::editor::{Input, Mode, Modifiers};
use monster_mash::formats::project::{self, Rotations};
use monster_mash::mesh::Model;
use monster_mash::sketch::format;

#[path = "common/harness.rs"]
mod harness;

use harness::Harness;

fn rotations(h: &Harness) -> Rotations {
    h.editor.project().settings.rotations
}

/// The quadruped without pins, in Animate, pinned at the body and three feet.
fn quadruped_pinned() -> Harness {
    let mut h = Harness::empty();
    let mut s = format::parse(QUADRUPED).expect("fixture");
    s.pins.clear();
    h.open("q.json", &format::to_json(&s));
    h.key("3");
    assert_eq!(h.editor.mode(), Mode::Animate);
    h.frames(600.0);
    for p in [
        DVec2::new(500.0, 340.0),
        DVec2::new(400.0, 590.0),
        DVec2::new(360.0, 575.0),
        DVec2::new(560.0, 575.0),
    ] {
        h.tap(p);
    }
    assert_eq!(h.editor.document().pins().len(), 4);
    h
}

/// The posed model now and the settled rest it was posed from.
fn pose(h: &Harness) -> (Model, Model) {
    let (_, rest, solver, _) = h.solver.as_ref().expect("a model");
    (solver.posed_model(), rest.clone())
}

/// The front right leg pulled up toward the body, to 50 % of its drawn length below the hip
/// (canvas px; the pin is placed at the foot first).
const FOOT: DVec2 = DVec2::new(600.0, 590.0);
const PULLED: DVec2 = DVec2::new(600.0, 500.0);

/// How far the leg's foot has moved in depth relative to its hip since rest (px): a leg that
/// only turns about the view axis keeps its depth differentials, one turned out of the image
/// plane does not. Foot and hip: the leg's vertices resting within 15 px of each.
fn leg_depth_change(posed: &Model, rest: &Model) -> f64 {
    let leg = posed
        .parts
        .iter()
        .position(|p| p.name == "frontLegR")
        .expect("the leg") as u32;
    let mean_dz = |near: DVec2| {
        let v: Vec<usize> = (0..rest.vertex_count())
            .filter(|&i| {
                rest.vertex_part[i] == leg && rest.positions[i].truncate().distance(near) < 15.0
            })
            .collect();
        assert!(!v.is_empty(), "no leg vertex near {near}");
        v.iter()
            .map(|&i| posed.positions[i].z - rest.positions[i].z)
            .sum::<f64>()
            / v.len() as f64
    };
    (mean_dz(DVec2::new(600.0, 590.0)) - mean_dz(DVec2::new(600.0, 430.0))).abs()
}

fn pulled_pose(full: bool) -> (Model, Model) {
    let mut h = quadruped_pinned();
    if full {
        h.key("o");
        assert_eq!(rotations(&h), Rotations::Full);
    }
    h.tap(FOOT);
    let (from, to) = (h.screen(FOOT), h.screen(PULLED));
    h.drag_screen(from, to, 10);
    h.solve(60);
    pose(&h)
}

#[test]
fn the_rotations_key_switches_the_setting_rebuilds_with_it_and_keeps_it_with_the_work() {
    let mut h = quadruped_pinned();
    assert_eq!(rotations(&h), Rotations::Planar);
    assert!(!h.editor.toolbar().full_rotations);
    assert_eq!(h.builds.last(), Some(&false));
    let builds = h.builds.len();
    let saves = h.autosaves;
    let undo_depth = h.editor.history().depth();
    h.key("o");
    assert_eq!(rotations(&h), Rotations::Full);
    assert!(h.editor.toolbar().full_rotations);
    // The workers are rebuilt with it, and the pins go on holding the model.
    assert_eq!(h.builds.len(), builds + 1);
    assert_eq!(h.builds.last(), Some(&true));
    assert!(h.editor.model().is_some_and(|m| m.settled));
    assert!(h.autosaves > saves, "the setting is stored with the work");
    // A choice, not an edit: no undo step, and undoing an edit leaves it as it is.
    assert_eq!(h.editor.history().depth(), undo_depth);
    h.input(Input::KeyDown {
        key: "z".into(),
        modifiers: Modifiers {
            ctrl: true,
            ..Modifiers::default()
        },
        repeat: false,
    });
    assert_eq!(h.editor.document().pins().len(), 3, "the last pin undone");
    assert_eq!(rotations(&h), Rotations::Full);
    // Saved in the project file, and a reload builds with it.
    let bytes = h.editor.project_bytes();
    let (p, _) = project::open(&bytes).expect("the project reads back");
    assert_eq!(p.settings.rotations, Rotations::Full);
    let text = String::from_utf8(bytes.clone()).expect("text");
    assert!(text.contains("\"rotations\":\"full\""), "{text}");
    let mut again = Harness::empty();
    let effects = again.editor.restore(&bytes);
    again.run(effects);
    assert_eq!(rotations(&again), Rotations::Full);
    again.key("3");
    assert_eq!(again.builds.last(), Some(&true));
    // And back: the same key, another build, planar again.
    h.key("o");
    assert_eq!(rotations(&h), Rotations::Planar);
    assert_eq!(h.builds.last(), Some(&false));
}

#[test]
fn switching_in_draw_mode_builds_ahead_of_time_with_the_setting() {
    let mut h = quadruped_pinned();
    h.key("1");
    let builds = h.builds.len();
    h.key("o");
    assert_eq!(h.builds.len(), builds + 1, "built again ahead of time");
    assert_eq!(h.builds.last(), Some(&true));
    // Animate opens on that build: no other.
    h.key("3");
    assert_eq!(h.builds.len(), builds + 1);
}

#[test]
fn full_rotations_turn_a_pulled_leg_out_of_the_image_plane_and_planar_ones_never_do() {
    let (planar, rest_p) = pulled_pose(false);
    let (full, rest_f) = pulled_pose(true);
    assert_clean(&planar, "planar pose");
    assert_clean(&full, "full pose");
    let (dp, df) = (
        leg_depth_change(&planar, &rest_p),
        leg_depth_change(&full, &rest_f),
    );
    // Robust statistics of the leg's per-vertex tilts: its largest one is a single vertex next to
    // the seam, and it moved from 24° to 41° (planar) and from 167° to 38° (full) with a change of
    // the triangulation that left every other figure here the same to a degree.
    let quantiles = |mut t: Vec<f64>| {
        t.sort_by(f64::total_cmp);
        let q = |x: f64| t[((t.len() - 1) as f64 * x).round() as usize].to_degrees();
        (q(0.9), q(0.99))
    };
    let ((p90_p, p99_p), (p90_f, p99_f)) = (
        quantiles(tilts(&planar, &rest_p, Some("frontLegR"))),
        quantiles(tilts(&full, &rest_f, Some("frontLegR"))),
    );
    // Planar rotations keep the leg's depth differentials (the foot stays level with the hip
    // in depth, to a fraction of a px); full ones turn it in depth and tilt its surface further
    // out of the image plane (measured: 0.07 vs 0.79 px; tilt p90 3.7° vs 5.9°, p99 10.6° vs
    // 10.8°), without turning its surface over (p99 of 131° on an earlier mesh: frames flipped).
    assert!(dp < 0.5, "planar moved the foot {dp} px in depth");
    assert!(
        df > 5.0 * dp.max(0.1),
        "full rotations: {df} px in depth, planar {dp}"
    );
    assert!(
        p90_f > 1.3 * p90_p,
        "tilt p90: planar {p90_p}°, full {p90_f}°"
    );
    assert!(
        p99_f < 45.0 && p99_p < 45.0,
        "tilt p99: planar {p99_p}°, full {p99_f}° (surface turned over)"
    );
}

/// Per vertex of `part` (all parts if `None`): the tilt (radians) of the rotation that best fits
/// its rest neighbourhood onto its posed one — how far that rotation turns the view axis. A
/// rotation about the view axis has none.
fn tilts(posed: &Model, rest: &Model, part: Option<&str>) -> Vec<f64> {
    let n = rest.vertex_count();
    let mut s = vec![DMat3::ZERO; n];
    for f in &rest.faces {
        for k in 0..3 {
            let (i, j) = (f[k] as usize, f[(k + 1) % 3] as usize);
            let e = rest.positions[i] - rest.positions[j];
            let e2 = posed.positions[i] - posed.positions[j];
            let m = DMat3::from_cols(e * e2.x, e * e2.y, e * e2.z);
            s[i] += m;
            s[j] += m;
        }
    }
    let want = part.map(|name| {
        rest.parts
            .iter()
            .position(|p| p.name == name)
            .expect("part") as u32
    });
    (0..n)
        .filter(|&i| want.is_none_or(|p| rest.vertex_part[i] == p))
        .map(|i| {
            let q = monster_mash::solver::rotations::full(s[i], DQuat::IDENTITY, 40);
            (q * DVec3::Z).angle_between(DVec3::Z)
        })
        .collect()
}

#[test]
fn in_a_turned_view_pins_are_shown_on_the_turned_model_and_a_drag_keeps_the_pin_under_the_pointer()
{
    let mut h = quadruped_pinned();
    h.key("o");
    let front = h.editor.pins_shown();
    // Turn the view 30° about the vertical with the rotate tool (0.5° per px).
    h.key("v");
    let empty = h.screen(DVec2::new(900.0, 720.0));
    h.drag_screen(empty, empty + DVec2::new(60.0, 0.0), 6);
    h.key("v");
    assert!((h.editor.view().yaw - 30f64.to_radians()).abs() < 1e-9);
    assert_eq!(h.editor.document().pins().len(), 4, "turning placed no pin");
    // The body pin is shown where the turned model has its surface point, not in the front view.
    let turned = h.editor.pins_shown();
    assert!(
        turned[0].distance(front[0]) > 2.0,
        "{:?} vs {:?}",
        turned[0],
        front[0]
    );
    // A press on the head as the turned view shows it places a pin on the head, shown there.
    let press = DVec2::new(330.0, 270.0);
    h.tap(press);
    let pins = h.editor.document().pins();
    assert_eq!(pins.len(), 5);
    assert_eq!(pins[4].part.as_deref(), Some("head"));
    let shown = h.editor.pins_shown()[4];
    assert!(
        shown.distance(press) < 1.0,
        "the new pin is shown at {shown}"
    );
    // Dragged 60 view px left: the target moves along the pin's depth plane, by 60 / cos 30°
    // in x, so the pin stays under the pointer.
    let to0 = h.editor.document().pins()[4].to.expect("a target");
    let view = h.editor.view().clone();
    let from = view.screen_from_canvas(shown);
    let to = view.screen_from_canvas(shown + DVec2::new(-60.0, 0.0));
    h.down_screen(from);
    h.move_screen(to);
    let moved = h.editor.document().pins()[4].to.expect("a target") - to0;
    assert!(
        (moved.x + 60.0 / 30f64.to_radians().cos()).abs() < 1e-6,
        "moved {moved}"
    );
    assert!(moved.y.abs() < 1e-6);
    let under = h.editor.pins_shown()[4];
    assert!(
        under.distance(shown + DVec2::new(-60.0, 0.0)) < 1e-6,
        "{under}"
    );
    h.up(7);
    h.solve(40);
    let (posed, _) = pose(&h);
    assert!(posed.positions.iter().all(|p| p.is_finite()));
    // In the front view again, pins are where their targets are.
    h.key("0");
    let pins = h.editor.document().pins();
    for (p, s) in pins.iter().zip(h.editor.pins_shown()) {
        assert_eq!(p.to, Some(s));
    }
}
