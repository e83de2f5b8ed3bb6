//! The modeling core, checked by properties: topology, analytic shape, symmetry, scale,
//! silhouette, and robustness to bad and random input.

mod common;

use common::*;
use glam::DVec2;
use monster_mash::clock::NoClock;
use monster_mash::mesh::topology::analyze;
use monster_mash::mesh::VertexRole;
use monster_mash::reconstruct::{reconstruct, ReconstructError, ReconstructParams};
use monster_mash::sketch::{format, Side};

#[test]
fn quadruped_is_one_closed_genus_zero_surface_at_reference_density() {
    let rec = model(&quadruped());
    let m = &rec.model;
    let topo = analyze(m.vertex_count(), &m.faces);
    assert_eq!(topo.components, 1, "{topo:?}");
    assert_eq!(topo.euler_characteristic, 2, "{topo:?}");
    assert_eq!(topo.boundary_edges, 0);
    assert_eq!(topo.nonmanifold_edges, 0);
    assert_eq!(topo.nonmanifold_vertices, 0);
    assert!(
        (6000..=7500).contains(&m.vertex_count()),
        "{} vertices",
        m.vertex_count()
    );
    assert!(m.volume() > 0.0);
    assert!(rec.warnings.is_empty(), "{:?}", rec.warnings);
    assert_clean(m, "quadruped");
    // Five open parts stitched to the body; the head is one of them.
    assert_eq!(m.seams.len(), 5);
    assert!(m.attachments.is_empty());
    // Every part has both surfaces.
    for (i, p) in m.parts.iter().enumerate() {
        for side in [Side::Front, Side::Back] {
            assert!(m.surface_index(i, side).is_some(), "{} {side:?}", p.name);
        }
    }
}

/// The wasm test compares the browser build against these same figures.
#[test]
fn quadruped_matches_the_recorded_mesh_figures() {
    let expected: serde_json::Value =
        serde_json::from_str(include_str!("fixtures/quadruped-mesh.json")).unwrap();
    let m = model(&quadruped()).model;
    assert_eq!(
        m.vertex_count() as u64,
        expected["vertices"].as_u64().unwrap()
    );
    assert_eq!(m.faces.len() as u64, expected["faces"].as_u64().unwrap());
    let e = expected["volume_px3"].as_f64().unwrap();
    assert!((m.volume() - e).abs() / e < 1e-9, "{} vs {e}", m.volume());
}

#[test]
fn quadruped_front_silhouette_matches_the_drawing() {
    let s = quadruped();
    let m = model(&s).model;
    let r = Raster::front_view(&m, DVec2::ZERO, 1000, 800);
    let drawn = drawn_union(&s, DVec2::ZERO, 1000, 800);
    let score = iou(&r.covered(), &drawn);
    assert!(score >= 0.98, "IoU {score}");
}

#[test]
fn front_surfaces_face_the_viewer_and_backs_face_away() {
    let m = model(&quadruped()).model;
    let (mut front_down, mut back_up) = (0usize, 0usize);
    let mut counts = [0usize; 2];
    for (f, &s) in m.faces.iter().zip(&m.face_surface) {
        let [a, b, c] = f.map(|i| m.positions[i as usize]);
        let nz = (b - a).cross(c - a).z;
        match m.surfaces[s as usize].side {
            Side::Front => {
                counts[0] += 1;
                front_down += usize::from(nz < 0.0);
            }
            Side::Back => {
                counts[1] += 1;
                back_up += usize::from(nz > 0.0);
            }
        }
    }
    // Model space has z into the screen: front normals point to −z.
    assert_eq!(front_down, counts[0]);
    assert_eq!(back_up, counts[1]);
}

fn blob() -> monster_mash::sketch::Sketch {
    sketch(vec![part(
        "blob",
        ellipse(DVec2::new(500.0, 400.0), DVec2::new(180.0, 120.0), 240),
    )])
}

fn blob_with_legs() -> monster_mash::sketch::Sketch {
    let body = ellipse(DVec2::new(500.0, 350.0), DVec2::new(200.0, 110.0), 300);
    sketch(vec![
        part("farLeg", limb(DVec2::new(380.0, 380.0), 50.0, 200.0)),
        part("body", body),
        part("nearLeg", limb(DVec2::new(560.0, 390.0), 50.0, 200.0)),
    ])
}

fn own_sketches() -> Vec<(&'static str, monster_mash::sketch::Sketch)> {
    let overlapping = sketch(vec![
        part(
            "a",
            ellipse(DVec2::new(400.0, 400.0), DVec2::new(150.0, 100.0), 200),
        ),
        part(
            "b",
            ellipse(DVec2::new(520.0, 420.0), DVec2::new(120.0, 140.0), 200),
        ),
        part(
            "eye",
            ellipse(DVec2::new(380.0, 380.0), DVec2::new(20.0, 20.0), 40),
        ),
    ]);
    // A figure eight: one stroke crossing itself once in the middle.
    let eight: Vec<DVec2> = (0..400)
        .map(|i| {
            let t = i as f64 / 400.0 * std::f64::consts::TAU;
            DVec2::new(500.0 + 200.0 * t.sin(), 400.0 + 120.0 * (2.0 * t).sin())
        })
        .collect();
    // A circle whose end runs on past its start and crosses the start's tail.
    let overshoot: Vec<DVec2> = (0..=400)
        .map(|i| {
            let deg = -20.0 + i as f64;
            let dr = if deg < 20.0 {
                10.0 - 15.0 * (deg + 20.0) / 40.0
            } else if deg < 60.0 {
                -5.0 + 5.0 * (deg - 20.0) / 40.0
            } else {
                0.0
            };
            let t = deg.to_radians();
            DVec2::new(
                500.0 + (120.0 + dr) * t.cos(),
                400.0 + (120.0 + dr) * t.sin(),
            )
        })
        .collect();
    let tiny = sketch(vec![
        part(
            "body",
            ellipse(DVec2::new(500.0, 400.0), DVec2::new(150.0, 100.0), 200),
        ),
        part(
            "tiny",
            ellipse(DVec2::new(800.0, 100.0), DVec2::new(5.0, 4.0), 12),
        ),
    ]);
    let off_canvas = sketch(vec![part(
        "offside",
        ellipse(DVec2::new(-40.0, 700.0), DVec2::new(150.0, 160.0), 200),
    )]);
    let ten = sketch(
        (0..10)
            .map(|i| {
                let c = DVec2::new(150.0 + 75.0 * i as f64, 300.0 + 40.0 * (i % 3) as f64);
                part(
                    &format!("p{i}"),
                    ellipse(c, DVec2::new(70.0, 90.0 - 4.0 * i as f64), 120),
                )
            })
            .collect(),
    );
    vec![
        ("blob", blob()),
        ("blob+legs", blob_with_legs()),
        ("quadruped", quadruped()),
        ("overlapping closed parts", overlapping),
        ("figure eight", sketch(vec![part("eight", eight)])),
        ("overshoot", sketch(vec![part("loop", overshoot)])),
        ("tiny part", tiny),
        ("off canvas", off_canvas),
        ("ten parts", ten),
    ]
}

