//! Per-part stiffness (`parts[].stiffness`): a stiff part keeps its shape under the same pull
//! where a soft one bends, in the solver and in `mm export`; the field survives the sketch
//! format, projects and share links, files without it stay byte-identical, and bad values get
//! the format's message.

mod common;

use common::*;
use glam::{DVec2, DVec3};
use monster_mash::clock::NoClock;
use monster_mash::formats::obj::read_obj;
use monster_mash::formats::project::{self, Project};
use monster_mash::formats::share_link::{self, ShareOptions};
use monster_mash::mesh::Model;
use monster_mash::reconstruct::{reconstruct, ReconstructParams};
use monster_mash::sketch::format::{self, FormatError};
use monster_mash::sketch::{PinSpec, Sketch};
use monster_mash::solver::pins::{bind, pick_grid, targets};
use monster_mash::solver::{ArapL, Budget, SolverParams};

/// A body with a leg hanging from it (the leg in front, part 1).
fn body_and_leg(leg_stiffness: f64) -> Sketch {
    let mut leg = part("leg", limb(DVec2::new(470.0, 480.0), 50.0, 170.0));
    leg.stiffness = leg_stiffness;
    sketch(vec![
        part(
            "body",
            ellipse(DVec2::new(500.0, 400.0), DVec2::new(170.0, 110.0), 160),
        ),
        leg,
    ])
}

/// Σ over the part's edges of (|d| − |d₀|)² / Σ |d₀|² in xy: 0 for a rigid motion in the
/// picture plane, growing as the part bends or stretches.
fn distortion(rest: &Model, posed: &[DVec3], part: u32) -> f64 {
    distortion_away(rest, posed, part, None)
}

/// [`distortion`] without the edges within `away.1` px of `away.0` (rest xy): a pin moves its
/// triangle without turning it, so the part must shear round it however stiff it is.
fn distortion_away(rest: &Model, posed: &[DVec3], part: u32, away: Option<(DVec2, f64)>) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    let near = |v: usize| away.is_some_and(|(c, r)| rest.positions[v].truncate().distance(c) < r);
    for f in &rest.faces {
        for k in 0..3 {
            let (i, j) = (f[k] as usize, f[(k + 1) % 3] as usize);
            if rest.vertex_part[i] != part || rest.vertex_part[j] != part || near(i) || near(j) {
                continue;
            }
            let d0 = (rest.positions[i] - rest.positions[j]).truncate().length();
            let d = (posed[i] - posed[j]).truncate().length();
            num += (d - d0).powi(2);
            den += d0 * d0;
        }
    }
    num / den
}

const FOOT: DVec2 = DVec2::new(495.0, 630.0);
const PIN_SHEAR_PX: f64 = 30.0;

/// The leg's distortion after its foot is pulled sideways with the body held at its middle.
fn pulled_leg(leg_stiffness: f64) -> (f64, f64, Vec<DVec3>) {
    let s = body_and_leg(leg_stiffness);
    let rest = reconstruct(&s, &ReconstructParams::with_density(12.0), &NoClock)
        .expect("models")
        .model;
    let mut solver = ArapL::new(rest.clone(), SolverParams::default()).unwrap();
    let grid = pick_grid(&rest);
    let foot = bind(&rest, &grid, &PinSpec::at(FOOT)).expect("on the foot");
    let hold = bind(&rest, &grid, &PinSpec::at(DVec2::new(500.0, 360.0))).expect("on the body");
    let (t, _) = targets(
        &rest,
        &[(foot, Some(DVec2::new(640.0, 600.0))), (hold, None)],
    );
    solver.set_pins(&t).unwrap();
    for _ in 0..300 {
        solver
            .step(
                Budget {
                    ms: f64::INFINITY,
                    iterations: None,
                },
                &NoClock,
            )
            .unwrap();
    }
    let posed = solver.positions();
    assert!(posed.iter().all(|p| p.is_finite()));
    (
        distortion_away(&rest, &posed, 1, Some((FOOT, PIN_SHEAR_PX))),
        distortion(&rest, &posed, 0),
        posed,
    )
}

#[test]
fn a_stiff_part_bends_less_under_the_same_pull_and_the_rest_takes_it() {
    let (soft_leg, soft_body, soft) = pulled_leg(1.0);
    let (stiff_leg, stiff_body, stiff) = pulled_leg(10.0);
    let (softer_leg, _, _) = pulled_leg(0.1);
    eprintln!(
        "leg distortion {softer_leg:.3e} at 0.1, {soft_leg:.3e} at 1, {stiff_leg:.3e} at 10; \
         body {soft_body:.3e} → {stiff_body:.3e}"
    );
    assert!(soft_leg > 1e-4, "the pull bends the soft leg ({soft_leg})");
    // Measured (density 12 px): 2.9e-4 at 1, 1.27e-4 at 10 (2.3× less), 3.3e-3 at 0.1 (11×
    // more). What is left at 10 is mostly where the leg meets the held body.
    assert!(
        stiff_leg < soft_leg / 2.0,
        "stiffness 10 keeps the leg's shape: distortion {stiff_leg} against {soft_leg} at 1"
    );
    assert!(
        softer_leg > soft_leg * 4.0,
        "stiffness 0.1 lets it bend: distortion {softer_leg} against {soft_leg} at 1"
    );
    assert!(
        stiff_body > soft_body,
        "the body takes up what the leg does not ({stiff_body} against {soft_body})"
    );
    let moved = soft
        .iter()
        .zip(&stiff)
        .map(|(a, b)| a.distance(*b))
        .fold(0.0, f64::max);
    assert!(moved > 1.0, "the poses differ ({moved} px)");
}

