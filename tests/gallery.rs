//! The example gallery: every example builds into a clean model with no warnings, its pins bind
//! on the settled model, its motions are closed loops that the editor plays at once, and opening
//! one never loses the work open before.

mod common;

use common::{assert_clean, model};
use glam::DVec2;
use monster_mash::animation::played::validate_parents;
use monster_mash::animation::{keys, Played, Track};
use monster_mash::clock::NoClock;
use monster_mash::editor::gallery::{example_project, examples};
use monster_mash::editor::{Editor, Effect, Mode, Start};
use monster_mash::solver::pins::{bind, pick_grid};
use monster_mash::solver::{ArapL, SolverParams};

#[test]
fn the_gallery_has_at_least_four_titled_examples_with_distinct_keys() {
    let list = examples();
    assert!(list.len() >= 4, "{} examples", list.len());
    for (i, e) in list.iter().enumerate() {
        assert!(!e.title.is_empty() && !e.what.is_empty());
        assert!(list[..i]
            .iter()
            .all(|o| o.key != e.key && o.title != e.title));
        let p = example_project(i).expect("listed examples open");
        assert_eq!(p.title, e.title);
    }
    assert!(example_project(list.len()).is_none());
}

#[test]
fn every_example_builds_clean_with_no_warnings_and_its_pins_bind() {
    for (i, e) in examples().iter().enumerate() {
        let p = example_project(i).unwrap();
        let s = &p.sketch;
        let r = model(s);
        assert!(r.warnings.is_empty(), "{}: {:?}", e.key, r.warnings);
        assert_clean(&r.model, e.key);
        assert!(!s.pins.is_empty(), "{}: no pins", e.key);
        let mut solver = ArapL::new(r.model, SolverParams::default()).expect("solver");
        solver.settle(60, 0.01, &NoClock).expect("settles");
        let settled = solver.posed_model();
        let grid = pick_grid(&settled);
        for pin in &s.pins {
            let b = bind(&settled, &grid, pin);
            assert!(
                b.is_ok(),
                "{}: pin {:?} at {} does not bind: {:?}",
                e.key,
                pin.name,
                pin.at,
                b.err()
            );
        }
    }
}

/// The master cycle the editor plays example `i` with (s).
fn cycle_s(i: usize) -> f64 {
    let mut e = Editor::new(Start::Empty);
    e.open_example(i, 0.0);
    e.motion_state().cycle_ms.expect("the example has a loop") / 1000.0
}

#[test]
fn every_example_motion_is_a_closed_loop_with_no_seam() {
    for (i, e) in examples().iter().enumerate() {
        let p = example_project(i).unwrap();
        let pins = &p.sketch.pins;
        validate_parents(pins).expect("parents name other pins, with no loop");
        let tracks: Vec<Option<Track>> = pins.iter().map(|p| p.motion.clone()).collect();
        for t in tracks.iter().flatten() {
            t.validate().expect("a valid track");
        }
        let cycle_s = cycle_s(i);
        let played = Played {
            pins,
            tracks: &tracks,
            cycle_s,
            recording: &[],
        };
        for pin in pins {
            keys::validate(&pin.keys).expect("valid keys");
            assert!(
                pin.keys.iter().all(|k| k.t < cycle_s),
                "{} {:?}: a key past the loop's end ({cycle_s} s)",
                e.key,
                pin.name
            );
        }
        // What each pin plays over one loop, a sample a 60th of a second: recorded, keyed or
        // carried by a parent alike.
        let n = (cycle_s * 60.0).round() as usize;
        assert!(n >= 30, "{}: a loop of {n} samples", e.key);
        let animated: Vec<usize> = (0..pins.len()).filter(|&k| played.is_animated(k)).collect();
        assert!(
            animated.len() >= 2,
            "{}: {} moving pins",
            e.key,
            animated.len()
        );
        for k in animated {
            let pin = &pins[k];
            let s: Vec<DVec2> = (0..n)
                .map(|j| {
                    played
                        .at(k, j as f64 / n as f64)
                        .expect("an animated pin plays")
                })
                .collect();
            assert!(s.iter().all(|q| q.is_finite()));
            let steps: Vec<f64> = (0..n).map(|j| s[j].distance(s[(j + 1) % n])).collect();
            let seam = steps[n - 1];
            let largest_inside = steps[..n - 1].iter().copied().fold(0.0, f64::max);
            assert!(
                seam <= 1.5 * largest_inside + 0.15,
                "{} {:?}: the loop jumps {seam} px at its seam (steps inside ≤ {largest_inside})",
                e.key,
                pin.name
            );
            // It moves, and starts where the pin is bound (so nothing jumps at the first frame).
            assert!(
                largest_inside > 0.2,
                "{}: {:?} does not move",
                e.key,
                pin.name
            );
            let first = s[0].distance(pin.at);
            assert!(
                first < 40.0,
                "{} {:?}: starts {first} px off",
                e.key,
                pin.name
            );
        }
    }
}