#[test]
fn every_sketch_gives_closed_oriented_manifold_components() {
    for (name, s) in own_sketches() {
        let rec = model(&s);
        assert_clean(&rec.model, name);
    }
}

#[test]
fn legs_are_stitched_into_one_surface_with_the_body() {
    let rec = model(&blob_with_legs());
    let topo = analyze(rec.model.vertex_count(), &rec.model.faces);
    assert_eq!(topo.components, 1, "{topo:?}");
    assert_eq!(topo.euler_characteristic, 2);
    let m = &rec.model;
    // The near leg grows out of the body's front, the far leg out of its back.
    let by_child: Vec<_> = m
        .seams
        .iter()
        .map(|s| (m.parts[s.child].name.as_str(), s.side))
        .collect();
    assert!(by_child.contains(&("nearLeg", Side::Front)), "{by_child:?}");
    assert!(by_child.contains(&("farLeg", Side::Back)), "{by_child:?}");
}

#[test]
fn closed_part_lying_on_another_is_its_own_component_with_anchors() {
    let s = sketch(vec![
        part(
            "head",
            ellipse(DVec2::new(400.0, 400.0), DVec2::new(150.0, 120.0), 240),
        ),
        part(
            "eye",
            ellipse(DVec2::new(360.0, 370.0), DVec2::new(25.0, 20.0), 60),
        ),
    ]);
    let m = model(&s).model;
    let topo = analyze(m.vertex_count(), &m.faces);
    assert_eq!(topo.components, 2);
    assert_eq!(m.attachments.len(), 1);
    let a = &m.attachments[0];
    assert_eq!((a.part, a.host, a.host_side), (1, 0, Side::Front));
    let contour = (0..m.vertex_count())
        .filter(|&v| m.vertex_part[v] == 1 && m.vertex_role[v] == VertexRole::Contour)
        .count();
    assert_eq!(
        a.anchors.len(),
        contour,
        "every eye contour vertex is anchored"
    );
    for &(v, f, w) in &a.anchors {
        assert_eq!(
            m.face_surface[f as usize] as usize,
            m.surface_index(0, Side::Front).unwrap()
        );
        let tri = m.faces[f as usize].map(|i| m.positions[i as usize].truncate());
        let p = tri[0] * w[0] + tri[1] * w[1] + tri[2] * w[2];
        assert!(p.distance(m.positions[v as usize].truncate()) < 1e-6);
    }
}

#[test]
fn tiny_and_degenerate_parts_are_reported_and_the_rest_is_modelled() {
    let s = sketch(vec![
        part(
            "body",
            ellipse(DVec2::new(500.0, 400.0), DVec2::new(150.0, 100.0), 200),
        ),
        part("dot", vec![DVec2::new(10.0, 10.0), DVec2::new(10.0, 10.0)]),
        part(
            "line",
            vec![
                DVec2::new(0.0, 0.0),
                DVec2::new(50.0, 50.0),
                DVec2::new(100.0, 100.0),
            ],
        ),
        part(
            "speck",
            ellipse(DVec2::new(800.0, 100.0), DVec2::new(1.5, 1.5), 10),
        ),
    ]);
    let rec = model(&s);
    let names: Vec<_> = rec
        .warnings
        .iter()
        .map(|w| (w.index, w.part.as_str()))
        .collect();
    assert_eq!(names, vec![(1, "dot"), (2, "line"), (3, "speck")]);
    assert!(rec.warnings[0].message.contains("distinct point"));
    assert!(rec.warnings[1].message.contains("no area"));
    assert!(rec.warnings[2].message.contains("too small"));
    assert!(rec.model.vertex_part.iter().all(|&p| p == 0));
    assert_clean(&rec.model, "with degenerate parts");
}

#[test]
fn all_parts_degenerate_is_an_error_not_a_panic() {
    let s = sketch(vec![part("dot", vec![DVec2::ZERO; 5])]);
    match reconstruct(&s, &ReconstructParams::default(), &NoClock) {
        Err(ReconstructError::NothingToModel(w)) => assert_eq!(w.len(), 1),
        other => panic!("expected NothingToModel, got {other:?}"),
    }
    let empty = sketch(vec![]);
    assert!(reconstruct(&empty, &ReconstructParams::default(), &NoClock).is_err());
}

/// Disk of radius R: the front is −sqrt(c/4)·sqrt(R² − r²) (c = 2), and the whole pillow's
/// volume is 2 · 0.707 · (2/3)πR³.
fn disk_errors(edge: f64) -> (f64, f64) {
    let r0 = 150.0;
    let c = DVec2::new(500.0, 400.0);
    let s = sketch(vec![part("disk", ellipse(c, DVec2::splat(r0), 600))]);
    let rec = reconstruct(&s, &ReconstructParams::with_density(edge), &NoClock).unwrap();
    let m = rec.model;
    let k = (monster_mash::inflate::INFLATION_AMOUNT / 4.0).sqrt();
    let analytic_volume = 2.0 * k * 2.0 / 3.0 * std::f64::consts::PI * r0.powi(3);
    let vol_err = (m.volume() - analytic_volume).abs() / analytic_volume;
    let mut err = 0.0;
    let mut n = 0;
    for p in &m.positions {
        let r = p.truncate().distance(c);
        if r < 0.8 * r0 {
            let expect = k * (r0 * r0 - r * r).sqrt();
            err += (p.z.abs() - expect).abs() / (k * r0);
            n += 1;
        }
    }
    (vol_err, err / n as f64)
}

#[test]
fn disk_inflates_to_the_analytic_profile_and_converges() {
    let (vol_default, prof_default) = disk_errors(12.0);
    assert!(vol_default < 0.02, "volume error {vol_default}");
    assert!(prof_default < 0.02, "profile error {prof_default}");
    let (vol_coarse, _) = disk_errors(30.0);
    let (vol_fine, _) = disk_errors(6.0);
    assert!(
        vol_fine < vol_default && vol_default < vol_coarse,
        "volume error should fall with density: {vol_coarse} {vol_default} {vol_fine}"
    );
}

#[test]
fn mirrored_sketch_gives_mirrored_model() {
    let s = blob_with_legs();
    let mut mirrored = s.clone();
    for p in &mut mirrored.parts {
        for q in &mut p.points {
            q.x = 1000.0 - q.x;
        }
    }
    let a = model(&s).model;
    let b = model(&mirrored).model;
    let rel = (a.volume() - b.volume()).abs() / a.volume();
    assert!(rel < 0.005, "volumes differ by {rel}");
    let ra = Raster::front_view(&a, DVec2::ZERO, 1000, 800);
    let rb = Raster::front_view(&b, DVec2::ZERO, 1000, 800);
    let (mut diff, mut n) = (0.0, 0);
    for y in 0..800 {
        for x in 0..1000 {
            let (da, db) = (ra.depth[y * 1000 + x], rb.depth[y * 1000 + (999 - x)]);
            if da.is_finite() && db.is_finite() {
                diff += (da - db).abs();
                n += 1;
            }
        }
    }
    assert!(n > 10_000);
    assert!(
        diff / (n as f64) < 0.3,
        "mean depth difference {} px",
        diff / n as f64
    );
}