#[test]
fn stiffness_round_trips_and_files_without_it_stay_as_they_were() {
    // Default: the field is not written, and a file without it reads back byte-identical.
    let plain = format::to_json(&body_and_leg(1.0));
    assert!(!plain.contains("stiffness"));
    assert_eq!(format::to_json(&format::parse(&plain).unwrap()), plain);
    assert_eq!(
        format::to_json(&quadruped()),
        format::to_json(&format::parse(QUADRUPED).unwrap())
    );
    // Set: sketch format, project file and share link keep it.
    let s = body_and_leg(7.5);
    let text = format::to_json(&s);
    assert!(text.contains("\"stiffness\":7.5"), "{text}");
    let back = format::parse(&text).unwrap();
    assert_eq!(back.parts[1].stiffness, 7.5);
    assert_eq!(back.parts[0].stiffness, 1.0);
    assert_eq!(format::to_json(&back), text);
    let p = Project::from_sketch(s.clone());
    let (opened, _) = project::open(&project::save(&p).unwrap()).unwrap();
    assert_eq!(opened.sketch.parts[1].stiffness, 7.5);
    let link = share_link::encode(&p, ShareOptions::default()).unwrap();
    let (shared, _) = share_link::decode(&link.fragment).unwrap();
    assert_eq!(shared.sketch.parts[1].stiffness, 7.5);
    assert_eq!(shared.sketch.parts[0].stiffness, 1.0);
    assert_eq!(
        share_link::encode(&shared, ShareOptions::default())
            .unwrap()
            .fragment,
        link.fragment,
        "a decoded link encodes to itself"
    );
    // A link at stiffness 1 is the link this build made before the field existed: no byte
    // more than the one without it.
    let one = share_link::encode(
        &Project::from_sketch(body_and_leg(1.0)),
        ShareOptions::default(),
    )
    .unwrap();
    assert!(one.fragment.len() < link.fragment.len());
}

#[test]
fn a_bad_stiffness_gets_the_formats_message() {
    let with = |k: &str| {
        format!(
            r#"{{"format":"monster-mash-sketch","version":1,"parts":[{{"points":[[0,0],[100,0],[100,100],[0,100]],"stiffness":{k}}}]}}"#
        )
    };
    match format::parse(&with("1e999")) {
        Err(FormatError::NonFinite(at)) => {
            assert!(at.contains("stiffness") || at.contains("large"))
        }
        other => panic!("{other:?}"),
    }
    let e = format::parse(&with("\"stiff\"")).unwrap_err();
    assert!(matches!(e, FormatError::Parse(_)), "{e}");
    // Out of range: brought in, with a note naming the part and the range.
    for (k, kept) in [("50", 10.0), ("0.001", 0.1), ("-3", 0.1)] {
        let (s, notes) = format::parse_with_notes(&with(k)).unwrap();
        assert_eq!(s.parts[0].stiffness, kept, "{k}");
        assert!(
            notes
                .iter()
                .any(|n| n.contains("stiffness") && n.contains("0.1–10")),
            "{notes:?}"
        );
    }
    // A project holding a stiffness that is not a number cannot be written or shared.
    let mut s = body_and_leg(1.0);
    s.parts[1].stiffness = f64::NAN;
    let p = Project::from_sketch(s);
    assert_eq!(p.non_finite().as_deref(), Some("parts[1].stiffness"));
    assert!(share_link::encode(&p, ShareOptions::default()).is_err());
}

#[test]
fn mm_export_honours_a_stiff_part() {
    let dir = std::env::temp_dir().join(format!("mm-stiffness-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let walk = format::parse(QUADRUPED_WALK).unwrap();
    let head = walk
        .parts
        .iter()
        .position(|p| p.name == "head")
        .expect("the walk has a head") as u32;
    let mut stiff = walk.clone();
    stiff.parts[head as usize].stiffness = 10.0;
    let export = |s: &Sketch, name: &str| -> Vec<DVec3> {
        let input = dir.join(format!("{name}.json"));
        std::fs::write(&input, format::to_json(s)).unwrap();
        let out = dir.join(format!("{name}.obj"));
        let (code, _, stderr) = mm(&[
            "export",
            input.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--time",
            "0.4",
            "--density",
            "30",
            "--space",
            "canvas",
        ]);
        assert_eq!(code, 0, "{stderr}");
        read_obj(&std::fs::read_to_string(&out).unwrap()).0
    };
    let (soft_pose, stiff_pose) = (export(&walk, "soft"), export(&stiff, "stiff"));
    let rest = reconstruct(&walk, &ReconstructParams::with_density(30.0), &NoClock)
        .unwrap()
        .model;
    assert_eq!(soft_pose.len(), rest.vertex_count());
    assert_eq!(stiff_pose.len(), rest.vertex_count());
    let (soft_d, stiff_d) = (
        distortion(&rest, &soft_pose, head),
        distortion(&rest, &stiff_pose, head),
    );
    eprintln!("head distortion in the export: {soft_d:.3e} at 1, {stiff_d:.3e} at 10");
    assert!(
        stiff_d < soft_d / 2.0,
        "the stiff head keeps its shape in the export: {stiff_d} against {soft_d}"
    );
}
