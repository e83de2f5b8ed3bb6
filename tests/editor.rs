//! The editor driven as a user drives it, natively: strokes, taps, double-taps, pin drags,
//! takes, keys and undo go in as pointer and key events; the harness plays the page and the two
//! workers (it builds, settles, binds the pins the editor sends and solves), and the tests assert
//! on the document, the selection, the messages and the solved positions.

mod common;

use common::{ellipse, limb, Rng, QUADRUPED, QUADRUPED_WALK};
use glam::DVec2;
use monster_mash::editor::input::PointerSample;
use monster_mash::editor::{
    Button, Command, Editor, Effect, Input, Mode, Modifiers, PointerDown, PointerKind, Start, Tone,
};
use monster_mash::sketch::format;

#[path = "common/harness.rs"]
mod harness;

use harness::Harness;

fn circle(c: (f64, f64), r: f64) -> Vec<DVec2> {
    ellipse(DVec2::new(c.0, c.1), DVec2::splat(r), 48)
}

fn p(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

const SHIFT: Modifiers = Modifiers {
    shift: true,
    ctrl: false,
    alt: false,
};

// ---------------------------------------------------------------------------------- drawing

#[test]
fn strokes_become_parts_in_front_and_behind_in_the_drawn_order() {
    let mut h = Harness::empty();
    h.draw(&circle((500.0, 400.0), 150.0));
    // Behind (the toolbar toggle): inserted behind the back-most part the stroke touched.
    h.command(Command::Behind);
    h.draw(&limb(p(380.0, 480.0), 40.0, 150.0));
    h.command(Command::Behind);
    // Alt draws behind too; the right button as well.
    h.draw_with(
        &limb(p(560.0, 480.0), 40.0, 150.0),
        Button::Primary,
        Modifiers {
            alt: true,
            ..Default::default()
        },
    );
    h.draw(&circle((300.0, 300.0), 50.0));
    let d = h.editor.document();
    let firsts: Vec<DVec2> = d.parts().iter().map(|p| p.points[0]).collect();
    assert_eq!(d.parts().len(), 4);
    // Each leg went right behind the body, the back-most part it touched.
    assert!(firsts[0].distance(p(380.0, 480.0)) < 1.0, "{firsts:?}");
    assert!(firsts[1].distance(p(560.0, 480.0)) < 1.0, "{firsts:?}");
    assert!(firsts[2].distance(p(650.0, 400.0)) < 1.0, "{firsts:?}");
    assert_eq!(h.part_names(), ["part-1", "part-2", "part-0", "part-3"]);
    // Mouse strokes carry no pressure; points are kept to 1/100 px.
    assert!(d.parts().iter().all(|p| p.pressures.is_none()));
    assert!(d.parts()[0]
        .points
        .iter()
        .all(|q| (q.x * 100.0 - (q.x * 100.0).round()).abs() < 1e-6));
}

#[test]
fn pen_strokes_keep_their_pressure() {
    let mut h = Harness::empty();
    let pts = circle((400.0, 400.0), 80.0);
    let at = h.screen(pts[0]);
    h.input(Input::PointerDown(PointerDown {
        id: 3,
        at,
        button: Button::Primary,
        kind: PointerKind::Pen,
        pressure: 0.4,
        modifiers: Modifiers::default(),
    }));
    let samples: Vec<PointerSample> = pts[1..]
        .iter()
        .map(|&q| PointerSample {
            at: h.screen(q),
            pressure: 0.6,
        })
        .collect();
    // Coalesced: all samples in one move event.
    h.input(Input::PointerMove { id: 3, samples });
    h.up(3);
    let part = &h.editor.document().parts()[0];
    let pr = part.pressures.as_ref().expect("pressures");
    assert_eq!(pr.len(), part.points.len());
    assert_eq!(pr[0], 0.4);
    assert!(pr[1..].iter().all(|&x| x == 0.6));
    let back = format::parse(&h.json()).unwrap();
    assert_eq!(back.parts[0].pressures.as_ref(), Some(pr));
}

#[test]
fn taps_select_front_most_or_back_most_and_shift_toggles() {
    let mut h = Harness::empty();
    h.draw(&circle((500.0, 400.0), 150.0));
    h.draw(&circle((520.0, 400.0), 60.0));
    h.tap(p(520.0, 400.0));
    assert_eq!(h.editor.selected_parts(), [1]);
    h.tap_with(p(520.0, 400.0), Button::Secondary, Modifiers::default());
    assert_eq!(h.editor.selected_parts(), [0]);
    h.tap_with(p(520.0, 400.0), Button::Primary, SHIFT);
    assert_eq!(h.editor.selected_parts(), [0, 1]);
    h.tap_with(p(520.0, 400.0), Button::Primary, SHIFT);
    assert_eq!(h.editor.selected_parts(), [0], "Shift+tap toggles off");
    h.tap(p(900.0, 100.0));
    assert!(
        h.editor.selected_parts().is_empty(),
        "a tap off every part deselects"
    );
    // Taps are no edits.
    assert_eq!(h.editor.history().depth(), 2);
}

#[test]
fn double_tap_duplicates_behind_and_again_removes_the_copy() {
    let mut h = Harness::empty();
    h.draw(&circle((500.0, 400.0), 150.0));
    h.draw(&limb(p(400.0, 480.0), 40.0, 150.0));
    h.double_tap(p(420.0, 600.0));
    assert_eq!(h.editor.document().parts().len(), 3);
    assert_eq!(h.part_names()[0], "part-1-2");
    assert_eq!(
        h.editor.document().parts()[0].points,
        h.editor.document().parts()[2].points
    );
    assert_eq!(h.editor.selected_parts(), [0]);
    h.double_tap(p(420.0, 600.0));
    assert_eq!(h.editor.document().parts().len(), 2);
    assert!(
        h.last_message().contains("Removed \"part-1-2\""),
        "{}",
        h.last_message()
    );
}

#[test]
fn layer_keys_pass_the_next_overlapping_layer_and_home_end_go_all_the_way() {
    let mut h = Harness::empty();
    h.draw(&circle((200.0, 200.0), 60.0)); // 0
    h.draw(&circle((600.0, 600.0), 60.0)); // 1: overlaps nothing
    h.draw(&circle((240.0, 200.0), 60.0)); // 2: overlaps 0
    h.tap(p(180.0, 200.0)); // part 0 only
    assert_eq!(h.editor.selected_parts(), [0]);
    h.key("PageUp");
    // Passed part 1 (no overlap, does not count) and part 2 (overlaps): now on top.
    assert_eq!(h.part_names(), ["part-1", "part-2", "part-0"]);
    assert_eq!(h.editor.selected_parts(), [2]);
    h.key("End");
    assert_eq!(h.part_names(), ["part-0", "part-1", "part-2"]);
    h.key("Home");
    assert_eq!(h.part_names(), ["part-1", "part-2", "part-0"]);
    h.undo();
    h.undo();
    h.undo();
    assert_eq!(h.part_names(), ["part-0", "part-1", "part-2"]);
}

#[test]
fn delete_removes_the_selected_parts_or_else_the_last_drawn() {
    let mut h = Harness::empty();
    h.draw(&circle((500.0, 400.0), 150.0));
    h.command(Command::Behind);
    h.draw(&limb(p(400.0, 480.0), 40.0, 150.0)); // drawn last, but behind (index 0)
    h.command(Command::Behind);
    h.key("Delete");
    assert_eq!(
        h.part_names(),
        ["part-0"],
        "the most recently drawn went, not the top one"
    );
    assert!(h.last_message().contains("the last part drawn"));
    h.undo();
    h.tap(p(500.0, 300.0));
    h.key("Backspace");
    assert_eq!(h.part_names(), ["part-1"]);
}

#[test]
fn d_duplicates_the_selection_behind_everything() {
    let mut h = Harness::empty();
    h.draw(&circle((500.0, 400.0), 150.0));
    h.draw(&circle((300.0, 300.0), 50.0));
    h.ctrl("a");
    h.key("d");
    assert_eq!(h.part_names(), ["part-0-2", "part-1-3", "part-0", "part-1"]);
    assert!(h.editor.selected_parts().is_empty());
}

#[test]
fn redraw_replaces_the_selected_part_in_place_and_its_target_cannot_go_stale() {
    let mut h = Harness::empty();
    h.draw(&circle((500.0, 400.0), 150.0));
    h.draw(&circle((300.0, 300.0), 50.0));
    h.tap(p(500.0, 500.0));
    h.key("4");
    assert_eq!(h.editor.redraw_target(), Some(0));
    assert!(h.status.contains("Redraw \"part-0\""), "{}", h.status);
    h.draw(&circle((500.0, 420.0), 120.0));
    let d = h.editor.document();
    assert_eq!(
        h.part_names(),
        ["part-0", "part-1"],
        "same name, same depth"
    );
    assert!(d.parts()[0].points[0].distance(p(620.0, 420.0)) < 1.0);
    assert_eq!(h.editor.redraw_target(), None);
    assert_eq!(h.status, "");

    // The target goes when its part is deleted: the next stroke is a new part (it used to
    // replace whatever part took that index).
    h.tap(p(300.0, 300.0));
    h.key("4");
    assert_eq!(h.editor.redraw_target(), Some(1));
    h.key("Delete");
    assert_eq!(h.editor.redraw_target(), None);
    h.draw(&circle((800.0, 200.0), 40.0));
    assert_eq!(h.editor.document().parts().len(), 2);
    assert!(h.editor.document().parts()[0].points[0].distance(p(620.0, 420.0)) < 1.0);

    // ... and when an undo takes its part away, and on a mode switch.
    h.tap(p(800.0, 200.0));
    h.key("4");
    h.undo(); // the circle at (800, 200) is gone
    assert_eq!(h.editor.redraw_target(), None);
    h.tap(p(500.0, 420.0));
    h.key("4");
    assert_eq!(h.editor.redraw_target(), Some(0));
    h.key("2");
    h.key("1");
    assert_eq!(h.editor.redraw_target(), None);
}

#[test]
fn escape_cancels_a_stroke_in_progress() {
    let mut h = Harness::empty();
    let pts = circle((500.0, 400.0), 100.0);
    h.down(1, pts[0], Button::Primary, Modifiers::default());
    for &q in &pts[1..20] {
        h.move_to(1, q);
    }
    h.key("Escape");
    h.up(1);
    assert!(h.editor.document().parts().is_empty());
    assert_eq!(h.editor.history().depth(), 0);
}

#[test]
fn space_held_with_a_drag_pans_and_a_tap_of_space_plays() {
    let mut h = Harness::empty();
    h.draw(&circle((500.0, 400.0), 100.0));
    let offset = h.editor.view().offset;
    h.input(Input::KeyDown {
        key: " ".into(),
        modifiers: Modifiers::default(),
        repeat: false,
    });
    let a = h.screen(p(100.0, 100.0));
    h.input(Input::PointerDown(PointerDown {
        id: 1,
        at: a,
        button: Button::Primary,
        kind: PointerKind::Mouse,
        pressure: 0.5,
        modifiers: Modifiers::default(),
    }));
    h.input(Input::PointerMove {
        id: 1,
        samples: vec![PointerSample {
            at: a + DVec2::new(40.0, 25.0),
            pressure: 0.5,
        }],
    });
    h.up(1);
    let playing = h.editor.motion_state().playing;
    h.input(Input::KeyUp { key: " ".into() });
    assert_eq!(
        h.editor.view().offset,
        offset + DVec2::new(40.0, 25.0),
        "panned"
    );
    assert_eq!(h.editor.document().parts().len(), 1, "no stroke was drawn");
    assert_eq!(
        h.editor.motion_state().playing,
        playing,
        "a pan is not a play/pause"
    );
    h.key(" ");
    assert_eq!(
        h.editor.motion_state().playing,
        !playing,
        "a tap of Space toggles"
    );
}

#[test]
fn wheel_zooms_about_the_pointer() {
    let mut h = Harness::empty();
    let at = h.screen(p(300.0, 200.0));
    let before = h.editor.view().scale;
    h.input(Input::Wheel {
        at,
        delta_y: -200.0,
    });
    assert!(h.editor.view().scale > before * 1.3);
    let back = h.editor.view().canvas_from_screen(at);
    assert!(back.distance(p(300.0, 200.0)) < 1e-9, "{back}");
}

// ---------------------------------------------------------------------------------- modes

#[test]
fn inflate_or_animate_on_an_empty_canvas_says_so_and_stays_in_draw() {
    let mut h = Harness::empty();
    h.key("2");
    assert_eq!(h.editor.mode(), Mode::Draw);
    assert!(h.last_message().contains("Draw something first"));
    assert_eq!(h.editor.toolbar().mode, Mode::Draw);
    h.key("3");
    assert_eq!(h.editor.mode(), Mode::Draw);
    assert!(
        !h.editor.view().is_turning(),
        "the view does not turn for nothing"
    );
}

#[test]
fn delete_in_inflate_mode_says_where_deleting_is_and_removes_nothing() {
    let mut h = Harness::empty();
    h.draw(&circle((500.0, 400.0), 100.0));
    h.key("2");
    assert_eq!(h.editor.mode(), Mode::Inflate);
    h.key("Delete");
    assert_eq!(h.editor.document().parts().len(), 1);
    assert!(h
        .last_message()
        .contains("Nothing to delete in Inflate mode"));
}

#[test]
fn a_failed_build_is_told_and_never_leaves_inflating_for_ever() {
    let mut h = Harness::empty();
    // Too small to inflate: every part is rejected, so the build fails.
    h.draw(&[
        p(100.0, 100.0),
        p(103.0, 100.0),
        p(106.0, 100.5),
        p(109.0, 100.0),
        p(112.0, 100.0),
    ]);
    assert_eq!(h.editor.document().parts().len(), 1);
    // The build ahead of time (while drawing) says nothing yet.
    h.now += 300.0;
    h.input(Input::Wake);
    assert!(h.messages.iter().all(|(_, t)| *t != Tone::Error));
    h.key("2");
    assert_eq!(h.editor.mode(), Mode::Inflate, "the mode stays usable");
    assert!(
        h.last_message().starts_with("Could not build the model"),
        "{}",
        h.last_message()
    );
    assert!(h.last_message().contains("Draw mode (1)"));
    assert_ne!(h.status, "Inflating…");
    // A failure while in the mode is told at once too.
    h.key("1");
    h.draw(&[
        p(300.0, 100.0),
        p(303.0, 100.0),
        p(306.0, 100.5),
        p(309.0, 100.0),
        p(312.0, 100.0),
    ]);
    h.key("3");
    assert!(h.last_message().starts_with("Could not build the model"));
    assert_ne!(h.status, "Inflating…");
}

#[test]
fn a_solver_failure_is_not_called_a_build_failure() {
    let mut h = Harness::empty();
    h.input(Input::SolverFailed {
        worker: "xy".into(),
        message: "the linear system is singular".into(),
    });
    assert!(
        h.last_message().starts_with("The pose solver stopped"),
        "{}",
        h.last_message()
    );
    assert_eq!(
        h.editor.last_error(),
        Some(h.last_message()),
        "the test hook's lastError"
    );
}

#[test]
fn warnings_of_a_build_ahead_of_time_wait_for_the_mode_switch() {
    let mut h = Harness::empty();
    h.draw(&circle((500.0, 400.0), 100.0));
    // A second part that is only a sliver: modelled without it, with a warning.
    h.draw(&[
        p(800.0, 100.0),
        p(804.0, 100.0),
        p(808.0, 100.2),
        p(812.0, 100.0),
    ]);
    h.now += 300.0;
    h.input(Input::Wake);
    assert!(!h.builds.is_empty(), "built ahead of time");
    let before = h.messages.len();
    h.key("2");
    assert!(h.messages.len() > before || h.messages.iter().any(|(m, _)| m.contains("part")));
    assert!(h.editor.model().is_some());
}

// ---------------------------------------------------------------------------------- pins

#[test]
fn two_pins_whose_triangles_share_a_vertex_held_still_move_nothing() {
    let mut h = Harness::new(Start::Empty);
    h.density = 12.0;
    h.quadruped_animate();
    // Zoomed in (a pin's pick radius is 20 screen px), two clicks 7 px apart on the body:
    // their triangles share vertices at this density.
    let at = h.screen(p(503.0, 340.0));
    h.input(Input::Wheel {
        at,
        delta_y: -1000.0,
    });
    assert!(h.editor.view().scale > 3.0);
    h.tap(p(500.0, 340.0));
    h.tap(p(507.0, 340.0));
    assert_eq!(h.editor.document().pins().len(), 2);
    let msg = h.last_pins.clone().unwrap();
    assert_eq!(msg.pins.len(), 2);
    let rest: Vec<DVec2> = h.solver.as_ref().unwrap().1.positions_2d();
    h.solve(20);
    let (_, _, solver, _) = h.solver.as_ref().unwrap();
    let moved = solver
        .xy
        .xy
        .iter()
        .zip(&rest)
        .map(|(a, b)| a.distance(*b))
        .fold(0.0, f64::max);
    assert!(moved < 0.01, "a vertex moved {moved} px");
}

#[test]
fn pins_bind_on_the_part_pressed_whatever_the_depth_after_a_rebuild() {
    let mut h = Harness::empty();
    h.quadruped_animate();
    // The near front leg over the body: front-most there is the leg.
    h.tap(p(400.0, 470.0));
    let pin = h.editor.document().pins()[0].clone();
    assert_eq!(pin.part.as_deref(), Some("frontLegL"), "{pin:?}");
    assert_eq!(h.bound_part(0).as_deref(), Some("frontLegL"));
    // A rebuild (an edit and its undo) binds it again, on the same part.
    h.key("1");
    h.draw(&circle((900.0, 150.0), 30.0));
    h.undo();
    h.key("3");
    assert_eq!(h.bound_part(0).as_deref(), Some("frontLegL"));
}

#[test]
fn undoing_a_pin_deletion_gives_every_pin_its_own_binding_back() {
    let mut h = Harness::empty();
    h.quadruped_animate();
    for q in [p(500.0, 340.0), p(400.0, 590.0), p(300.0, 250.0)] {
        h.tap(q);
    }
    assert_eq!(h.editor.document().pins().len(), 3);
    let parts: Vec<_> = (0..3).map(|i| h.bound_part(i)).collect();
    assert_eq!(parts[0].as_deref(), Some("body"));
    assert_eq!(parts[2].as_deref(), Some("head"));
    // Select the leg pin and delete it, then undo.
    h.tap(p(400.0, 590.0));
    assert_eq!(h.editor.selected_pins(), [1]);
    h.key("Delete");
    assert_eq!(h.editor.document().pins().len(), 2);
    assert_eq!(
        h.bound_part(1).as_deref(),
        Some("head"),
        "pin 1 is now the head pin"
    );
    h.undo();
    assert_eq!(h.editor.document().pins().len(), 3);
    let again: Vec<_> = (0..3).map(|i| h.bound_part(i)).collect();
    assert_eq!(again, parts);
}

#[test]
fn opening_a_file_with_other_pins_binds_the_new_pins() {
    let mut h = Harness::empty();
    h.quadruped_animate();
    h.tap(p(500.0, 340.0));
    let mut s = format::parse(QUADRUPED).unwrap();
    s.pins.truncate(0);
    s.pins
        .push(monster_mash::sketch::PinSpec::at(p(300.0, 250.0)));
    h.open("other.json", &format::to_json(&s));
    h.frames(100.0);
    assert_eq!(h.editor.document().pins().len(), 1);
    assert_eq!(h.bound_part(0).as_deref(), Some("head"));
}

#[test]
fn pins_of_a_deleted_part_go_with_it_and_come_back_with_undo() {
    let mut h = Harness::empty();
    h.quadruped_animate();
    h.tap(p(300.0, 250.0)); // head
    h.tap(p(500.0, 340.0)); // body
    h.key("1");
    h.tap(p(290.0, 240.0));
    assert_eq!(h.part_names()[h.editor.selected_parts()[0]], "head");
    h.key("Delete");
    assert_eq!(h.editor.document().pins().len(), 1);
    assert!(
        h.last_message().contains("1 pin went"),
        "{}",
        h.last_message()
    );
    h.undo();
    assert_eq!(h.editor.document().pins().len(), 2);
    // A pin without a part (from a file) whose surface is gone is dropped when bound.
    let mut s = format::parse(QUADRUPED).unwrap();
    s.pins = vec![monster_mash::sketch::PinSpec::at(p(950.0, 50.0))];
    h.open("far.json", &format::to_json(&s));
    h.key("3");
    assert!(h.editor.document().pins().is_empty());
    assert!(
        h.last_message().contains("pin was removed"),
        "{}",
        h.last_message()
    );
}

#[test]
fn a_click_on_a_pin_selects_it_shift_click_toggles_and_a_band_selects_inside() {
    let mut h = Harness::empty();
    h.quadruped_animate();
    for q in [
        p(400.0, 590.0),
        p(600.0, 590.0),
        p(360.0, 575.0),
        p(560.0, 575.0),
        p(500.0, 340.0),
    ] {
        h.tap(q);
    }
    assert_eq!(h.editor.document().pins().len(), 5);
    assert_eq!(h.editor.selected_pins(), [4]);
    h.tap_with(p(400.0, 590.0), Button::Primary, SHIFT);
    assert_eq!(h.editor.selected_pins(), [0, 4]);
    h.tap_with(p(400.0, 590.0), Button::Primary, SHIFT);
    assert_eq!(
        h.editor.selected_pins(),
        [4],
        "Shift-click deselects a selected pin"
    );
    // A drag from off the model: a rubber band around the feet.
    h.down(2, p(330.0, 700.0), Button::Primary, Modifiers::default());
    h.move_to(2, p(480.0, 640.0));
    h.move_to(2, p(620.0, 560.0));
    h.up(2);
    assert_eq!(h.editor.selected_pins(), [0, 1, 2, 3]);
    // Clicks near a pin (within 20 screen px) pick it rather than placing another.
    let near = p(400.0, 590.0) + DVec2::new(8.0, 0.0) / h.editor.view().scale;
    h.tap(near);
    assert_eq!(h.editor.document().pins().len(), 5);
}

#[test]
fn dragging_a_pin_poses_the_model_and_is_one_undo_step() {
    let mut h = Harness::empty();
    h.quadruped_animate();
    for q in [p(500.0, 340.0), p(400.0, 590.0), p(600.0, 590.0)] {
        h.tap(q);
    }
    h.tap(p(300.0, 250.0));
    let depth = h.editor.history().depth();
    h.drag(p(300.0, 250.0), p(240.0, 200.0), 10);
    assert_eq!(h.editor.history().depth(), depth + 1, "a drag is one step");
    let pin = &h.editor.document().pins()[3];
    assert!(pin.to.unwrap().distance(p(240.0, 200.0)) < 1e-6);
    h.solve(30);
    let now = h
        .editor
        .model()
        .unwrap()
        .surface_point_now("head", monster_mash::sketch::Side::Front, p(300.0, 250.0))
        .unwrap();
    // The surface point that rested at the pressed point: the pin's own point.
    assert!(
        now.distance(p(240.0, 200.0)) < 0.5,
        "the head followed: {now}"
    );
    assert!(
        now.distance(p(300.0, 250.0)) > 70.0,
        "the head followed: {now}"
    );
    // A press that changes nothing is no step.
    h.tap(p(240.0, 200.0));
    assert_eq!(h.editor.history().depth(), depth + 1);
    h.undo();
    assert!(
        h.editor.document().pins()[3]
            .to
            .unwrap()
            .distance(p(300.0, 250.0))
            < 1e-6
    );
}

#[test]
fn two_fingers_drag_two_pins_and_a_third_places_a_pin_without_ending_them() {
    let mut h = Harness::empty();
    h.quadruped_animate();
    h.tap(p(400.0, 590.0));
    h.tap(p(600.0, 590.0));
    let touch = |h: &mut Harness, id: i32, q: DVec2| {
        let at = h.screen(q);
        h.input(Input::PointerDown(PointerDown {
            id,
            at,
            button: Button::Primary,
            kind: PointerKind::Touch,
            pressure: 0.5,
            modifiers: Modifiers::default(),
        }));
    };
    touch(&mut h, 10, p(400.0, 590.0));
    touch(&mut h, 11, p(600.0, 590.0));
    for k in 1..=10 {
        let k = k as f64;
        h.move_to(10, p(400.0 - 3.0 * k, 590.0 - 2.0 * k));
        h.move_to(11, p(600.0 + 3.0 * k, 590.0 - 2.0 * k));
        if k == 5.0 {
            touch(&mut h, 12, p(500.0, 340.0));
        }
    }
    h.up(10);
    h.up(11);
    h.up(12);
    let pins = h.editor.document().pins();
    assert_eq!(pins.len(), 3);
    assert!(
        pins[0].to.unwrap().distance(p(370.0, 570.0)) < 1e-6,
        "{:?}",
        pins[0].to
    );
    assert!(
        pins[1].to.unwrap().distance(p(630.0, 570.0)) < 1e-6,
        "{:?}",
        pins[1].to
    );
}

#[test]
fn inflate_pulls_are_temporary_and_grab_what_the_turned_view_shows() {
    let mut h = Harness::empty();
    h.quadruped_animate();
    h.key("2");
    h.frames(600.0);
    assert!(h.editor.view().yaw > 0.5);
    let at = p(500.0, 340.0);
    h.down(4, at, Button::Primary, Modifiers::default());
    assert_eq!(h.editor.pull_parts(), [Some("body".to_string())]);
    h.move_to(4, at + DVec2::new(30.0, 0.0));
    let msg = h.last_pins.clone().unwrap();
    assert!(
        msg.pins.is_empty(),
        "animate pins are not held in inflate mode"
    );
    assert_eq!(msg.pulls.len(), 1);
    h.up(4);
    assert!(h.last_pins.as_ref().unwrap().pulls.is_empty());
    assert_eq!(
        h.editor.history().depth(),
        1,
        "pulls change nothing in the document"
    );
}

// ---------------------------------------------------------------------------------- motion

/// Records a circle on the head pin: 72 moves 20 ms apart (1.44 s), frames between.
fn record_circle(h: &mut Harness) {
    h.key("e");
    assert!(h.editor.motion_state().armed);
    let c = p(300.0, 210.0);
    let on = |a: f64| c + 40.0 * DVec2::new(a.sin(), a.cos());
    h.down(9, on(0.0), Button::Primary, Modifiers::default());
    for k in 1..=72 {
        h.now += 20.0;
        h.move_to(9, on(k as f64 / 72.0 * std::f64::consts::TAU));
        h.input(Input::Frame);
    }
    h.up(9);
}

#[test]
fn a_recorded_motion_plays_by_wall_time_and_survives_undo_redo_and_reload() {
    let mut h = Harness::empty();
    h.quadruped_animate();
    for q in [p(500.0, 340.0), p(400.0, 590.0), p(600.0, 590.0)] {
        h.tap(q);
    }
    record_circle(&mut h);
    let m = h.editor.motion_state();
    assert!(!m.armed && !m.recording, "a release ends and disarms");
    let pins = h.editor.document().pins();
    assert_eq!(pins.len(), 4);
    let samples = pins[3].motion.as_ref().expect("recorded").len();
    // 1.44 s at 60 samples per second of host time.
    assert!((samples as f64 - 86.4).abs() <= 2.0, "{samples} samples");
    assert_eq!(m.master, Some(3));
    // Playing: the pin goes round by wall time.
    let a = pins[3].to.unwrap();
    h.frames(300.0);
    let b = h.editor.document().pins()[3].to.unwrap();
    assert!(a.distance(b) > 10.0, "the pin moves while playing");
    h.key(" ");
    let c = h.editor.document().pins()[3].to.unwrap();
    h.frames(300.0);
    assert_eq!(h.editor.document().pins()[3].to.unwrap(), c, "paused");
    h.undo();
    assert!(h.editor.document().pins()[3].motion.is_none());
    h.redo();
    assert_eq!(
        h.editor.document().pins()[3]
            .motion
            .as_ref()
            .map(|t| t.len()),
        Some(samples)
    );
    // Reload: a new editor restores the autosaved document with its motion.
    let saved = h.json();
    let mut r = Harness::empty();
    let effects = r.editor.restore(saved.as_bytes());
    r.run(effects);
    assert_eq!(r.json(), saved);
}

#[test]
fn an_edit_mid_take_keeps_it_undo_mid_take_discards_it_and_a_cancelled_take_is_dropped() {
    let mut h = Harness::empty();
    h.quadruped_animate();
    h.tap(p(500.0, 340.0));
    // An edit mid-take (a finger places a pin) ends the take first and keeps it.
    h.key("e");
    h.down(9, p(300.0, 250.0), Button::Primary, Modifiers::default());
    for k in 1..=20 {
        h.now += 20.0;
        h.move_to(9, p(300.0 - k as f64, 250.0));
        h.input(Input::Frame);
    }
    h.down(8, p(600.0, 590.0), Button::Primary, Modifiers::default());
    assert!(!h.editor.motion_state().recording);
    assert!(
        h.editor.document().pins()[1].motion.is_some(),
        "the take was kept"
    );
    h.up(8);
    h.up(9);
    // Undo mid-take discards the take.
    let before = h.json();
    h.key("e");
    h.down(9, p(600.0, 590.0), Button::Primary, Modifiers::default());
    for k in 1..=20 {
        h.now += 20.0;
        h.move_to(9, p(600.0 + k as f64, 590.0));
        h.input(Input::Frame);
    }
    h.undo();
    assert!(!h.editor.motion_state().recording);
    h.up(9);
    assert_ne!(h.json(), before, "the undo undid the step before the take");
    // A cancelled pointer drops the take and says so.
    h.redo();
    let before = h.json();
    h.key("e");
    h.down(9, p(600.0, 590.0), Button::Primary, Modifiers::default());
    for k in 1..=20 {
        h.now += 20.0;
        h.move_to(9, p(600.0 + k as f64, 590.0));
        h.input(Input::Frame);
    }
    h.input(Input::PointerCancel { id: 9 });
    assert!(h.last_message().contains("interrupted and discarded"));
    assert_eq!(h.json(), before);
}

#[test]
fn motion_keys_edit_the_selected_motion_as_undoable_steps() {
    let mut h = Harness::empty();
    h.quadruped_animate();
    h.tap(p(500.0, 340.0));
    record_circle(&mut h);
    let t0 = h.editor.document().pins()[1].motion.clone().unwrap();
    h.key("+");
    assert_eq!(
        h.editor.document().pins()[1]
            .motion
            .as_ref()
            .unwrap()
            .offset,
        (t0.offset + 1).rem_euclid(t0.len() as i64)
    );
    h.key("]");
    assert_eq!(
        h.editor.document().pins()[1]
            .motion
            .as_ref()
            .unwrap()
            .speed_log2,
        1
    );
    h.key(".");
    h.key(">");
    let t = h.editor.document().pins()[1].motion.clone().unwrap();
    assert_ne!(t.samples, t0.samples);
    for _ in 0..4 {
        h.undo();
    }
    assert_eq!(h.editor.document().pins()[1].motion.as_ref(), Some(&t0));
    // Copy and paste onto the body pin; Delete removes motions before pins.
    h.ctrl("c");
    h.tap(p(500.0, 340.0));
    h.ctrl("v");
    assert_eq!(
        h.editor.document().pins()[0]
            .motion
            .as_ref()
            .map(|t| t.len()),
        Some(t0.len())
    );
    h.key("Delete");
    assert!(h.editor.document().pins()[0].motion.is_none());
    assert_eq!(h.editor.document().pins().len(), 2, "the pin stays");
    h.key("Delete");
    assert_eq!(h.editor.document().pins().len(), 1);
    // Without a motion selected, a hint.
    h.key("Escape");
    h.key("+");
    assert!(h
        .last_message()
        .contains("Select a pin with a recorded motion"));
}

#[test]
fn k_keys_a_pin_dragging_it_poses_the_key_and_the_keys_play_in_a_loop() {
    let mut h = Harness::empty();
    h.quadruped_animate();
    h.tap(p(500.0, 340.0));
    h.tap(p(300.0, 250.0));
    // K with the head selected: a key at 0 s where it is; a loop of keys appears (2 s).
    h.key("k");
    let head = &h.editor.document().pins()[1];
    assert_eq!(head.keys.len(), 1);
    assert_eq!(head.keys[0].t, 0.0);
    let m = h.editor.motion_state();
    assert_eq!(m.cycle_ms, Some(2000.0));
    assert!(!m.playing, "K pauses so the pin can be posed");
    assert_eq!(m.keys.len(), 1, "the selected pin's key is on the loop bar");
    // Scrub to half the loop and drag the head: a second key there, one undo step.
    h.input(Input::Scrub {
        phase: 0.5,
        end: false,
    });
    h.input(Input::Scrub {
        phase: 0.5,
        end: true,
    });
    h.drag(p(300.0, 250.0), p(340.0, 250.0), 8);
    let head = &h.editor.document().pins()[1];
    assert_eq!(head.keys.len(), 2, "{:?}", head.keys);
    assert_eq!(head.keys[1].t, 1.0);
    assert!(head.keys[1].at().distance(p(340.0, 250.0)) < 1e-6);
    assert_eq!(h.editor.motion_state().keys.len(), 2);
    // Played: at 0.5 s it is halfway, at 1 s at the key, by wall time.
    h.input(Input::Scrub {
        phase: 0.0,
        end: false,
    });
    h.input(Input::Scrub {
        phase: 0.0,
        end: true,
    });
    h.key(" ");
    assert!(h.editor.motion_state().playing);
    h.frames(1000.0);
    let at = h.editor.document().pins()[1].to.unwrap();
    assert!(
        at.x > 330.0,
        "a second in, the head is near its second key: {at}"
    );
    h.key(" ");
    // The key dragged along the loop bar to a quarter: undoable as one step.
    h.input(Input::KeyTime {
        pin: 1,
        key: 1,
        phase: 0.3,
        end: false,
    });
    h.input(Input::KeyTime {
        pin: 1,
        key: 1,
        phase: 0.25,
        end: true,
    });
    assert_eq!(h.editor.document().pins()[1].keys[1].t, 0.5);
    h.undo();
    assert_eq!(h.editor.document().pins()[1].keys[1].t, 1.0);
    // Deleted from the bar; Delete on the pin takes its keys before the pin.
    h.input(Input::DeleteKey { pin: 1, key: 1 });
    assert_eq!(h.editor.document().pins()[1].keys.len(), 1);
    h.key("Delete");
    assert!(h.editor.document().pins()[1].keys.is_empty());
    assert_eq!(h.editor.document().pins().len(), 2, "the pin stays");
    assert_eq!(
        h.editor.motion_state().cycle_ms,
        None,
        "nothing moves: no loop"
    );
    // Reload keeps keys.
    h.undo();
    let saved = h.json();
    let mut r = Harness::empty();
    let effects = r.editor.restore(saved.as_bytes());
    r.run(effects);
    assert_eq!(r.editor.document().pins()[1].keys.len(), 1);
}

#[test]
fn shift_k_turns_a_recorded_motion_into_keys_and_back() {
    let mut h = Harness::empty();
    h.quadruped_animate();
    h.tap(p(500.0, 340.0));
    record_circle(&mut h);
    let cycle = h.editor.motion_state().cycle_ms.unwrap();
    let recorded = h.editor.document().pins()[1].motion.clone().unwrap();
    h.key("k");
    assert!(h.last_message().contains("Shift+K"), "{}", h.last_message());
    let shift = Modifiers {
        shift: true,
        ..Default::default()
    };
    h.key_with("K", shift);
    let pin = &h.editor.document().pins()[1];
    assert!(pin.motion.is_none());
    assert!(
        pin.keys.len() >= 4 && pin.keys.len() < 40,
        "{} keys",
        pin.keys.len()
    );
    let m = h.editor.motion_state();
    assert_eq!(m.cycle_ms.map(|c| c > 0.0), Some(true));
    // The keyed curve follows the recorded circle within 1.5 px.
    let n = recorded.len();
    for (i, s) in recorded.samples.iter().enumerate().step_by(5) {
        let t = i as f64 / 60.0;
        let q = monster_mash::animation::keys::at(&pin.keys, n as f64 / 60.0, t).unwrap();
        assert!(
            q.distance(DVec2::new(s[0], s[1])) <= 1.5 + 1e-6,
            "sample {i}"
        );
    }
    h.key_with("K", shift);
    let back = h.editor.document().pins()[1].motion.clone().unwrap();
    assert_eq!(back.len(), recorded.len(), "the same loop length");
    assert!((h.editor.motion_state().cycle_ms.unwrap() - cycle).abs() < 1e-6);
    h.undo();
    h.undo();
    assert_eq!(
        h.editor.document().pins()[1].motion.as_ref(),
        Some(&recorded)
    );
}

#[test]
fn p_makes_pins_ride_on_the_last_selected_one_and_deleting_the_parent_frees_them() {
    let mut h = Harness::empty();
    h.quadruped_animate();
    h.tap(p(500.0, 340.0));
    h.tap(p(300.0, 250.0));
    // The head goes round; the body pin rides on it.
    record_circle(&mut h);
    let shift = Modifiers {
        shift: true,
        ..Default::default()
    };
    h.key("Escape");
    h.tap(p(500.0, 340.0));
    h.tap_with(
        h.editor.document().pins()[1].to.unwrap(),
        Button::Primary,
        shift,
    );
    h.key("p");
    let pins = h.editor.document().pins();
    assert_eq!(pins[0].parent, Some(1));
    assert_eq!(pins[0].keys.len(), 1, "a held pin rides from where it is");
    assert!(h.last_message().contains("ride"), "{}", h.last_message());
    // Playing, the body pin moves with the head's circle.
    h.frames(20.0);
    let a = h.editor.document().pins()[0].to.unwrap();
    let ha = h.editor.document().pins()[1].to.unwrap();
    h.frames(400.0);
    let b = h.editor.document().pins()[0].to.unwrap();
    let hb = h.editor.document().pins()[1].to.unwrap();
    assert!(a.distance(b) > 5.0, "the rider moves");
    assert!(
        ((b - a) - (hb - ha)).length() < 1e-6,
        "by as much as the head: {} vs {}",
        b - a,
        hb - ha
    );
    // Its only key deleted on the loop bar, it is held where it is and goes on riding (it
    // does not drift by the carry every frame).
    h.input(Input::DeleteKey { pin: 0, key: 0 });
    assert_eq!(h.editor.document().pins()[0].keys.len(), 1, "held by a key");
    h.frames(20.0);
    let (a, ha) = (
        h.editor.document().pins()[0].to.unwrap(),
        h.editor.document().pins()[1].to.unwrap(),
    );
    h.frames(400.0);
    let (b, hb) = (
        h.editor.document().pins()[0].to.unwrap(),
        h.editor.document().pins()[1].to.unwrap(),
    );
    assert!(
        ((b - a) - (hb - ha)).length() < 1e-6,
        "still by as much as the head: {} vs {}",
        b - a,
        hb - ha
    );
    h.undo();
    // A pin cannot ride on its own rider.
    h.key("Escape");
    h.tap(h.editor.document().pins()[1].to.unwrap());
    h.tap_with(
        h.editor.document().pins()[0].to.unwrap(),
        Button::Primary,
        shift,
    );
    h.key("p");
    assert_eq!(h.editor.document().pins()[1].parent, None);
    assert!(
        h.last_message().contains("cannot ride"),
        "{}",
        h.last_message()
    );
    // Deleting the head pin (after its motion) frees the rider.
    h.key("Escape");
    h.tap(h.editor.document().pins()[1].to.unwrap());
    h.key("Delete");
    h.key("Delete");
    let pins = h.editor.document().pins();
    assert_eq!(pins.len(), 1);
    assert_eq!(pins[0].parent, None);
    h.undo();
    assert_eq!(h.editor.document().pins()[0].parent, Some(1));
}

#[test]
fn recording_modes_cycle_and_are_kept_in_the_settings() {
    let mut h = Harness::empty();
    h.draw(&circle((500.0, 400.0), 100.0));
    assert_eq!(h.editor.toolbar().record_mode, "overwrite");
    h.key("t");
    assert_eq!(h.editor.toolbar().record_mode, "average");
    h.key("t");
    assert_eq!(h.editor.toolbar().record_mode, "time-scaled");
    // Undo does not change a setting.
    h.undo();
    assert_eq!(h.editor.toolbar().record_mode, "time-scaled");
    h.input(Input::Tempo(500.0));
    assert_eq!(h.editor.toolbar().bpm, 240.0);
    h.input(Input::Tempo(f64::NAN));
    assert_eq!(h.editor.toolbar().bpm, 240.0);
}

#[test]
fn new_project_starts_over_and_undo_brings_the_work_back() {
    let mut h = Harness::empty();
    h.draw(&circle((500.0, 400.0), 100.0));
    let before = h.json();
    h.key("n");
    assert!(h.editor.document().parts().is_empty());
    h.undo();
    assert_eq!(h.json(), before);
}

// ---------------------------------------------------------------------------------- files

#[test]
fn files_open_with_the_core_reader_and_bad_ones_change_nothing() {
    let mut h = Harness::empty();
    h.draw(&circle((500.0, 400.0), 100.0));
    let before = h.json();
    h.open(
        "broken.json",
        r#"{"format": "monster-mash-sketch", "version": 1, "parts": [{"points": "oops"}"#,
    );
    assert!(h.last_message().starts_with("Could not open broken.json"));
    assert_eq!(h.json(), before);
    // A pin with a bad `at` refuses the file with the reason (it used to be dropped silently).
    h.open(
        "pin.json",
        r#"{"format":"monster-mash-sketch","version":1,"parts":[],"pins":[{"at":[1e999,0]}]}"#,
    );
    assert!(
        h.last_message().contains("too large"),
        "{}",
        h.last_message()
    );
    h.open(
        "pin.json",
        r#"{"format":"monster-mash-sketch","version":1,"parts":[],"pins":[{"at":[1]}]}"#,
    );
    assert!(
        h.last_message().contains("expected an array of length 2"),
        "{}",
        h.last_message()
    );
    assert_eq!(h.json(), before);
    // Two parts of one name open, made unique, and say so.
    let dup = r#"{"format":"monster-mash-sketch","version":1,"parts":[{"name":"leg","points":[[100,100],[200,100],[150,200]]},{"name":"leg","points":[[300,100],[400,100],[350,200]]}]}"#;
    h.open("dup.json", dup);
    assert_eq!(h.part_names(), ["leg", "leg-2"]);
    assert!(h.last_message().contains("leg-2"));
    // Pins keep their part through open and save.
    let mut s = format::parse(QUADRUPED).unwrap();
    s.pins[0].part = Some("body".into());
    h.open("q.json", &format::to_json(&s));
    h.command(Command::Save);
    let (saved, _) =
        monster_mash::formats::project::open(h.downloads.last().unwrap().as_bytes()).unwrap();
    assert_eq!(saved.sketch.pins[0].part.as_deref(), Some("body"));
    assert_eq!(saved.sketch.parts.len(), 6);
    // The interchange sketch format still saves, and opens again as the same drawing.
    h.command(Command::SaveSketch);
    let sketch = format::parse(h.downloads.last().unwrap()).unwrap();
    assert_eq!(sketch.pins[0].part.as_deref(), Some("body"));
    assert_eq!(sketch, saved.sketch);
}

#[test]
fn an_unreadable_autosave_starts_empty_and_says_so() {
    let mut h = Harness::new(Start::Example);
    let effects = h.editor.restore(b"{not json");
    h.run(effects);
    assert!(h.editor.document().parts().is_empty());
    assert!(h
        .last_message()
        .contains("autosaved work could not be read"));
}

#[test]
fn the_example_character_builds() {
    let mut h = Harness::new(Start::Example);
    assert_eq!(h.editor.document().parts().len(), 6);
    h.key("3");
    let m = h.editor.model().expect("built");
    assert!(m.settled);
    assert!(m.vertex_count() > 500);
}

// ---------------------------------------------------------------------------------- keys

#[test]
fn the_shortcut_sheet_shows_one_key_cap_per_key_and_says_the_rest_in_words() {
    let sheet = monster_mash::editor::keys::shortcuts();
    for s in &sheet {
        for k in &s.keys {
            assert!(
                !k.contains('(') && !k.contains(" or "),
                "a key cap reads {k:?}"
            );
        }
    }
    let behind = sheet.iter().find(|s| s.command == Command::Behind).unwrap();
    assert_eq!(behind.keys, ["B"]);
    assert!(behind.also.unwrap().contains("Alt"));
    let v = sheet.iter().find(|s| s.command == Command::Rotate).unwrap();
    assert!(v.what.contains("pan it (Draw)"), "{}", v.what);
    // Every command a key names is one the editor carries out.
    for s in &sheet {
        assert_eq!(Command::from_name(s.command.name()), Some(s.command));
    }
}

#[test]
fn ctrl_e_opens_the_export_dialog_and_e_still_arms_recording() {
    let mut h = Harness::new(Start::Example);
    h.key("3");
    let ctrl = Modifiers {
        ctrl: true,
        ..Default::default()
    };
    let effects = h.editor.handle(
        Input::KeyDown {
            key: "e".into(),
            modifiers: ctrl,
            repeat: false,
        },
        h.now,
    );
    assert!(effects.contains(&Effect::ExportDialog), "{effects:?}");
    assert!(!h.editor.toolbar().record, "Ctrl+E does not arm recording");
    h.run(effects);
    h.key("e");
    assert!(h.editor.toolbar().record, "E still arms recording");
    let by_name = h.editor.handle(
        Input::Command(Command::from_name("export").expect("named")),
        h.now,
    );
    assert!(by_name.contains(&Effect::ExportDialog));
}

// ---------------------------------------------------------------------------------- random edits

/// One random user action in draw or animate mode.
fn random_action(h: &mut Harness, rng: &mut Rng) {
    let r = rng.range(0.0, 1.0);
    let q = p(rng.range(150.0, 850.0), rng.range(150.0, 650.0));
    match h.editor.mode() {
        Mode::Draw => {
            if r < 0.35 {
                let s = rng.range(25.0, 70.0);
                let pts = ellipse(q, DVec2::new(s, s * rng.range(0.6, 1.4)), 16);
                if rng.range(0.0, 1.0) < 0.2 {
                    h.command(Command::Behind);
                    h.draw(&pts);
                    h.command(Command::Behind);
                } else {
                    h.draw(&pts);
                }
            } else if r < 0.45 {
                h.key("Delete");
            } else if r < 0.6 {
                h.tap(q);
                h.key(["PageUp", "PageDown", "Home", "End"][(rng.next_u64() % 4) as usize]);
            } else if r < 0.65 {
                h.tap(q);
                h.key("d");
            } else if r < 0.7 {
                h.double_tap(q);
            } else if r < 0.75 {
                h.tap(q);
                h.key("4");
                let s = rng.range(25.0, 60.0);
                h.draw(&ellipse(q, DVec2::splat(s), 16));
            } else if r < 0.85 {
                h.undo();
            } else if r < 0.9 {
                h.redo();
            } else if !h.editor.document().parts().is_empty() {
                h.key("3");
            }
        }
        _ => {
            if r < 0.4 {
                h.tap(q);
            } else if r < 0.6 {
                let to = q + DVec2::new(rng.range(-30.0, 30.0), rng.range(-30.0, 30.0));
                h.drag(q, to, 3);
            } else if r < 0.7 {
                h.key("Delete");
            } else if r < 0.8 {
                h.undo();
            } else if r < 0.85 {
                h.redo();
            } else if r < 0.9 {
                h.key("1");
            } else {
                h.tap(q);
            }
        }
    }
}

#[test]
fn a_thousand_random_edit_sequences_undo_to_nothing_and_redo_to_the_last() {
    let empty = Harness::empty().json();
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut pins_checked = 0;
    for seq in 0..1000 {
        let mut h = Harness::empty();
        h.density = 28.0;
        // Most sequences stay in draw mode (no builds: fast); one in ten animates: a few parts,
        // then pins placed, dragged, deleted, undone and redone.
        let animate = seq % 10 == 0;
        if animate {
            for _ in 0..3 {
                let q = p(rng.range(300.0, 700.0), rng.range(250.0, 550.0));
                h.draw(&ellipse(
                    q,
                    DVec2::new(rng.range(60.0, 120.0), rng.range(50.0, 90.0)),
                    24,
                ));
            }
            h.key("3");
        }
        let steps = 6 + (rng.next_u64() % 10) as usize;
        for _ in 0..steps {
            random_action(&mut h, &mut rng);
            if !animate && h.editor.mode() != Mode::Draw {
                h.key("1");
            }
            if animate && h.editor.mode() != Mode::Animate {
                h.key("3");
            }
            for p in h.editor.document().parts() {
                assert!(
                    p.points.iter().all(|q| q.is_finite()),
                    "seq {seq}: NaN point"
                );
            }
            for p in h.editor.document().pins() {
                assert!(
                    p.at.is_finite() && p.to.unwrap().is_finite(),
                    "seq {seq}: NaN pin"
                );
            }
            if h.editor.mode() == Mode::Animate {
                // Every pin is bound to a face of its own part.
                for i in 0..h.editor.document().pins().len() {
                    let part = h.editor.document().pins()[i].part.clone();
                    assert_eq!(h.bound_part(i), part, "seq {seq}: pin {i}");
                    pins_checked += 1;
                }
            }
        }
        h.key("1");
        // The newest document: anything undone at the end of the sequence is redone first.
        let mut guard = 0;
        while h.editor.history().can_redo() && guard < 1000 {
            h.redo();
            guard += 1;
        }
        let last = h.json();
        while h.editor.history().can_undo() && guard < 1000 {
            h.undo();
            guard += 1;
        }
        assert_eq!(
            h.json(),
            empty,
            "seq {seq}: undo of everything is the empty document"
        );
        while h.editor.history().can_redo() && guard < 2000 {
            h.redo();
            guard += 1;
        }
        assert_eq!(
            h.json(),
            last,
            "seq {seq}: redo of everything is the last document"
        );
    }
    assert!(pins_checked > 300, "only {pins_checked} pins checked");
}

#[test]
fn the_example_scene_is_the_example_character() {
    let scene = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/scenes/example/sketch.json"
    ))
    .expect("tests/scenes/example/sketch.json");
    let example = Editor::new(Start::Example).document_json();
    if std::env::var_os("MM_WRITE_SCENES").is_some() {
        std::fs::write(
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/tests/scenes/example/sketch.json"
            ),
            &example,
        )
        .unwrap();
        return;
    }
    assert_eq!(scene, example, "regenerate with MM_WRITE_SCENES=1");
}

