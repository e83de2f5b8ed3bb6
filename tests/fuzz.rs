//! Reliability: thousands of generated characters and every kind of hostile file end in a
//! clean model (or, for hostile files, a clear message) — never a panic, a missing body, an
//! open or non-manifold surface, or NaN. Bounded cost: sketches beyond the limits are refused
//! or modelled coarser, within the vertex budget. (Timings are measured by `mm fuzz`, never
//! asserted here.)

use glam::DVec2;
use monster_mash::clock::NoClock;
use monster_mash::fuzz::{characters::character, check_file, check_sketch, hostile, Outcome};
use monster_mash::reconstruct::{reconstruct, ReconstructError, ReconstructParams};
use monster_mash::sketch::{format, limits, PartStroke, Sketch};

/// Models characters `seeds` and returns how many gave warnings; panics on any failure.
fn characters_model(seeds: std::ops::Range<u64>, params: &ReconstructParams) -> usize {
    let mut warned = 0;
    for seed in seeds {
        let c = character(seed);
        match check_sketch(&c.sketch, params, Some(c.body), &NoClock) {
            Outcome::Model => {}
            Outcome::Warnings(_) => warned += 1,
            other => panic!("character {seed}: {other:?}"),
        }
    }
    warned
}

/// 2,000 characters at a low density (every length of the pipeline ×4: a quarter-size
/// character, ~1,000 vertices), in four tests so they run side by side.
fn low_density() -> ReconstructParams {
    ReconstructParams::default().scaled(4.0)
}

#[test]
fn generated_characters_0_to_500_model_cleanly() {
    characters_model(0..500, &low_density());
}

#[test]
fn generated_characters_500_to_1000_model_cleanly() {
    characters_model(500..1000, &low_density());
}

#[test]
fn generated_characters_1000_to_1500_model_cleanly() {
    characters_model(1000..1500, &low_density());
}

#[test]
fn generated_characters_1500_to_2000_model_cleanly() {
    characters_model(1500..2000, &low_density());
}

#[test]
fn generated_characters_model_cleanly_at_the_default_density() {
    let warned = characters_model(5_000..5_080, &ReconstructParams::default());
    // Warnings are notes (an overshoot trimmed, a seam given up where two children touch),
    // not failures; still, most characters draw none.
    assert!(warned < 60, "{warned} of 80 characters warned");
}

#[test]
fn a_body_whose_loops_touch_keeps_its_largest_loop_instead_of_going_missing() {
    // Character 2317's body, drawn by hand-like jitter, crosses itself into two loops that
    // meet along a stretch drawn twice. It used to be skipped whole (and the character with
    // it: the body is missing); now its largest loop is kept, with a note.
    let rec = body_kept_with_a_note(2317, "largest loop was kept");
    let body = rec
        .model
        .parts
        .iter()
        .position(|p| p.name == "body")
        .expect("the body is in the model");
    let body_vertices = rec
        .model
        .vertex_part
        .iter()
        .filter(|&&p| p as usize == body)
        .count();
    assert!(body_vertices > 500, "the body has {body_vertices} vertices");
}

#[test]
fn bodies_that_run_back_over_themselves_keep_their_simple_pieces() {
    // `mm fuzz --count 100000 --seed 200000` found these 11 characters' bodies skipped whole
    // ("it runs back along itself and could not be separated": after the pinches were cut, two
    // pieces still lay across each other), and the character failed with its body missing. The
    // simple pieces, largest first, are kept now, with a note naming the part.
    for seed in [
        200045, 218532, 227255, 242294, 247389, 264414, 273726, 280721, 286499, 294538, 297223,
    ] {
        body_kept_with_a_note(seed, "runs back along itself");
    }
}

/// Character `seed` at the default density models with warnings (its body kept), one of them
/// on the body and containing `note`; returns the reconstruction.
fn body_kept_with_a_note(seed: u64, note: &str) -> monster_mash::reconstruct::Reconstruction {
    let c = character(seed);
    let params = ReconstructParams::default();
    match check_sketch(&c.sketch, &params, Some(c.body), &NoClock) {
        Outcome::Warnings(_) => {}
        other => panic!("character {seed}: {other:?}"),
    }
    let rec = reconstruct(&c.sketch, &params, &NoClock).expect("models");
    assert!(
        rec.warnings
            .iter()
            .any(|w| w.part == "body" && w.message.contains(note)),
        "character {seed}: {:?}",
        rec.warnings
    );
    rec
}

#[test]
fn the_generator_draws_what_it_promises() {
    let mut parts = 0;
    let (mut open, mut small, mut thin_or_tail, mut behind) = (0, 0, 0, 0);
    for seed in 0..200 {
        let c = character(seed);
        let s = &c.sketch;
        assert!((3..=13).contains(&s.parts.len()), "{}", s.parts.len());
        assert_eq!(s.parts[c.body].name, "body");
        behind += c.body;
        assert_eq!(character(seed).sketch, c.sketch, "deterministic");
        for p in &s.parts {
            parts += 1;
            let (lo, hi) = monster_mash::geometry::polygon::bounds(p.points.iter().copied());
            let first_last = p.points[0].distance(p.points[p.points.len() - 1]);
            open += usize::from(first_last > 4.0);
            small += usize::from(p.name.starts_with("sliver") && (hi - lo).max_element() <= 60.0);
            thin_or_tail += usize::from(p.name.starts_with("thin") || p.name.starts_with("tail"));
        }
    }
    assert!(open > parts / 3, "open strokes: {open} of {parts}");
    assert!(small > parts / 20, "slivers: {small} of {parts}");
    assert!(
        thin_or_tail > parts / 20,
        "thin parts and tails: {thin_or_tail} of {parts}"
    );
    assert!(behind > 50, "parts drawn behind the body: {behind}");
}