#[test]
fn scaling_the_sketch_scales_the_model() {
    let s = blob_with_legs();
    let base = ReconstructParams::default();
    let a = reconstruct(&s, &base, &NoClock).unwrap().model;
    for scale in [0.5, 2.0] {
        let b = reconstruct(&s.scaled(scale), &base.scaled(scale), &NoClock)
            .unwrap()
            .model;
        let vr = b.volume() / a.volume();
        assert!(
            (vr / scale.powi(3) - 1.0).abs() < 0.01,
            "volume ratio {vr} for {scale}"
        );
        let za = a.positions.iter().map(|p| p.z.abs()).fold(0.0, f64::max);
        let zb = b.positions.iter().map(|p| p.z.abs()).fold(0.0, f64::max);
        assert!(
            (zb / za / scale - 1.0).abs() < 0.01,
            "depth ratio {} for {scale}",
            zb / za
        );
    }
}

#[test]
fn inflation_factor_scales_thickness() {
    let mut s = blob();
    let a = model(&s).model;
    s.parts[0].inflation = 1.5;
    let b = model(&s).model;
    let za = a.positions.iter().map(|p| p.z.abs()).fold(0.0, f64::max);
    let zb = b.positions.iter().map(|p| p.z.abs()).fold(0.0, f64::max);
    assert!((zb / za - 1.5).abs() < 1e-6, "{za} {zb}");
}

#[test]
fn self_crossing_strokes_are_resolved_with_a_note() {
    for (name, s) in own_sketches() {
        if name == "figure eight" || name == "overshoot" {
            let rec = model(&s);
            assert!(
                rec.warnings
                    .iter()
                    .any(|w| w.message.contains("cross") || w.message.contains("overshot")),
                "{name}: {:?}",
                rec.warnings
            );
            let topo = analyze(rec.model.vertex_count(), &rec.model.faces);
            let expected = if name == "figure eight" { 2 } else { 1 };
            assert_eq!(topo.components, expected, "{name}");
        }
    }
}

#[test]
fn random_strokes_never_panic_and_always_give_clean_output() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    for case in 0..60 {
        let parts = 1 + (rng.next_u64() % 5) as usize;
        let mut ps = Vec::new();
        for k in 0..parts {
            let c = DVec2::new(rng.range(100.0, 900.0), rng.range(100.0, 700.0));
            let n = 3 + (rng.next_u64() % 60) as usize;
            let size = rng.range(2.0, 250.0);
            let wobble = rng.range(0.0, 1.5);
            let open = rng.range(0.0, 1.0);
            let pts: Vec<DVec2> = (0..n)
                .map(|i| {
                    let t = i as f64 / n as f64 * std::f64::consts::TAU * (1.0 - 0.5 * open);
                    let r = size * (1.0 + wobble * rng.range(-0.5, 0.5));
                    c + DVec2::new(r * t.cos(), r * t.sin())
                })
                .collect();
            ps.push(part(&format!("r{k}"), pts));
        }
        let s = sketch(ps);
        match reconstruct(&s, &ReconstructParams::default(), &NoClock) {
            Ok(rec) => {
                if std::env::var("MM_DUMP").is_ok() {
                    std::fs::write(format!("/tmp/case{case}.json"), format::to_json(&s)).unwrap();
                }
                assert_clean(&rec.model, &format!("random case {case}"))
            }
            Err(ReconstructError::NothingToModel(_)) => {}
            Err(e) => panic!("random case {case}: {e}"),
        }
    }
}

#[test]
fn bad_files_are_rejected_with_clear_messages() {
    let cases = [
        ("not json", "the sketch file could not be read"),
        (
            r#"{"format":"something-else","version":1,"parts":[]}"#,
            "not a Monster Mash sketch",
        ),
        (
            r#"{"format":"monster-mash-sketch","version":7,"parts":[]}"#,
            "version 7",
        ),
        (
            r#"{"format":"monster-mash-sketch","version":1,"parts":[{"points":[[1e999,0],[1,1],[0,1]]}]}"#,
            "non-finite",
        ),
        (
            r#"{"format":"monster-mash-sketch","version":1,"parts":[],"pins":[{"at":[1,2],"motion":{"samples":[],"offset":0,"order":0}}]}"#,
            "recorded motions are damaged (pin 0: a recorded motion has no samples)",
        ),
        (
            r#"{"format":"monster-mash-sketch","version":1,"parts":[{"points":"x"}]}"#,
            "could not be read",
        ),
    ];
    for (text, expect) in cases {
        let err = format::parse(text).expect_err(text).to_string();
        assert!(err.contains(expect), "{text}: {err}");
    }
}

#[test]
fn duplicate_part_names_are_made_unique_on_opening_and_said() {
    let text = r#"{"format":"monster-mash-sketch","version":1,"parts":[{"name":"a","points":[]},{"name":"a","points":[]},{"name":"a-2","points":[]}]}"#;
    let (s, notes) = format::parse_with_notes(text).unwrap();
    let names: Vec<&str> = s.parts.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["a", "a-3", "a-2"]);
    assert_eq!(notes.len(), 1, "{notes:?}");
    assert!(notes[0].contains("\"a-3\""), "{notes:?}");
}

#[test]
fn pressures_motions_and_pin_parts_round_trip() {
    let mut s = quadruped();
    let n = s.parts[5].points.len();
    s.parts[5].pressures = Some((0..n).map(|k| (k % 10) as f64 / 10.0).collect());
    s.pins[0].part = Some("body".into());
    let mut track = monster_mash::animation::Track::new(
        vec![glam::DVec2::new(1.5, 2.25), glam::DVec2::new(3.0, 4.0)],
        7,
    );
    track.offset = 1;
    track.speed_log2 = -2;
    s.pins[1].motion = Some(track);
    let text = format::to_json(&s);
    let back = format::parse(&text).unwrap();
    assert_eq!(s, back);
    assert_eq!(
        format::to_json(&back),
        text,
        "written byte for byte the same"
    );
    // Pressures that do not match the points are dropped with a note, not a refusal.
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["parts"][5]["pressures"] = serde_json::json!([0.5]);
    let (bad, notes) = format::parse_with_notes(&v.to_string()).unwrap();
    assert_eq!(bad.parts[5].pressures, None);
    assert!(notes[0].contains("pen pressures of part 5"), "{notes:?}");
}

#[test]
fn sketch_format_round_trips() {
    let s = quadruped();
    let back = format::parse(&format::to_json(&s)).unwrap();
    assert_eq!(s, back);
    assert_eq!(s.parts.len(), 6);
    assert_eq!(s.parts[2].name, "body");
    assert_eq!(s.pins.len(), 6);
}