/// Bytes with a PNG signature (the core keeps images as bytes and never decodes them).
fn png_like() -> Vec<u8> {
    let mut b = b"\x89PNG\r\n\x1a\n".to_vec();
    b.extend((0..64u8).map(|i| i.wrapping_mul(29)));
    b
}

#[test]
fn a_project_keeps_its_image_title_and_view_and_saves_back_to_the_same_bytes() {
    let mut h = Harness::empty();
    h.draw(&circle((500.0, 400.0), 100.0));
    h.input(Input::TracingImage {
        name: "cat.png".into(),
        bytes: png_like(),
    });
    assert_eq!(h.images_shown, 1);
    assert!(h.editor.tracing_image().is_some());
    h.input(Input::Title("My <b>cat</b>\u{7}".into()));
    assert_eq!(h.editor.document().project.title, "My <b>cat</b>");
    assert_eq!(h.editor.file_stem(), "My--b-cat--b");
    // The image is an undoable edit like any other.
    h.undo();
    assert!(h.editor.tracing_image().is_none());
    assert_eq!(h.images_shown, 2);
    h.redo();
    assert!(h.editor.tracing_image().is_some());
    h.command(Command::Save);
    let saved = h.downloads.last().unwrap().clone();
    // Open it in a fresh editor: the same project, saved again byte for byte.
    let mut r = Harness::empty();
    r.draw(&circle((300.0, 300.0), 60.0));
    let (plain, fresh) = (r.autosaves - r.fresh_projects, r.fresh_projects);
    r.input(Input::Open {
        name: "cat.mmproj".into(),
        bytes: saved.clone().into_bytes(),
    });
    assert!(r.last_message().starts_with("Opened cat.mmproj"));
    // An opened file is a new entry: the work before it is not overwritten by it.
    assert_eq!(r.autosaves - r.fresh_projects, plain);
    assert_eq!(r.fresh_projects, fresh + 1);
    assert_eq!(r.editor.document().project.title, "My <b>cat</b>");
    assert_eq!(
        r.editor.tracing_image().map(|i| i.bytes.to_vec()),
        Some(png_like())
    );
    assert_eq!(r.editor.view().scale, h.editor.view().scale);
    r.command(Command::Save);
    assert_eq!(r.downloads.last().unwrap(), &saved);
    // Not an image: refused, nothing changes.
    let before = r.editor.project_bytes();
    r.input(Input::TracingImage {
        name: "notes.txt".into(),
        bytes: b"hello".to_vec(),
    });
    assert!(
        r.last_message().contains("notes.txt"),
        "{}",
        r.last_message()
    );
    assert_eq!(r.editor.project_bytes(), before);
    // Autosaved bytes restore the same project.
    let mut a = Harness::empty();
    let effects = a.editor.restore(&before);
    a.run(effects);
    assert_eq!(a.editor.project_bytes(), before);
}