#[test]
fn hostile_files_end_in_a_model_or_a_message() {
    for (k, kind) in hostile::KINDS.iter().enumerate() {
        for round in 0..2u64 {
            let seed = k as u64 + round * hostile::KINDS.len() as u64;
            let text = hostile::file_of_kind(kind, seed);
            match check_file(&text, &ReconstructParams::default(), &NoClock) {
                Outcome::Failure(why) => panic!("{kind} (seed {seed}): {why}"),
                Outcome::Message(m) => assert!(m.len() > 10, "{kind}: {m}"),
                Outcome::Model | Outcome::Warnings(_) => {}
            }
        }
    }
}

fn circle(c: DVec2, r: f64, n: usize) -> Vec<DVec2> {
    (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            c + r * DVec2::new(a.cos(), a.sin())
        })
        .collect()
}

fn one_part(points: Vec<DVec2>) -> Sketch {
    Sketch {
        canvas: DVec2::new(1000.0, 800.0),
        parts: vec![PartStroke::new("p", points)],
        pins: Vec::new(),
        loop_s: None,
        layer_keys: Vec::new(),
    }
}

#[test]
fn far_away_points_are_refused_with_the_offending_point_named() {
    for (c, r) in [(DVec2::splat(1e12), 50.0), (DVec2::new(500.0, 400.0), 1e6)] {
        let s = one_part(circle(c, r, 64));
        match reconstruct(&s, &ReconstructParams::default(), &NoClock) {
            Err(ReconstructError::Limits(e)) => {
                let m = e.to_string();
                assert!(
                    m.contains("point 0 of part 0") && m.contains("±1000000 px"),
                    "{m}"
                );
            }
            other => panic!("expected a refusal, got {:?}", other.map(|r| r.warnings)),
        }
        // The same from a file: refused at parse time.
        let e = format::parse(&format::to_json(&s)).unwrap_err().to_string();
        assert!(e.contains("±1000000 px"), "{e}");
    }
}

#[test]
fn very_large_parts_are_modelled_coarser_within_the_vertex_budget() {
    for r in [5_000.0, 400_000.0] {
        let s = one_part(circle(DVec2::ZERO, r, 2_000));
        let rec = reconstruct(&s, &ReconstructParams::default(), &NoClock).unwrap();
        let n = rec.model.vertex_count();
        assert!(n <= limits::VERTEX_BUDGET, "{n} vertices for radius {r}");
        assert!(n > limits::VERTEX_BUDGET / 4, "not needlessly coarse: {n}");
        assert_eq!(rec.warnings.len(), 1, "{:?}", rec.warnings);
        assert!(rec.warnings[0].message.contains("coarser density"));
        let topo = monster_mash::mesh::topology::analyze(n, &rec.model.faces);
        assert!(topo.is_clean() && topo.components == 1, "{topo:?}");
        // Still the right shape: the volume of the inflated disk, 2·0.707·(2/3)πR³, within 3 %.
        let expect = 2.0 * 0.5f64.sqrt() * 2.0 / 3.0 * std::f64::consts::PI * r * r * r;
        let v = rec.model.volume();
        assert!((v / expect - 1.0).abs() < 0.03, "volume {v} vs {expect}");
    }
    // An ordinary drawing is not touched.
    let rec = reconstruct(
        &one_part(circle(DVec2::new(500.0, 400.0), 300.0, 400)),
        &ReconstructParams::default(),
        &NoClock,
    )
    .unwrap();
    assert!(rec.warnings.is_empty(), "{:?}", rec.warnings);
}

#[test]
fn counts_beyond_reason_are_refused() {
    let many = Sketch {
        canvas: DVec2::new(1000.0, 800.0),
        parts: (0..limits::MAX_PARTS + 1)
            .map(|i| PartStroke::new(format!("p{i}"), circle(DVec2::new(i as f64, 0.0), 5.0, 8)))
            .collect(),
        pins: Vec::new(),
        loop_s: None,
        layer_keys: Vec::new(),
    };
    let e = reconstruct(&many, &ReconstructParams::default(), &NoClock).unwrap_err();
    assert!(e.to_string().contains("257 parts"), "{e}");
    let long = one_part(circle(DVec2::ZERO, 100.0, limits::MAX_POINTS_PER_PART + 1));
    let e = reconstruct(&long, &ReconstructParams::default(), &NoClock).unwrap_err();
    assert!(e.to_string().contains("100001 points"), "{e}");
}

#[test]
fn out_of_range_inflation_is_brought_into_range_with_a_warning() {
    for (k, expect) in [
        (1e300, limits::INFLATION_RANGE.1),
        (1e-300, limits::INFLATION_RANGE.0),
    ] {
        let mut s = one_part(circle(DVec2::new(500.0, 400.0), 100.0, 80));
        s.parts[0].inflation = k;
        let rec = reconstruct(&s, &ReconstructParams::default(), &NoClock).unwrap();
        assert_eq!(rec.model.parts[0].inflation, expect);
        assert!(
            rec.warnings[0].message.contains("was brought to"),
            "{:?}",
            rec.warnings
        );
        assert!(rec.model.positions.iter().all(|p| p.is_finite()));
        assert!(rec.model.volume() > 0.0);
    }
}
