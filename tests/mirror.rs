//! The mirrored duplicate (`Shift+D`), driven as a user does: select, press the key, look at
//! the copy's points, build both into models, undo.

mod common;

use common::{assert_clean, model};
use glam::DVec2;
use monster_mash::editor::keys::shortcuts;
use monster_mash::editor::{Command, Editor, Effect, Input, Mode, Modifiers, Start};
use monster_mash::mesh::topology::signed_volume;
use monster_mash::sketch::{format, PartStroke, Sketch};
use std::f64::consts::TAU;

/// A lopsided blob (a bulge on its upper right), drawn anticlockwise on screen, with pen
/// pressures rising along it: nothing about it is symmetric, so a wrong flip shows.
fn blob() -> PartStroke {
    let n = 72;
    let points: Vec<DVec2> = (0..n)
        .map(|i| {
            let a = i as f64 / n as f64 * TAU;
            let r = 80.0 + 30.0 * (a - 0.8).cos().max(0.0).powi(3);
            DVec2::new(300.0 + 1.3 * r * a.cos(), 380.0 - r * a.sin())
        })
        .map(|p| (p * 10.0).round() / 10.0)
        .collect();
    let pressures = (0..n).map(|i| 0.2 + 0.7 * i as f64 / n as f64).collect();
    PartStroke {
        pressures: Some(pressures),
        ..PartStroke::new("blob", points)
    }
}

fn editor_with(parts: Vec<PartStroke>) -> Editor {
    let mut e = Editor::new(Start::Empty);
    let s = Sketch {
        canvas: DVec2::new(1000.0, 800.0),
        parts,
        pins: Vec::new(),
        loop_s: None,
        layer_keys: Vec::new(),
    };
    e.handle(
        Input::Open {
            name: "blob.json".into(),
            bytes: format::to_json(&s).into_bytes(),
        },
        0.0,
    );
    e
}

fn shift_d(e: &mut Editor) -> Vec<Effect> {
    e.handle(
        Input::KeyDown {
            key: "D".into(),
            modifiers: Modifiers {
                shift: true,
                ..Default::default()
            },
            repeat: false,
        },
        10.0,
    )
}

fn signed_area(pts: &[DVec2]) -> f64 {
    (0..pts.len())
        .map(|i| pts[i].perp_dot(pts[(i + 1) % pts.len()]))
        .sum::<f64>()
        / 2.0
}

fn volume(p: &PartStroke) -> f64 {
    let s = Sketch {
        canvas: DVec2::new(1000.0, 800.0),
        parts: vec![p.clone()],
        pins: Vec::new(),
        loop_s: None,
        layer_keys: Vec::new(),
    };
    let r = model(&s);
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    assert_clean(&r.model, &p.name);
    signed_volume(&r.model.positions, &r.model.faces)
}

#[test]
fn shift_d_adds_the_mirror_image_beside_the_selection_and_undo_takes_it_back() {
    let original = blob();
    let mut e = editor_with(vec![original.clone()]);
    assert_eq!(e.mode(), Mode::Draw);
    e.handle(Input::Command(Command::SelectAll), 5.0);
    let effects = shift_d(&mut e);
    assert!(
        effects.iter().any(|x| matches!(x, Effect::Autosave { .. })),
        "an edit is stored"
    );
    let parts = e.document().parts().to_vec();
    assert_eq!(parts.len(), 2, "one mirrored copy");
    let copy = &parts[1];
    assert_eq!(parts[0], original, "the original is untouched");
    assert_ne!(copy.name, original.name);
    assert_eq!(e.selected_parts(), [1], "the copy is selected");

    // The copy's points are the original's mirror image (x → 2·cx − x, then moved beside by
    // the width and the gap), in reverse order.
    let (lo, hi) = original
        .points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.x), b.max(p.x))
        });
    let cx = 0.5 * (lo + hi);
    let shift = hi - lo + monster_mash::editor::mirror::MIRROR_GAP_PX;
    let n = original.points.len();
    assert_eq!(copy.points.len(), n);
    for (i, q) in copy.points.iter().enumerate() {
        let p = original.points[n - 1 - i];
        let want = DVec2::new(2.0 * cx - p.x + shift, p.y);
        assert!(q.distance(want) < 1e-9, "point {i}: {q} is not {want}");
    }
    let copy_lo = copy
        .points
        .iter()
        .map(|p| p.x)
        .fold(f64::INFINITY, f64::min);
    assert!(
        copy_lo > hi,
        "beside the original, not on it: {copy_lo} ≤ {hi}"
    );
    // Pressures go with their points.
    let (pa, pb) = (
        original.pressures.as_ref().unwrap(),
        copy.pressures.as_ref().unwrap(),
    );
    for i in 0..n {
        assert_eq!(pb[i], pa[n - 1 - i]);
    }
    // Reversing keeps the winding: the same sign of area as drawn.
    let (a0, a1) = (signed_area(&original.points), signed_area(&copy.points));
    assert!(a0 * a1 > 0.0, "winding flipped: {a0} vs {a1}");
    assert!((a0 - a1).abs() < 1e-6 * a0.abs());

    // Both build into closed, outward-wound models of the same volume.
    let (v0, v1) = (volume(&original), volume(copy));
    assert!(v0 > 0.0 && v1 > 0.0);
    assert!(
        (v0 - v1).abs() < 0.001 * v0,
        "mirror volume {v1} vs original {v0}"
    );

    // One undo step: back to the original alone; redo brings the copy again.
    e.handle(
        Input::KeyDown {
            key: "z".into(),
            modifiers: Modifiers {
                ctrl: true,
                ..Default::default()
            },
            repeat: false,
        },
        20.0,
    );
    assert_eq!(e.document().parts(), std::slice::from_ref(&original));
    e.handle(Input::Command(Command::Redo), 30.0);
    assert_eq!(e.document().parts().len(), 2);
    assert_eq!(&e.document().parts()[1], copy);
}