#[test]
fn a_share_link_opens_playing_in_a_viewer_that_stores_nothing_until_edit_a_copy() {
    let mut h = Harness::empty();
    h.open("walk.json", QUADRUPED_WALK);
    h.input(Input::Title("Walker".into()));
    // The sender's looks go with the link: drawn unlit, tracing image hidden.
    h.command(Command::Shading);
    h.command(Command::Template);
    assert!(!h.editor.toolbar().shading && !h.editor.toolbar().show_template);
    h.command(Command::Share);
    let fragment = h.shares.last().expect("a link").clone();
    assert_eq!(Some(fragment.clone()), h.editor.share_fragment());
    assert!(fragment.len() < 4096, "{} chars", fragment.len());

    let mut v = Harness::empty();
    v.draw(&circle((300.0, 300.0), 80.0));
    let autosaves = v.autosaves;
    let fresh = v.fresh_projects;
    v.input(Input::OpenLink(fragment));
    assert!(v.editor.is_viewer());
    assert_eq!(v.editor.mode(), Mode::Animate);
    assert!(v.editor.motion_state().playing);
    assert_eq!(v.editor.document().project.title, "Walker");
    assert_eq!(v.part_names(), h.part_names());
    let t = v.editor.toolbar();
    assert!(!t.shading && !t.show_template && !t.texture);
    assert!(!v.editor.surface_style().shading);
    for (a, b) in v
        .editor
        .document()
        .pins()
        .iter()
        .zip(h.editor.document().pins())
    {
        assert!(a.at.distance(b.at) <= 0.5, "{:?} vs {:?}", a.at, b.at);
        assert_eq!(a.motion.is_some(), b.motion.is_some());
    }
    v.frames(500.0);
    // Viewing stores nothing and edits are refused with a hint.
    let doc = v.json();
    v.key("Delete");
    v.command(Command::NewProject);
    v.draw(&circle((900.0, 300.0), 80.0));
    assert_eq!(v.json(), doc);
    assert!(
        v.last_message().contains("Edit a copy"),
        "{}",
        v.last_message()
    );
    assert_eq!(v.autosaves, autosaves);
    // Edit a copy: a new project of the user's own, editable.
    v.command(Command::EditCopy);
    assert!(!v.editor.is_viewer());
    assert_eq!(v.fresh_projects, fresh + 1);
    v.key("1");
    v.draw(&circle((900.0, 300.0), 80.0));
    assert_eq!(
        v.editor.document().parts().len(),
        h.editor.document().parts().len() + 1
    );
}