/// A bird's head with a small beak whose stroke starts inside the head and runs back along its
/// own closing segment (a reduced case from a user's drawing, with a ball elsewhere). It used
/// to fail as a whole: "the linear system is singular".
#[test]
fn a_small_part_retracing_its_closing_segment_does_not_fail_the_model() {
    let s = format::parse(include_str!(
        "fixtures/regressions/small-part-singular.json"
    ))
    .unwrap();
    for parts in [vec![0, 1, 2], vec![1, 2]] {
        let mut t = s.clone();
        t.parts = parts.iter().map(|&i| s.parts[i].clone()).collect();
        let rec = model(&t);
        assert_clean(&rec.model, "head and beak");
        let modelled: std::collections::BTreeSet<u32> =
            rec.model.vertex_part.iter().copied().collect();
        assert_eq!(modelled.len(), parts.len(), "every part modelled");
        // The beak is stitched into the head (one component with it), not given up.
        let topo = analyze(rec.model.vertex_count(), &rec.model.faces);
        assert_eq!(topo.components, parts.len() - 1, "{topo:?}");
        assert_eq!(rec.model.seams.len(), 1);
        assert!(rec.warnings.is_empty(), "{:?}", rec.warnings);
        // No sliver left where the stroke ran back along itself: every triangle has a
        // sensible shape in the drawing plane.
        for f in &rec.model.faces {
            let [a, b, c] = f.map(|i| rec.model.positions[i as usize].truncate());
            let area = 0.5 * monster_mash::geometry::polygon::orient(a, b, c).abs();
            let longest = a.distance(b).max(b.distance(c)).max(c.distance(a));
            assert!(area > 1e-3 * longest * longest, "sliver {a} {b} {c}");
        }
    }
}

#[test]
fn strokes_that_retrace_or_pinch_themselves_are_separated() {
    use monster_mash::sketch::cleanup::{clean_stroke, CleanupParams};
    let params = CleanupParams::default();
    // A square drawn with a zero-width spike poking out of its top edge.
    let mut spike = vec![DVec2::new(100.0, 100.0), DVec2::new(150.0, 100.0)];
    spike.push(DVec2::new(150.0, 60.0));
    spike.push(DVec2::new(150.0001, 100.0));
    spike.extend([
        DVec2::new(200.0, 100.0),
        DVec2::new(200.0, 200.0),
        DVec2::new(100.0, 200.0),
    ]);
    let c = clean_stroke(&spike, &params).unwrap();
    assert_eq!(c.outline.loops.len(), 1);
    let (lo, _) = c.outline.bounds();
    // What is left of it after smoothing is a short wedge of real width.
    assert!(lo.y > 90.0, "the zero-width spike is cut off: {lo}");
    assert!(monster_mash::sketch::crossing::loops_are_simple(
        &c.outline.loops,
        0.4
    ));
    assert!(
        (c.outline.area() - 10_000.0).abs() < 300.0,
        "{}",
        c.outline.area()
    );
    // Two squares joined by a channel 0.1 px wide: two lobes, neither touching the other.
    let pinch: Vec<DVec2> = [
        (0.0, 0.0),
        (40.0, 0.0),
        (40.0, 19.95),
        (80.0, 19.95),
        (80.0, 0.0),
        (120.0, 0.0),
        (120.0, 40.0),
        (80.0, 40.0),
        (80.0, 20.05),
        (40.0, 20.05),
        (40.0, 40.0),
        (0.0, 40.0),
    ]
    .iter()
    .map(|&(x, y)| DVec2::new(x, y))
    .collect();
    let c = clean_stroke(&pinch, &params).unwrap();
    assert_eq!(c.outline.loops.len(), 2);
    assert!(
        (c.outline.area() - 3200.0).abs() < 100.0,
        "{}",
        c.outline.area()
    );
    assert!(monster_mash::sketch::crossing::loops_are_simple(
        &c.outline.loops,
        0.4
    ));
}

/// A stadium (a stroke of width `w` from `a` to `b` with round ends), drawn as a closed outline
/// with points about 1.5 px apart, as a pen would give them.
fn stadium(a: DVec2, b: DVec2, w: f64) -> Vec<DVec2> {
    let r = 0.5 * w;
    let d = (b - a).normalize();
    let n = d.perp();
    let mut pts = Vec::new();
    let side = ((b - a).length() / 1.5).ceil() as usize;
    for i in 0..side {
        pts.push(a.lerp(b, i as f64 / side as f64) - n * r);
    }
    let cap = ((std::f64::consts::PI * r / 1.5).ceil() as usize).max(4);
    for i in 0..cap {
        let t = -std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * i as f64 / cap as f64;
        pts.push(b + r * (d * t.cos() + n * t.sin()));
    }
    for i in 0..side {
        pts.push(b.lerp(a, i as f64 / side as f64) + n * r);
    }
    for i in 0..cap {
        let t = std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * i as f64 / cap as f64;
        pts.push(a + r * (d * t.cos() + n * t.sin()));
    }
    pts
}

/// A comb of thin strokes 6–8 px wide: some on their own, some as open strokes growing out of
/// a spine, some slanted.
fn thin_comb() -> monster_mash::sketch::Sketch {
    let mut parts = vec![part(
        "spine",
        stadium(DVec2::new(100.0, 100.0), DVec2::new(700.0, 100.0), 8.0),
    )];
    for i in 0..12 {
        let x = 130.0 + 45.0 * i as f64;
        let w = 6.0 + (i % 3) as f64;
        let slant = if i % 2 == 0 { 0.0 } else { 30.0 };
        parts.push(part(
            &format!("tooth{i}"),
            stadium(DVec2::new(x, 140.0), DVec2::new(x + slant, 300.0), w),
        ));
    }
    for i in 0..6 {
        // Open strokes starting and ending inside the spine: the closing segment merges.
        let x = 150.0 + 90.0 * i as f64;
        let w = 6.0 + (i % 3) as f64;
        let pts = limb(DVec2::new(x, 101.0), w, 60.0);
        parts.push(part(&format!("bristle{i}"), pts));
    }
    sketch(parts)
}

#[test]
fn thin_parts_keep_their_drawn_width() {
    let s = thin_comb();
    let rec = model(&s);
    assert_clean(&rec.model, "thin comb");
    assert!(rec.warnings.is_empty(), "{:?}", rec.warnings);
    assert_eq!(
        rec.model.seams.len(),
        6,
        "every bristle grows out of the spine"
    );
    let r = Raster::front_view(&rec.model, DVec2::ZERO, 800, 400);
    let drawn = drawn_union(&s, DVec2::ZERO, 800, 400);
    let score = iou(&r.covered(), &drawn);
    // The issue asks ≥ 0.97; the 1-2-1 smoothing this replaced gave 0.971 here, Taubin 0.983.
    assert!(score >= 0.98, "IoU {score}");
}

/// Settles a sketch's depth order (as `mm inflate` does) and returns the crease statistics of
/// the settled model, after checking it is still clean and the layering holds.
fn settled_creases(
    what: &str,
    s: &monster_mash::sketch::Sketch,
    density: f64,
) -> monster_mash::mesh::crease::CreaseReport {
    use monster_mash::solver::{ArapL, SolverParams};
    let rec = reconstruct(s, &ReconstructParams::with_density(density), &NoClock).unwrap();
    assert!(!rec.model.seams.is_empty(), "{what}: has joints");
    let mut solver = ArapL::new(rec.model, SolverParams::default()).unwrap();
    let (_, last) = solver.settle(60, 0.01, &NoClock).unwrap();
    assert!(last.max_violation < 1e-3, "{what}: {last:?}");
    let m = solver.posed_model();
    assert_clean(&m, what);
    monster_mash::mesh::crease::crease_report(&m)
}