/// Between them the examples show what the editor can do beyond recorded motion: keys, motion
/// parenting, breathing, stiffness, and parts drawn both behind and in front.
#[test]
fn the_examples_between_them_use_keys_parents_breathing_and_stiffness() {
    let sketches: Vec<_> = (0..examples().len())
        .map(|i| example_project(i).unwrap().sketch)
        .collect();
    let pins = || sketches.iter().flat_map(|s| &s.pins);
    let parts = || sketches.iter().flat_map(|s| &s.parts);
    assert!(
        sketches.iter().any(|s| !s.pins.is_empty()
            && s.pins
                .iter()
                .all(|p| p.motion.is_none() && !p.keys.is_empty())),
        "one example plays from keys alone"
    );
    assert!(pins().any(|p| p.parent.is_some() && p.motion.is_some()));
    assert!(pins().any(|p| p.parent.is_some() && !p.keys.is_empty()));
    assert!(parts().any(|p| p.breathing.is_some_and(|b| b.amplitude > 0.05)));
    assert!(parts().any(|p| p.stiffness > 2.0));
    assert_eq!(examples().len(), 8, "the reference ships eight");
}

#[test]
fn opening_an_example_plays_it_in_a_new_project_and_undo_brings_the_old_work_back() {
    let mut e = Editor::new(Start::Example);
    let before = e.document_json();
    for i in 0..examples().len() {
        let effects = e.open_example(i, 1000.0 + i as f64);
        assert!(
            effects
                .iter()
                .any(|x| matches!(x, Effect::Autosave { fresh: true })),
            "a new stored project"
        );
        assert!(
            !effects
                .iter()
                .any(|x| matches!(x, Effect::Autosave { fresh: false })),
            "the work before keeps its own entry"
        );
        assert!(effects.iter().any(|x| matches!(x, Effect::Build { .. })));
        assert_eq!(e.mode(), Mode::Animate);
        let m = e.motion_state();
        assert!(m.playing, "{i}: plays at once");
        assert!(
            m.cycle_ms.is_some_and(|c| c > 500.0),
            "{i}: {:?}",
            m.cycle_ms
        );
        assert_eq!(e.project().title, examples()[i].title);
        assert!(e.last_error().is_none(), "{:?}", e.last_error());
    }
    for _ in 0..examples().len() {
        e.handle(
            monster_mash::editor::Input::Command(monster_mash::editor::Command::Undo),
            2000.0,
        );
    }
    assert_eq!(e.document_json(), before, "undo gives the work back");
}

#[test]
fn an_example_past_the_end_changes_nothing_and_says_so() {
    let mut e = Editor::new(Start::Example);
    let before = e.document_json();
    let effects = e.open_example(99, 10.0);
    assert_eq!(e.document_json(), before);
    assert!(effects
        .iter()
        .any(|x| matches!(x, Effect::Message { text, .. } if text.contains("no example 99"))));
}