#[test]
fn a_broken_share_link_changes_nothing_and_says_so() {
    let mut h = Harness::empty();
    h.draw(&circle((500.0, 400.0), 100.0));
    let before = h.json();
    for bad in ["", "%%%", "mm1.AAAA", "x".repeat(5000).as_str()] {
        h.input(Input::OpenLink(bad.into()));
        assert!(
            h.last_message()
                .starts_with("This link could not be opened"),
            "{bad:?}: {}",
            h.last_message()
        );
        assert!(!h.editor.is_viewer());
        assert_eq!(h.json(), before);
    }
}

// ---------------------------------------------------------------------------------- part panel

#[test]
fn the_part_panel_sets_thickness_and_stiffness_in_one_undo_step_per_drag() {
    use monster_mash::editor::PartProperty;
    let mut h = Harness::empty();
    h.draw(&circle((500.0, 400.0), 150.0));
    h.draw(&circle((520.0, 400.0), 60.0));
    assert!(h.editor.toolbar().part.is_none(), "nothing selected");
    h.tap(p(520.0, 400.0));
    let panel = h
        .editor
        .toolbar()
        .part
        .expect("a selected part shows the panel");
    assert_eq!(
        (panel.thickness, panel.stiffness, panel.count),
        (1.0, 1.0, 1)
    );
    assert!(panel.color.starts_with('#') && panel.color.len() == 7);
    let depth = h.editor.history().depth();
    let builds = h.builds.len();
    // A drag through many values, let go at 6: one undo step.
    for (k, end) in [(1.5, false), (3.0, false), (6.0, false), (6.0, true)] {
        h.input(Input::PartProperty {
            property: PartProperty::Stiffness,
            value: k,
            end,
        });
    }
    assert_eq!(h.editor.history().depth(), depth + 1);
    assert_eq!(h.editor.document().parts()[1].stiffness, 6.0);
    assert_eq!(h.editor.document().parts()[0].stiffness, 1.0);
    assert_eq!(h.editor.toolbar().part.unwrap().stiffness, 6.0);
    // Out of range is brought in; not a number changes nothing.
    for (k, end) in [(0.5, false), (1e9, true)] {
        h.input(Input::PartProperty {
            property: PartProperty::Thickness,
            value: k,
            end,
        });
    }
    h.input(Input::PartProperty {
        property: PartProperty::Thickness,
        value: f64::NAN,
        end: true,
    });
    assert_eq!(h.editor.history().depth(), depth + 2);
    assert_eq!(h.editor.document().parts()[1].inflation, 4.0);
    // Saved, and the model is rebuilt from it (Draw builds ahead after a short wait).
    let saved = format::parse(&h.json()).unwrap();
    assert_eq!(
        (saved.parts[1].inflation, saved.parts[1].stiffness),
        (4.0, 6.0)
    );
    h.now += 400.0;
    h.input(Input::Wake);
    assert!(h.builds.len() > builds, "the edit rebuilds the model");
    h.undo();
    assert_eq!(h.editor.document().parts()[1].inflation, 1.0);
    assert_eq!(h.editor.document().parts()[1].stiffness, 6.0);
    h.undo();
    assert_eq!(h.editor.document().parts()[1].stiffness, 1.0);
    h.redo();
    assert_eq!(h.editor.document().parts()[1].stiffness, 6.0);
    // No selection, or another mode: no panel, and a slider does nothing.
    h.tap(p(900.0, 100.0));
    assert!(h.editor.toolbar().part.is_none());
    h.input(Input::PartProperty {
        property: PartProperty::Stiffness,
        value: 2.0,
        end: true,
    });
    assert_eq!(h.editor.document().parts()[1].stiffness, 6.0);
}