/// Issue 9, "smooth joints": where a part grows out of its host, no triangle folds (the
/// dihedral angle stays well below 180°) and the 99th percentile stays low, after the depth
/// settle that pushes each part in front of (or behind) its host. Before the crotch at lip B
/// was rooted like a silhouette and the contour next to seam ends stopped being held in front
/// of the host's dimple, these were (settled p99 / max): quadruped 65.7° / 171.2°, example
/// 74.4° / 168.5°, half quadruped 104.2° / 154.4°.
#[test]
fn joints_are_not_creased_after_the_depth_settle() {
    let example = format::parse(include_str!("scenes/example/sketch.json")).unwrap();
    let half = format::parse(include_str!("scenes/quadruped-half/sketch.json")).unwrap();
    // Seam p99 bounds: with the seam ring twice as stiff as the rest (`seam_stiffness`)
    // 62.2° / 69.9° / 83.4°; at equal stiffness 91.7° / 98.5° / 116.4°. Later rules moved the
    // example's to 78.2°, and the crotch grading to 82.8° (the same two edges, where the
    // head's seam ends on the body; the other seam edges over 60° went from 4 to 2).
    for (what, s, density, p99_max, seam_p99_max) in [
        ("quadruped", quadruped(), 12.0, 58.0, 75.0),
        ("example", example, 20.0, 60.0, 86.0),
        ("quadruped-half", half, 20.0, 80.0, 95.0),
    ] {
        let c = settled_creases(what, &s, density);
        assert!(c.all.max_deg < 125.0, "{what}: folded: {c:?}");
        assert!(c.seam.max_deg < 125.0, "{what}: seam folded: {c:?}");
        assert!(c.all.p99_deg < p99_max, "{what}: creased: {c:?}");
        assert!(
            c.seam.p99_deg < seam_p99_max,
            "{what}: joints creased: {c:?}"
        );
    }
}

/// Issue 9, "no folded triangles anywhere", after the depth settle: where a seam runs within a
/// triangle or two of its host's outline, the host's strip between them lies under the child and
/// the child's other side leaves the crotch (lip B) towards the same side. Held against the
/// child's near surface, the host's contour there pressed the two sheets onto each other (these
/// characters settled at 177–180°, 12–34 such edges each); held against the child's far
/// surface within 12 px of the crotch (`RestModel::crotch_partner`), they peak at 118–133°, and
/// every layering row still holds.
#[test]
fn a_host_strip_under_a_child_does_not_fold_when_settled() {
    use monster_mash::solver::{ArapL, SolverParams};
    for seed in [8, 13, 48, 88] {
        let c = monster_mash::fuzz::characters::character(seed);
        let settled_max = |reach: f64| {
            let rec =
                reconstruct(&c.sketch, &ReconstructParams::with_density(12.0), &NoClock).unwrap();
            let params = SolverParams {
                crotch_reach: reach,
                ..SolverParams::default()
            };
            let mut solver = ArapL::new(rec.model, params).unwrap();
            let (_, last) = solver.settle(60, 0.01, &NoClock).unwrap();
            assert!(last.max_violation < 1e-3, "character {seed}: {last:?}");
            let mut m = solver.posed_model();
            assert_clean(&m, &format!("character {seed}"));
            // The rule is the QP's: its own depth, before the folds are eased for showing.
            for (p, &z) in m.positions.iter_mut().zip(solver.z.solved()) {
                p.z = z;
            }
            monster_mash::mesh::crease::crease_report(&m).all.max_deg
        };
        let without = settled_max(0.0);
        assert!(
            without > 170.0,
            "character {seed}: folded without the rule: {without}"
        );
        let with = settled_max(SolverParams::default().crotch_reach);
        assert!(with < 150.0, "character {seed}: folded: {with}");
    }
}

/// Generated character `seed` reconstructed at 12 px and settled as `mm inflate` settles it
/// (at most 60 depth frames, until the mean move is under 0.01 px), with the last frame's report.
fn settled_character(
    seed: u64,
) -> (
    monster_mash::solver::ArapL,
    monster_mash::solver::StepReport,
) {
    use monster_mash::solver::{ArapL, SolverParams};
    let c = monster_mash::fuzz::characters::character(seed);
    let rec = reconstruct(&c.sketch, &ReconstructParams::with_density(12.0), &NoClock).unwrap();
    let mut solver = ArapL::new(rec.model, SolverParams::default()).unwrap();
    let (_, last) = solver.settle(60, 0.01, &NoClock).unwrap();
    (solver, last)
}

/// The largest dihedral angle of `faces` over `positions` (degrees; 180° = folded flat).
fn max_dihedral(positions: &[glam::DVec3], faces: &[[u32; 3]]) -> f64 {
    monster_mash::mesh::crease::dihedral_angles(positions, faces)
        .iter()
        .map(|e| e.2)
        .fold(0.0, f64::max)
}

/// Issue 9, "no folded triangles anywhere", in what is shown: a drawn contour that the
/// layering holds in front of (or behind) another part can move further than its rim is thick,
/// and the rim's front and back faces fold onto each other (45 of 200 settled generated
/// characters had an edge over 150°). The depth shown is the QP's with those folds eased by
/// moving vertices' depth ([`monster_mash::mesh::unfold::FoldRelief`]); a layering row's
/// vertices (its contour vertex too) move only while the row holds as well as solved, and an
/// attachment's vertices keep the QP's depth.
#[test]
fn folds_the_layering_makes_are_eased_in_the_depth_shown() {
    let max_angle = |m: &monster_mash::mesh::Model, z: &[f64]| {
        let p: Vec<glam::DVec3> = m
            .positions
            .iter()
            .zip(z)
            .map(|(p, &z)| p.truncate().extend(z))
            .collect();
        max_dihedral(&p, &m.faces)
    };
    // 3 and 5 fold on a rim a layering row holds, which only the pass with drawn contours free
    // eases (settled, they peaked at 179.2° and 152.1° with interior and seam vertices alone).
    // (33 was one too, until a part drawn between a part lying on a host and that host was
    // layered against the side that shows and the contour over it left untied: its solve no
    // longer folds.)
    for seed in [7, 12, 41, 57, 3, 5] {
        let (solver, last) = settled_character(seed);
        let m = solver.posed_model();
        assert_clean(&m, &format!("character {seed}"));
        let (shown, solved) = (&solver.z.z, solver.z.solved());
        let before = max_angle(&m, solved);
        let after = max_angle(&m, shown);
        assert!(
            before > 150.0,
            "character {seed}: the QP's depth folds: {before}"
        );
        assert!(after < 150.0, "character {seed}: eased: {before} → {after}");
        for row in solver.z.rows().iter().filter(|r| !r.is_rim()) {
            let (a, b) = (row.violation(shown), row.violation(solved));
            assert!(
                a <= b.max(0.0) + 1e-9,
                "character {seed}: a layering row broke: {b} → {a}"
            );
        }
        assert!(last.max_violation < 1e-3, "character {seed}: {last:?}");
        for &(v, f, _) in m.attachments.iter().flat_map(|a| &a.anchors) {
            for u in m.faces[f as usize].into_iter().chain([v]) {
                assert_eq!(
                    shown[u as usize], solved[u as usize],
                    "character {seed}: attachment vertex {u} moved"
                );
            }
        }
    }
}