#[test]
fn the_mirror_of_a_selection_near_the_right_edge_goes_to_its_left() {
    let mut p = blob();
    for q in &mut p.points {
        q.x += 550.0; // 640..910 on a 1000 px drawing area
    }
    let mut e = editor_with(vec![p.clone()]);
    e.handle(Input::Command(Command::SelectAll), 5.0);
    e.handle(Input::Command(Command::MirrorDuplicate), 10.0);
    let copy = &e.document().parts()[1];
    let lo = p.points.iter().map(|q| q.x).fold(f64::INFINITY, f64::min);
    let copy_hi = copy
        .points
        .iter()
        .map(|q| q.x)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(copy_hi < lo, "{copy_hi} not left of {lo}");
    assert!(copy.points.iter().all(|q| q.x >= 0.0));
}

#[test]
fn mirroring_several_parts_flips_them_about_their_common_axis_and_keeps_their_depth_order() {
    let a = blob();
    let mut b = PartStroke::new(
        "arm",
        (0..40)
            .map(|i| {
                let t = i as f64 / 40.0 * TAU;
                DVec2::new(420.0 + 50.0 * t.cos(), 300.0 + 20.0 * t.sin())
            })
            .collect(),
    );
    b.inflation = 0.5;
    let mut e = editor_with(vec![a.clone(), b.clone()]);
    e.handle(Input::Command(Command::SelectAll), 5.0);
    shift_d(&mut e);
    let parts = e.document().parts();
    assert_eq!(parts.len(), 4);
    // The copies come in front, in the same order; the arm's copy keeps its thickness.
    assert!(parts[2].name.starts_with("blob"));
    assert!(parts[3].name.starts_with("arm"));
    assert_eq!(parts[3].inflation, 0.5);
    // One axis for both: the arm was right of the blob's centre, its copy is left of the
    // blob's copy's centre.
    let mean_x = |p: &PartStroke| p.points.iter().map(|q| q.x).sum::<f64>() / p.points.len() as f64;
    assert!(mean_x(&b) > mean_x(&a));
    assert!(mean_x(&parts[3]) < mean_x(&parts[2]));
    assert!(
        ((mean_x(&b) - mean_x(&a)) - (mean_x(&parts[2]) - mean_x(&parts[3]))).abs() < 1e-6,
        "mirrored offsets"
    );
}

#[test]
fn plain_d_still_duplicates_unflipped_and_the_sheet_lists_shift_d() {
    let original = blob();
    let mut e = editor_with(vec![original.clone()]);
    e.handle(Input::Command(Command::SelectAll), 5.0);
    e.handle(
        Input::KeyDown {
            key: "d".into(),
            modifiers: Modifiers::default(),
            repeat: false,
        },
        10.0,
    );
    assert_eq!(e.document().parts().len(), 2);
    assert_eq!(e.document().parts()[0].points, original.points);
    let sheet = shortcuts();
    assert!(sheet
        .iter()
        .any(|s| s.keys.contains(&"Shift+D") && s.command == Command::MirrorDuplicate));
    assert_eq!(
        Command::from_name("mirrorDuplicate"),
        Some(Command::MirrorDuplicate)
    );
}

#[test]
fn mirror_with_nothing_selected_changes_nothing_and_says_why() {
    let mut e = editor_with(vec![blob()]);
    let depth = e.history().depth();
    let effects = shift_d(&mut e);
    assert_eq!(e.document().parts().len(), 1);
    assert_eq!(e.history().depth(), depth);
    assert!(effects.iter().any(|x| matches!(
        x,
        Effect::Message { text, .. } if text.contains("Select")
    )));
}