// ---------------------------------------------------------------------------------- breathing

#[test]
fn the_part_panel_sets_breathing_and_animate_breathes_with_no_pin_moving() {
    use monster_mash::editor::PartProperty;
    let mut h = Harness::empty();
    h.draw(&circle((300.0, 400.0), 100.0));
    h.draw(&circle((700.0, 400.0), 80.0));
    h.tap(p(700.0, 400.0));
    let panel = h.editor.toolbar().part.expect("panel");
    assert_eq!((panel.breathing_amplitude, panel.breathing_beats), (0.0, 4));
    let depth = h.editor.history().depth();
    for (a, end) in [(0.1, false), (0.2, false), (0.2, true)] {
        h.input(Input::PartProperty {
            property: PartProperty::BreathingAmplitude,
            value: a,
            end,
        });
    }
    h.input(Input::PartProperty {
        property: PartProperty::BreathingBeats,
        value: 2.4,
        end: true,
    });
    assert_eq!(
        h.editor.history().depth(),
        depth + 2,
        "one step per gesture"
    );
    let b = h.editor.document().parts()[1].breathing.expect("breathes");
    assert_eq!((b.amplitude, b.beats), (0.2, 2));
    assert!(h.editor.document().parts()[0].breathing.is_none());
    let saved = format::parse(&h.json()).unwrap();
    assert_eq!(saved.parts[1].breathing, Some(b));
    // Animate plays the breath with no pin and no motion: the factors swing, the other part
    // stays at 1, and frames keep coming.
    h.key("3");
    assert_eq!(h.editor.mode(), Mode::Animate);
    assert!(h.editor.model().is_some(), "built");
    h.frames(100.0);
    h.breaths.clear();
    h.frames(2000.0);
    assert!(h.editor.wants_frames(), "a breathing model keeps drawing");
    let ours: Vec<f64> = h.breaths.iter().filter_map(|s| s.get(1).copied()).collect();
    assert!(ours.len() > 60, "{} factors sent", ours.len());
    assert!(h.breaths.iter().all(|s| s[0] == 1.0));
    let max = ours.iter().copied().fold(f64::MIN, f64::max).powi(3);
    let min = ours.iter().copied().fold(f64::MAX, f64::min).powi(3);
    assert!(
        (max - 1.2).abs() < 0.01 && (min - 0.8).abs() < 0.01,
        "{min}..{max}"
    );
    // Back in Draw the model is at rest size again.
    h.key("1");
    assert_eq!(h.breaths.last(), Some(&Vec::new()));
    h.undo();
    assert!(h.editor.document().parts()[1]
        .breathing
        .is_some_and(|b| b.beats == 4));
    h.undo();
    assert!(h.editor.document().parts()[1].breathing.is_none());
}