/// Issue 9, "no folded triangles anywhere": a contour vertex that a layering row pushes keeps
/// its own ring on its side (rim rows, see `solver::layering`). Without them these three
/// characters settled folded as shown (161.9°, 164.1°, 153.0°): a body's rim squeezed between
/// a part behind and one in front was pushed past its own front ring. The rim rows hold in the
/// solve, and at least one of them binds.
#[test]
fn a_pushed_rim_keeps_its_ring_on_its_side() {
    for seed in [0, 571, 634] {
        let (solver, last) = settled_character(seed);
        assert!(last.max_violation < 1e-3, "character {seed}: {last:?}");
        let m = solver.posed_model();
        assert_clean(&m, &format!("character {seed}"));
        let max = max_dihedral(&m.positions, &m.faces);
        assert!(max < 150.0, "character {seed}: folded at {max}°");
        let solved = solver.z.solved();
        let rims: Vec<f64> = solver
            .z
            .rows()
            .iter()
            .filter(|r| r.is_rim())
            .map(|r| r.violation(solved))
            .collect();
        let binding = rims.iter().filter(|&&v| v > -1e-6).count();
        println!(
            "character {seed}: max {max:.1}°, {} rim rows, {binding} binding",
            rims.len()
        );
        assert!(rims.iter().all(|&v| v < 1e-3), "character {seed}: {rims:?}");
        assert!(binding > 0, "character {seed}: no rim row binds");
    }
}

/// A layering row is met by moving any of its vertices, each by the violation over its
/// weight: where the others are held (here an attached part and the rows round it), a face
/// corner weighing 1e-4 was moved instead, and this character settled with one vertex 570 px
/// off its neighbours' mean depth. Corners under 1e-3 are left out of rows (the point moves
/// onto the opposite edge): that left 114 px, the conflict itself (a part squeezed between one
/// in front and the host it is tied to), and with the contour over a part between them left
/// untied (see the eye over the arm below) 7.3 px.
#[test]
fn a_row_has_no_lever_on_a_corner_of_near_zero_weight() {
    let (solver, _) = settled_character(2_000_023);
    let rest = &solver.rest.model.positions;
    let moved: Vec<f64> = solver.z.z.iter().zip(rest).map(|(z, r)| z - r.z).collect();
    let mut worst = 0.0f64;
    for (v, d) in moved.iter().enumerate() {
        let around: Vec<f64> = solver.rest.neighbours(v).map(|(j, _)| moved[j]).collect();
        let mean = around.iter().sum::<f64>() / around.len().max(1) as f64;
        worst = worst.max((d - mean).abs());
    }
    println!("largest depth move off the neighbours' mean: {worst:.1} px");
    assert!(worst < 25.0, "{worst}");
    for row in solver.z.rows() {
        assert!(
            row.coeffs[1..].iter().all(|&c| c == 0.0 || c.abs() >= 1e-3),
            "{row:?}"
        );
    }
}

/// An eye lying on a body and half over an arm drawn between the two in depth: tied to the
/// body's surface under the arm, its contour could not also be in front of the arm, and the
/// settle squeezed it (max 139.8°, 76 edges over 60°, not converged after four frames). Its
/// contour is anchored only where no part lies between it and its host, and a part between them
/// is held against the eye's front (its back is sunk into the body): now it settles in two
/// frames, under 100°.
#[test]
fn a_part_lying_on_a_host_over_a_part_between_them_follows_the_layering_there() {
    use monster_mash::geometry::polygon::point_in_polygon;
    use monster_mash::mesh::crease::crease_report;
    use monster_mash::solver::{ArapL, SolverParams};
    let arm = ellipse(DVec2::new(640.0, 300.0), DVec2::new(60.0, 30.0), 120);
    let s = sketch(vec![
        part(
            "body",
            ellipse(DVec2::new(500.0, 350.0), DVec2::new(150.0, 80.0), 200),
        ),
        part("arm", arm.clone()),
        part(
            "eye",
            ellipse(DVec2::new(600.0, 330.0), DVec2::new(12.0, 12.0), 40),
        ),
    ]);
    let rec = reconstruct(&s, &ReconstructParams::default(), &NoClock).unwrap();
    let m = &rec.model;
    assert_eq!(m.attachments.len(), 1);
    let a = &m.attachments[0];
    assert_eq!((a.part, a.host, a.host_side), (2, 0, Side::Front));
    let contour: Vec<usize> = (0..m.vertex_count())
        .filter(|&v| m.vertex_part[v] == 2 && m.vertex_role[v].is_contour())
        .collect();
    let over_arm = |v: usize| point_in_polygon(m.positions[v].truncate(), &arm);
    let anchored: Vec<usize> = a.anchors.iter().map(|x| x.0 as usize).collect();
    assert!(
        anchored.iter().all(|&v| !over_arm(v)),
        "an anchor over the arm"
    );
    let free = contour.iter().filter(|&&v| over_arm(v)).count();
    assert!(
        free > 5 && anchored.len() + free == contour.len(),
        "{free} {anchored:?}"
    );
    let mut solver = ArapL::new(rec.model.clone(), SolverParams::default()).unwrap();
    let (frames, last) = solver.settle(60, 0.01, &NoClock).unwrap();
    assert!(last.converged && last.max_violation < 1e-3, "{last:?}");
    let posed = solver.posed_model();
    assert_clean(&posed, "eye over the arm");
    let r = crease_report(&posed);
    println!("settled in {frames} frames: {:?}", r.all);
    assert!(r.all.max_deg < 100.0 && r.all.over_60 <= 5, "{:?}", r.all);
}