#[test]
fn shift_pgup_keys_the_pins_part_in_front_for_a_span_the_order_follows_it_and_undo_takes_it() {
    let mut h = Harness::empty();
    h.quadruped_animate();
    // A pin on the far back leg (drawn behind the body), then a recorded loop on the head.
    h.tap(p(360.0, 580.0));
    let shift = Modifiers {
        shift: true,
        ..Modifiers::default()
    };
    // No loop yet: a hint, nothing keyed.
    h.key_with("PageUp", shift);
    assert!(
        h.last_message().contains("Record a motion first"),
        "{}",
        h.last_message()
    );
    record_circle(&mut h);
    let cycle_ms = h.editor.motion_state().cycle_ms.expect("a loop");
    // Nothing selected: a hint.
    h.key("Escape");
    h.key_with("PageUp", shift);
    assert!(
        h.last_message().contains("Select a pin"),
        "{}",
        h.last_message()
    );
    h.tap(p(360.0, 580.0));
    h.key_with("PageUp", shift);
    let keys = h.editor.document().project.sketch.layer_keys.clone();
    assert_eq!(keys.len(), 1, "{}", h.last_message());
    assert_eq!(
        (keys[0].front.as_str(), keys[0].behind.as_str()),
        ("backLegL", "body")
    );
    let span = (keys[0].to - keys[0].from).rem_euclid(cycle_ms / 1000.0);
    assert!(
        (span - 0.25 * cycle_ms / 1000.0).abs() < 0.02,
        "a quarter of the loop: {span}"
    );
    let marks = h.editor.motion_state().layers;
    assert_eq!(marks.len(), 1);
    assert_eq!(marks[0].front, "backLegL");
    // Played through a whole loop: worker z is told the turned order (backLegL = 0 in front of
    // body = 2), then the drawn order again.
    h.layer_orders.clear();
    for _ in 0..(cycle_ms / 20.0).ceil() as usize + 20 {
        h.now += 20.0;
        h.input(Input::Frame);
        h.solve(1);
    }
    let turned = h
        .layer_orders
        .iter()
        .filter(|o| o.len() == 3 && o[0] == 0.0 && o[1] == 2.0)
        .count();
    assert!(
        turned >= 3,
        "the turned order was sent while in the span: {:?}",
        h.layer_orders
    );
    assert!(
        h.layer_orders
            .iter()
            .any(|o| o.len() == 3 && o[2] > 0.0 && o[2] < 1.0),
        "the switch is blended (slack between 0 and 1)"
    );
    assert!(
        h.layer_orders.iter().any(|o| o.is_empty()),
        "and back to the drawn order"
    );
    // Dragging its end along the loop bar is one undo step.
    let before = h.editor.document().project.sketch.layer_keys[0].clone();
    for (k, end) in [(0.9, false), (0.95, true)] {
        h.input(Input::LayerKeyTime {
            index: 0,
            from: None,
            to: Some(k),
            end,
        });
    }
    let moved = h.editor.document().project.sketch.layer_keys[0].clone();
    assert_eq!(moved.from, before.from);
    assert!(
        (moved.to - 0.95 * cycle_ms / 1000.0).abs() < 0.02,
        "{moved:?}"
    );
    h.undo();
    assert_eq!(h.editor.document().project.sketch.layer_keys[0], before);
    // Deleted from the loop bar; undo brings it back.
    h.input(Input::DeleteLayerKey { index: 0 });
    assert!(h.editor.document().project.sketch.layer_keys.is_empty());
    h.undo();
    assert_eq!(h.editor.document().project.sketch.layer_keys.len(), 1);
    // Saved with the project.
    assert!(h.json().contains("\"layer_keys\""), "{}", h.json());
    // Outside Animate, Shift+PgUp still moves the selected part a layer nearer.
    h.key("1");
    h.tap(p(360.0, 580.0));
    let order = h.part_names();
    h.key_with("PageUp", shift);
    assert_ne!(h.part_names(), order, "a layer nearer in Draw mode");
}