/// The same while a pin drags a folding character round a circle: what is shown stays within
/// two edge lengths of the solve at every vertex, every layering row holds as well as solved,
/// and most folded frames are eased (this drag: 63 of 120 frames fold past 150° as solved, none
/// as shown).
#[test]
fn easing_stays_with_the_solve_while_dragging() {
    use monster_mash::mesh::crease::dihedral_angles;
    use monster_mash::solver::{ArapL, Budget, SolverParams};
    let c = monster_mash::fuzz::characters::character(41);
    let rec = reconstruct(&c.sketch, &ReconstructParams::with_density(12.0), &NoClock).unwrap();
    let m = rec.model.clone();
    let n = m.vertex_count();
    let mut reach = vec![0.0f64; n];
    for f in &m.faces {
        for k in 0..3 {
            let (a, b) = (f[k] as usize, f[(k + 1) % 3] as usize);
            let l = (m.positions[a] - m.positions[b]).truncate().length();
            reach[a] = reach[a].max(l);
            reach[b] = reach[b].max(l);
        }
    }
    let mut solver = ArapL::new(rec.model, SolverParams::default()).unwrap();
    solver.settle(60, 0.01, &NoClock).unwrap();
    let (a, b) = (0u32, (n / 2) as u32);
    let (pa, pb) = (solver.xy.xy[a as usize], solver.xy.xy[b as usize]);
    let folds = |xy: &[DVec2], z: &[f64]| {
        let p: Vec<glam::DVec3> = xy.iter().zip(z).map(|(q, &z)| q.extend(z)).collect();
        dihedral_angles(&p, &m.faces).iter().any(|e| e.2 > 150.0)
    };
    let (mut solved_folded, mut shown_folded) = (0, 0);
    for f in 0..120 {
        let t = f as f64 / 120.0 * std::f64::consts::TAU;
        let to = pa + DVec2::new(t.cos() - 1.0, t.sin()) * 40.0;
        solver.set_pins(&[(a, to, None), (b, pb, None)]).unwrap();
        solver.step(Budget::ms(f64::INFINITY), &NoClock).unwrap();
        let (xy, shown, solved) = (&solver.xy.xy, &solver.z.z, solver.z.solved());
        for v in 0..n {
            let off = (shown[v] - solved[v]).abs();
            // Stretched edges are longer than at rest; twice the rest length covers them here.
            assert!(
                off <= 2.0 * 2.0 * reach[v],
                "frame {f}: vertex {v} off by {off}"
            );
        }
        for row in solver.z.rows().iter().filter(|r| !r.is_rim()) {
            let (a, b) = (row.violation(shown), row.violation(solved));
            assert!(a <= b.max(0.0) + 1e-9, "frame {f}: a row broke: {b} → {a}");
        }
        solved_folded += usize::from(folds(xy, solved));
        shown_folded += usize::from(folds(xy, shown));
    }
    assert!(
        solved_folded > 40,
        "the drag folds the solve: {solved_folded}"
    );
    assert!(
        shown_folded * 4 < solved_folded,
        "eased: {solved_folded} → {shown_folded}"
    );
}

/// The crotch rule against third parts: where a part drawn in front of the host lies over the
/// host's rim next to a crotch, the rim held behind that part's *back* went tens of px back and
/// dragged lip B with it, and the child's other side turned onto the host's strip (characters
/// 53, 73, 111, 130 settled at 165.6–174.2°); where a third part's rim lies between a child and
/// its host next to the crotch, held behind the child's back and in front of the host's front
/// it squeezed the two sheets that meet at lip B together (9, 14, 69, 113: 174.8–178.3°). Held
/// behind the front surface of what is in front of them near a crotch
/// (`RestModel::crotch_partner`), they peak at 111.5–146.6°, and every row still holds.
#[test]
fn contours_by_a_crotch_under_a_part_in_front_do_not_fold_when_settled() {
    for seed in [53, 73, 111, 130, 9, 14, 69, 113] {
        let (solver, last) = settled_character(seed);
        assert!(last.max_violation < 1e-3, "character {seed}: {last:?}");
        let m = solver.posed_model();
        assert_clean(&m, &format!("character {seed}"));
        let r = monster_mash::mesh::crease::crease_report(&m);
        assert!(r.all.max_deg < 150.0, "character {seed}: folded: {r:?}");
    }
}

/// Issue 9, "no folded triangles anywhere": where a part's region runs within a triangle of a
/// seam (a child's strip between its contour and its seam, or a host's front and back strips
/// between its contour and seams on both sides), the triangles there had all three corners at
/// height 0, and two of them on the same side of an edge lay on each other: a fin folded
/// through 180°. These generated characters all had one (rest max 180.0° each); with the fins
/// split (`mesh::stitch`), 128–147°.
#[test]
fn a_strip_along_a_seam_does_not_fold_into_a_fin() {
    for seed in [8, 32, 34, 50, 80, 104, 112, 134] {
        let c = monster_mash::fuzz::characters::character(seed);
        let m = model(&c.sketch).model;
        assert_clean(&m, &format!("character {seed}"));
        let r = monster_mash::mesh::crease::crease_report(&m);
        assert!(r.all.max_deg < 150.0, "character {seed}: folded: {r:?}");
    }
}

/// Issue 9, "smooth joints": no fold anywhere. Where fixed points crowd free ones — two
/// children's seam ends 2–4 px apart with the host's lip between them, the two ends of one
/// narrow child over the host's rising surface, a sliver's tip — the inflated surface stood up
/// as a tent or a trench 6–30 px deep within 1–8 px (rest max 150.9–161.5° on these generated
/// characters, the only six of the first 200 over 150°). `mesh::unfold` eases each in depth:
/// all six now peak under 150°.
#[test]
fn crowded_seam_ends_do_not_fold_the_surface() {
    for seed in [7, 14, 66, 96, 146, 186] {
        let c = monster_mash::fuzz::characters::character(seed);
        let m = model(&c.sketch).model;
        assert_clean(&m, &format!("character {seed}"));
        let r = monster_mash::mesh::crease::crease_report(&m);
        assert!(r.all.max_deg < 150.0, "character {seed}: folded: {r:?}");
    }
}

/// Issue 9, "smooth joints", at the silhouette: the first ring of interior vertices is pulled
/// towards the drawn contour (`mesh::rim`), where the square-root profile turns fastest. A lone
/// ellipse of 180 × 120 px at rest had silhouette p99 21.8° (all edges 20.9°) with the ring
/// where refinement left it; graded, 18.3° (19.0°). Also the pillow's volume, which the
/// coarse rim cut short, comes closer to the analytic value (`disk_inflates_to_…` checks that).
#[test]
fn a_lone_part_has_a_rounded_silhouette() {
    let m = model(&blob()).model;
    assert_clean(&m, "blob");
    let c = monster_mash::mesh::crease::crease_report(&m);
    assert!(c.silhouette.p99_deg < 20.0, "{c:?}");
    assert!(c.all.p99_deg < 20.0, "{c:?}");
    assert!(c.all.max_deg < 45.0, "{c:?}");
}

/// Issue 9, "smooth joints", at a crotch: lip B and the child's other-side seam are held at
/// height 0, so the two sheets leaving them turn like a silhouette, and refinement's first
/// vertex 3–5 px off the line made their edges 33–49° creases. Pulled towards the line
/// (`mesh::rim::grade_towards_crotch`), the quadruped's edges along a crotch line over 30°
/// at rest went from 114 to 48 (over 40°: 13 to 5), and the seam ends' dimples (its sharpest
/// edges) stay as they were.
#[test]
fn crotch_lines_are_rounded_like_silhouettes() {
    use monster_mash::mesh::{crease, VertexRole};
    let m = model(&quadruped()).model;
    assert_clean(&m, "quadruped");
    let seam_of = crease::seam_membership(&m);
    let crotch = |v: u32| m.vertex_role[v as usize] == VertexRole::Seam;
    let along: Vec<f64> = crease::dihedral_angles(&m.positions, &m.faces)
        .into_iter()
        .filter(|&(a, b, _)| crotch(a) && crotch(b) && seam_of[a as usize] == seam_of[b as usize])
        .map(|(_, _, angle)| angle)
        .collect();
    assert!(along.len() > 200, "{} crotch edges", along.len());
    let over = |deg: f64| along.iter().filter(|&&a| a > deg).count();
    assert!(over(30.0) < 70, "{} crotch edges over 30°", over(30.0));
    assert!(over(40.0) < 9, "{} crotch edges over 40°", over(40.0));
    let r = crease::crease_report(&m);
    assert!(r.all.max_deg < 112.0, "{r:?}");
}

/// Issue 9, "smooth joints", at a thin part's rim: refinement alone puts the first interior
/// vertex about a third of the way across a part a few pixels wide, so its rim was a 70–120°
/// crease; rings graded to the local width (`mesh::rim::ring_points`) round it. Ellipses of
/// half-width 5 / 9 / 14 px, p99 / max without rings: 116.6° / 121.2°, 86.9° / 114.8°, 69.4° /
/// 83.4°; with them 44.0° / 78.9°, 45.4° / 45.4°, 36.1° / 40.6°.
#[test]
fn a_thin_part_has_a_rounded_rim() {
    for (a, b) in [(70.0, 5.0), (60.0, 9.0), (50.0, 14.0)] {
        let s = sketch(vec![part(
            "sliver",
            ellipse(DVec2::new(300.0, 300.0), DVec2::new(a, b), 160),
        )]);
        let creases = |rings: bool| {
            let mut params = ReconstructParams::default();
            params.density.rim_rings = rings;
            let m = reconstruct(&s, &params, &NoClock).unwrap().model;
            assert_clean(&m, "thin ellipse");
            monster_mash::mesh::crease::crease_report(&m)
        };
        let (with, without) = (creases(true), creases(false));
        assert!(with.all.p99_deg < 50.0, "{a} x {b}: {with:?}");
        assert!(with.all.max_deg < 85.0, "{a} x {b}: {with:?}");
        assert!(
            with.all.p99_deg < without.all.p99_deg - 20.0,
            "{a} x {b}: with rings {with:?}, without {without:?}"
        );
    }
}

/// The front-view figures (`CreaseReport::front_view`) count what the drawn view shows: on a
/// lone part every edge of its front surface and none of its back surface away from the rim;
/// with a second part lying in front, the edges it hides go too.
#[test]
fn the_front_view_figures_leave_out_what_is_covered() {
    use monster_mash::solver::{ArapL, SolverParams};
    let count = |m: &monster_mash::mesh::Model| {
        let mut sides: std::collections::HashMap<(u32, u32), Vec<Side>> = Default::default();
        for (f, t) in m.faces.iter().enumerate() {
            let side = m.surfaces[m.face_surface[f] as usize].side;
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                sides.entry((a.min(b), a.max(b))).or_default().push(side);
            }
        }
        let rim = |v: u32| m.vertex_role[v as usize].is_contour();
        let front = sides
            .values()
            .filter(|s| s.iter().all(|&x| x == Side::Front))
            .count();
        let back_inside = sides
            .iter()
            .filter(|((a, b), s)| s.iter().all(|&x| x == Side::Back) && !rim(*a) && !rim(*b))
            .count();
        (sides.len(), front, back_inside)
    };
    let lone = model(&blob()).model;
    let r = monster_mash::mesh::crease::crease_report(&lone);
    let (all, front, back_inside) = count(&lone);
    assert_eq!(r.all.edges, all);
    assert!(r.front_view.edges >= front, "{r:?}, {front} front edges");
    assert!(
        r.front_view.edges <= all - back_inside,
        "{r:?}: {back_inside} back edges away from the rim"
    );
    // A ball drawn over the middle of the blob: at rest both are inflated about z = 0 and the
    // thinner ball lies inside the blob, wholly hidden; settled in drawn order it comes out in
    // front, and its front is seen where the blob's was.
    let mut s = blob();
    s.parts.push(part(
        "ball",
        ellipse(DVec2::new(500.0, 400.0), DVec2::new(60.0, 60.0), 120),
    ));
    let at_rest = model(&s).model;
    let ball = at_rest.parts.iter().position(|p| p.name == "ball").unwrap();
    let ball_front = |m: &monster_mash::mesh::Model| {
        let mut edges = std::collections::HashSet::new();
        for (f, t) in m.faces.iter().enumerate() {
            let srf = &m.surfaces[m.face_surface[f] as usize];
            if srf.part == ball && srf.side == Side::Front {
                for k in 0..3 {
                    edges.insert((t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3])));
                }
            }
        }
        edges.len()
    };
    let n_ball = ball_front(&at_rest);
    assert!(n_ball > 500, "{n_ball}");
    let r2 = monster_mash::mesh::crease::crease_report(&at_rest);
    assert_eq!(
        r2.front_view.edges, r.front_view.edges,
        "the ball inside: {r2:?}"
    );
    let mut solver = ArapL::new(at_rest, SolverParams::default()).unwrap();
    let (_, last) = solver.settle(60, 0.01, &NoClock).unwrap();
    assert!(last.max_violation < 1e-3, "{last:?}");
    let settled = solver.posed_model();
    let r3 = monster_mash::mesh::crease::crease_report(&settled);
    assert!(
        r3.front_view.edges > r.front_view.edges + n_ball / 2,
        "the ball's front is seen: {r3:?}"
    );
    assert!(
        r3.front_view.edges < r.front_view.edges + n_ball,
        "and the blob's front under it is not: {r3:?}"
    );
}

/// Natively the parts are triangulated on several threads ([`monster_mash::parallel`]); in the
/// browser in order on one. Both must give the same model, bit for bit, warnings included.
#[test]
fn parts_triangulated_across_threads_give_the_single_threaded_model_bit_for_bit() {
    use monster_mash::fuzz::characters::character;
    use monster_mash::parallel::{in_order, threads};
    // On one core both runs are in order and the comparison says nothing; CI has two.
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    assert!(
        threads() >= 2 || cores < 2,
        "{cores} cores, {} threads",
        threads()
    );
    assert_eq!(in_order(threads), 1);
    let mut sketches = vec![quadruped()];
    sketches.extend((0..12).map(|seed| character(seed).sketch));
    for (i, s) in sketches.iter().enumerate() {
        let params = ReconstructParams::default();
        let threaded = reconstruct(s, &params, &NoClock);
        let alone = in_order(|| reconstruct(s, &params, &NoClock));
        match (threaded, alone) {
            (Ok(a), Ok(b)) => {
                let bits = |m: &monster_mash::mesh::Model| -> Vec<u64> {
                    m.positions
                        .iter()
                        .flat_map(|p| p.to_array().map(f64::to_bits))
                        .collect()
                };
                assert_eq!(a.model.faces, b.model.faces, "sketch {i}");
                assert_eq!(bits(&a.model), bits(&b.model), "sketch {i}");
                assert_eq!(a.model.face_surface, b.model.face_surface, "sketch {i}");
                assert_eq!(a.warnings, b.warnings, "sketch {i}");
                assert!(a.model.vertex_count() > 100, "sketch {i} modelled");
            }
            (a, b) => panic!("sketch {i}: {:?} vs {:?}", a.err(), b.err()),
        }
    }
}
