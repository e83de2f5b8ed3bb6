//! Projects, share links and the reference app's projects: save/open round trips, hostile
//! links and files (with native fuzzing), link sizes, and the reference import's geometry.

mod common;

use common::{assert_clean, iou, Raster, Rng};
use glam::DVec2;
use monster_mash::animation::Track;
use monster_mash::clock::NoClock;
use monster_mash::formats::bounded_inflate::InflateError;
use monster_mash::formats::project::{self, Project, ProjectError};
use monster_mash::formats::reference_project::{self, ReferenceError};
use monster_mash::formats::region_trace::Gray;
use monster_mash::formats::share_link::{self, ShareLinkError, ShareOptions};
use monster_mash::formats::zip_archive::ZipArchive;
use monster_mash::mesh::topology::{analyze, face_components};
use monster_mash::reconstruct::{reconstruct, ReconstructParams};
use monster_mash::solver::pins;

// ---------------------------------------------------------------------------------------------
// Fixtures and helpers

const QUADRUPED_ZIP: &[u8] = include_bytes!("fixtures/reference-projects/quadruped.zip");

const QUADRUPED_HALF_ZIP: &[u8] = include_bytes!("fixtures/reference-projects/quadruped-half.zip");

/// A ~`seconds` s looping motion as a hand records it: an uneven ellipse round `centre` with
/// pointer jitter, sampled at 60 Hz and kept to 1/100 px as the app keeps them.
fn recorded_motion(centre: DVec2, radius: DVec2, seconds: f64, order: u64, seed: u64) -> Track {
    let mut rng = Rng(seed);
    let n = (seconds * 60.0).round() as usize;
    let samples = (0..n)
        .map(|i| {
            let a = i as f64 / n as f64 * std::f64::consts::TAU;
            let wobble = 1.0 + 0.15 * (3.0 * a).sin();
            centre
                + DVec2::new(radius.x * a.cos(), radius.y * a.sin()) * wobble
                + DVec2::new(rng.range(-0.3, 0.3), rng.range(-0.3, 0.3))
        })
        .collect();
    let mut t = Track::new(samples, order);
    t.quantize();
    t
}

/// The quadruped fixture with `motions` recorded motions of ~2 s (head, then front foot).
fn quadruped_with_motions(motions: usize) -> Project {
    let mut p = Project::from_sketch(common::quadruped());
    p.title = "Quadruped".into();
    let specs = [
        (5, DVec2::new(40.0, 25.0), 2.0),
        (0, DVec2::new(30.0, 12.0), 2.0),
    ];
    for (k, &(pin, r, s)) in specs.iter().take(motions).enumerate() {
        let c = p.sketch.pins[pin].to.unwrap_or(p.sketch.pins[pin].at);
        p.sketch.pins[pin].motion = Some(recorded_motion(c, r, s, k as u64, 7 + k as u64));
    }
    p
}

/// The quadruped as a hand would have drawn it: the fixture's integer points moved by up to
/// ½ px, kept to 1/100 px.
fn hand_drawn(mut p: Project) -> Project {
    let mut rng = Rng(99);
    for part in &mut p.sketch.parts {
        for q in &mut part.points {
            *q += DVec2::new(rng.range(-0.5, 0.5), rng.range(-0.5, 0.5));
            *q = (*q * 100.0).round() / 100.0;
        }
    }
    p
}

/// A small project touching every field of the link: two parts (one with pen pressures), pins
/// with and without targets, names, sides, parts and motions, a title, a view and a tiny image.
fn small_project() -> Project {
    let mut p = Project {
        title: "Tiny <b>test</b>".into(),
        ..Default::default()
    };
    let mut body = common::part(
        "body",
        common::ellipse(DVec2::new(200.0, 200.0), DVec2::new(80.0, 50.0), 40),
    );
    body.pressures = Some((0..40).map(|i| i as f64 / 39.0).collect());
    body.inflation = 1.25;
    let leg = common::part("leg", common::limb(DVec2::new(180.0, 230.0), 30.0, 60.0));
    p.sketch.parts = vec![leg, body];
    let mut a = monster_mash::sketch::PinSpec::at(DVec2::new(200.5, 210.25));
    a.name = Some("nose".into());
    a.to = Some(DVec2::new(190.0, 205.0));
    a.motion = Some(recorded_motion(
        DVec2::new(190.0, 205.0),
        DVec2::new(10.0, 5.0),
        0.5,
        0,
        3,
    ));
    let mut b = monster_mash::sketch::PinSpec::at(DVec2::new(195.0, 280.0));
    b.side = monster_mash::sketch::Side::Back;
    b.part = Some("leg".into());
    let mut m = recorded_motion(DVec2::new(195.0, 280.0), DVec2::new(6.0, 3.0), 0.4, 1, 4);
    m.offset = 5;
    m.speed_log2 = -1;
    b.motion = Some(m);
    let mut c = monster_mash::sketch::PinSpec::at(DVec2::new(230.0, 180.0));
    c.part = Some("gone".into());
    p.sketch.pins = vec![a, b, c];
    p.settings.tempo_bpm = 123.45;
    p.settings.metronome = true;
    p.settings.record_mode = monster_mash::animation::RecordMode::TimeScaled;
    p.settings.view = Some(monster_mash::formats::project::View {
        scale: 0.75,
        ox: 12.0,
        oy: 56.5,
        yaw: 0.5,
        pitch: -0.25,
    });
    p.tracing_image = Some(project::Image::from_bytes(&tiny_png()).unwrap());
    p
}

/// Bytes with a PNG signature (the core keeps images as bytes and never decodes them).
fn tiny_png() -> Vec<u8> {
    let mut b = b"\x89PNG\r\n\x1a\n".to_vec();
    b.extend((0..40u8).map(|i| i.wrapping_mul(37)));
    b
}

fn tiny_jpeg() -> Vec<u8> {
    let mut b = b"\xFF\xD8\xFF\xE0".to_vec();
    b.extend((0..40u8).map(|i| i.wrapping_mul(11)));
    b
}

/// One of the mutations a link may suffer: bit flips, cuts, insertions, deletions, bytes before
/// or after, overwrites, or an entirely random replacement.
fn mutate(rng: &mut Rng, bytes: &mut Vec<u8>, alphabet: Option<&[u8]>) {
    let byte = |rng: &mut Rng| match alphabet {
        Some(a) if !rng.next_u64().is_multiple_of(8) => {
            a[(rng.next_u64() % a.len() as u64) as usize]
        }
        _ => rng.next_u64() as u8,
    };
    let len = bytes.len().max(1);
    let at = (rng.next_u64() % len as u64) as usize;
    let n = 1 + (rng.next_u64() % 8) as usize;
    match rng.next_u64() % 9 {
        0 | 1 => {
            for _ in 0..1 + rng.next_u64() % 3 {
                if !bytes.is_empty() {
                    let i = (rng.next_u64() % bytes.len() as u64) as usize;
                    bytes[i] ^= 1 << (rng.next_u64() % 8);
                }
            }
        }
        2 => bytes.truncate(at),
        3 => {
            let ins: Vec<u8> = (0..n).map(|_| byte(rng)).collect();
            let at = at.min(bytes.len());
            bytes.splice(at..at, ins);
        }
        4 => {
            let end = (at + n).min(bytes.len());
            bytes.drain(at.min(end)..end);
        }
        5 => {
            let ins: Vec<u8> = (0..n).map(|_| byte(rng)).collect();
            bytes.splice(0..0, ins);
        }
        6 => bytes.extend((0..n).map(|_| byte(rng))),
        7 => {
            for k in 0..n.min(4) {
                if let Some(b) = bytes.get_mut(at + k) {
                    *b = byte(rng);
                }
            }
        }
        _ => *bytes = (0..rng.next_u64() % 64).map(|_| byte(rng)).collect(),
    }
}

/// A zip of stored entries, as a test writes one.
fn zip_stored(entries: &[(String, Vec<u8>)]) -> Vec<u8> {
    let (mut out, mut central) = (Vec::new(), Vec::new());
    let le16 = |v: &mut Vec<u8>, x: u16| v.extend_from_slice(&x.to_le_bytes());
    let le32 = |v: &mut Vec<u8>, x: u32| v.extend_from_slice(&x.to_le_bytes());
    for (name, data) in entries {
        let (crc, offset) = (crc32fast::hash(data), out.len() as u32);
        le32(&mut out, 0x0403_4b50);
        for x in [20, 0, 0, 0, 0] {
            le16(&mut out, x);
        }
        for x in [crc, data.len() as u32, data.len() as u32] {
            le32(&mut out, x);
        }
        le16(&mut out, name.len() as u16);
        le16(&mut out, 0);
        out.extend_from_slice(name.as_bytes());
        out.extend_from_slice(data);
        le32(&mut central, 0x0201_4b50);
        for x in [20, 20, 0, 0, 0, 0] {
            le16(&mut central, x);
        }
        for x in [crc, data.len() as u32, data.len() as u32] {
            le32(&mut central, x);
        }
        for x in [name.len() as u16, 0, 0, 0, 0] {
            le16(&mut central, x);
        }
        le32(&mut central, 0);
        le32(&mut central, offset);
        central.extend_from_slice(name.as_bytes());
    }
    let (cd_offset, cd_size) = (out.len() as u32, central.len() as u32);
    out.extend(central);
    le32(&mut out, 0x0605_4b50);
    for x in [0, 0, entries.len() as u16, entries.len() as u16] {
        le16(&mut out, x);
    }
    le32(&mut out, cd_size);
    le32(&mut out, cd_offset);
    le16(&mut out, 0);
    out
}

/// A zip's entries, by name.
type Entries = Vec<(String, Vec<u8>)>;

/// The entries of a fixture zip, uncompressed.
fn entries_of(zip: &[u8]) -> Entries {
    let archive = ZipArchive::new(zip).unwrap();
    archive
        .entries()
        .iter()
        .map(|e| (e.name.clone(), archive.read(e, 1 << 24).unwrap()))
        .collect()
}

fn gray_of(zip: &[u8], name: &str) -> Gray {
    let archive = ZipArchive::new(zip).unwrap();
    let e = archive.find(name).unwrap();
    reference_project::decode_gray(&archive.read(e, 1 << 24).unwrap()).unwrap()
}

/// A grey PNG written with the png crate.
fn png_gray(w: u32, h: u32, pixels: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(png::ColorType::Grayscale);
    enc.set_depth(png::BitDepth::Eight);
    let mut writer = enc.write_header().unwrap();
    writer.write_image_data(pixels).unwrap();
    writer.finish().unwrap();
    out
}

/// A small reference project: a 60 × 40 px body drawn closed and a 10 × 40 px leg whose top
/// edge is junction, overlapping the body's bottom; 100 × 100 px rasters (padded on import).
fn synthetic_reference() -> Vec<u8> {
    let rect = |x0: usize, y0: usize, x1: usize, y1: usize, junction_top: bool| {
        let (mut outline, mut mask) = (vec![255u8; 100 * 100], vec![0u8; 100 * 100]);
        for y in y0..y1 {
            for x in x0..x1 {
                mask[y * 100 + x] = 255;
                let edge = x == x0 || x == x1 - 1 || y == y0 || y == y1 - 1;
                if edge {
                    outline[y * 100 + x] = if junction_top && y == y0 && x != x0 && x != x1 - 1 {
                        64
                    } else {
                        0
                    };
                }
            }
        }
        (png_gray(100, 100, &outline), png_gray(100, 100, &mask))
    };
    let (body_org, body_seg) = rect(20, 20, 80, 60, false);
    let (leg_org, leg_seg) = rect(30, 50, 40, 90, true);
    zip_stored(&[
        ("_org_000.png".into(), body_org),
        ("_seg_000.png".into(), body_seg),
        ("_org_001.png".into(), leg_org),
        ("_seg_001.png".into(), leg_seg),
        (
            "layers.txt".into(),
            b"v. 261213\n2\n0\n1\n\n2\n0\n1\n".to_vec(),
        ),
        ("cps.txt".into(), Vec::new()),
    ])
}

/// The union of a reference project's `_seg_` masks, read with the png crate directly.
fn mask_union(zip: &[u8]) -> Vec<bool> {
    let archive = ZipArchive::new(zip).expect("zip");
    let mut union = vec![false; 1000 * 800];
    for e in archive.entries() {
        if !e.name.contains("_seg_") {
            continue;
        }
        let bytes = archive.read(e, 1 << 24).expect("entry");
        let mut dec = png::Decoder::new(std::io::Cursor::new(&bytes[..]))
            .read_info()
            .expect("png");
        let mut buf = vec![0; dec.output_buffer_size().expect("size")];
        let info = dec.next_frame(&mut buf).expect("frame");
        assert_eq!(
            (info.width, info.height, info.color_type),
            (1000, 800, png::ColorType::Grayscale)
        );
        for (u, v) in union.iter_mut().zip(&buf) {
            *u |= *v != 0;
        }
    }
    union
}

// ---------------------------------------------------------------------------------------------
// Project files

fn full_project() -> Project {
    let mut p = small_project();
    p.background_image = Some(project::Image::from_bytes(&tiny_jpeg()).unwrap());
    let mut q = hand_drawn(quadruped_with_motions(2)).sketch;
    for part in &mut q.parts {
        part.name = format!("q-{}", part.name);
    }
    p.sketch.parts.extend(q.parts);
    p.sketch.pins.extend(q.pins);
    p
}

#[test]
fn save_open_save_is_byte_identical_with_images_motions_and_settings() {
    let p = full_project();
    let first = project::save(&p).unwrap();
    let (opened, notes) = project::open(&first).unwrap();
    assert!(notes.is_empty(), "{notes:?}");
    assert_eq!(opened, p, "nothing is lost or changed");
    let second = project::save(&opened).unwrap();
    assert_eq!(first, second);
    let text = String::from_utf8(first).unwrap();
    assert!(
        text.starts_with(r#"{"format":"monster-mash-project","version":1,"#),
        "{}",
        &text[..80]
    );
    assert!(text.contains(r#""tracing_image":{"mime":"image/png","data":"iVBORw0KGg"#));
}

#[test]
fn a_plain_interchange_sketch_opens_as_a_project() {
    let (p, notes) = project::open(common::QUADRUPED.as_bytes()).unwrap();
    assert!(notes.is_empty());
    assert_eq!(p, Project::from_sketch(common::quadruped()));
    // With a byte-order mark too (some editors add one).
    let bom = [&b"\xEF\xBB\xBF"[..], common::QUADRUPED.as_bytes()].concat();
    assert_eq!(project::open(&bom).unwrap().0, p);
}

#[test]
fn unknown_fields_are_ignored_everywhere_and_a_newer_version_is_refused() {
    let saved = project::save(&small_project()).unwrap();
    let mut v: serde_json::Value = serde_json::from_slice(&saved).unwrap();
    v["added_later"] = serde_json::json!({"anything": [1, 2, 3]});
    v["settings"]["grid"] = serde_json::json!(true);
    v["tracing_image"]["width"] = serde_json::json!(640);
    v["sketch"]["layers_hidden"] = serde_json::json!([0]);
    v["sketch"]["parts"][0]["colour"] = serde_json::json!("red");
    let (p, notes) = project::open(&serde_json::to_vec(&v).unwrap()).unwrap();
    assert!(notes.is_empty(), "{notes:?}");
    assert_eq!(p, small_project());
    v["version"] = serde_json::json!(2);
    let e = project::open(&serde_json::to_vec(&v).unwrap()).unwrap_err();
    assert_eq!(e, ProjectError::NewerVersion(2));
    assert!(
        e.to_string().contains("newer version of Monster Mash"),
        "{e}"
    );
}

#[test]
fn damaged_images_and_settings_are_left_out_with_a_note_and_the_drawing_opens() {
    let saved = project::save(&small_project()).unwrap();
    let mut v: serde_json::Value = serde_json::from_slice(&saved).unwrap();
    v["tracing_image"]["data"] = serde_json::json!("not base64!");
    v["background_image"] = serde_json::json!({"mime": "text/html", "data": "PHNjcmlwdD4="});
    v["settings"]["tempo_bpm"] = serde_json::json!(9000);
    v["settings"]["record_mode"] = serde_json::json!("sideways");
    v["settings"]["metronome"] = serde_json::json!("yes");
    v["title"] = serde_json::json!(42);
    let (p, notes) = project::open(&serde_json::to_vec(&v).unwrap()).unwrap();
    assert_eq!(p.sketch, small_project().sketch, "the drawing is all there");
    assert!(p.tracing_image.is_none() && p.background_image.is_none());
    assert_eq!(
        p.settings.tempo_bpm, 240.0,
        "clamped to the metronome's range"
    );
    assert_eq!(
        p.settings.record_mode,
        monster_mash::animation::RecordMode::Overwrite
    );
    assert!(!p.settings.metronome);
    assert_eq!(p.title, "");
    assert_eq!(notes.len(), 5, "{notes:#?}");
    assert!(
        notes
            .iter()
            .any(|n| n.contains("background image") && n.contains("not a PNG or JPEG")),
        "{notes:?}"
    );
}

#[test]
fn files_that_are_not_projects_are_refused_with_a_message() {
    let saved = project::save(&small_project()).unwrap();
    let half = &saved[..saved.len() / 2];
    let cases: Vec<(&str, Vec<u8>)> = vec![
        ("empty", vec![]),
        ("binary", vec![0, 159, 146, 150]),
        ("plain text", b"hello".to_vec()),
        ("cut short", half.to_vec()),
        ("another format", br#"{"format":"svg","version":1}"#.to_vec()),
        ("no version", br#"{"format":"monster-mash-project"}"#.to_vec()),
        ("no sketch", br#"{"format":"monster-mash-project","version":1}"#.to_vec()),
        ("a bad sketch", br#"{"format":"monster-mash-project","version":1,"sketch":{"format":"monster-mash-sketch","version":1,"parts":"no"}}"#.to_vec()),
        ("a huge number", br#"{"format":"monster-mash-project","version":1,"settings":{"tempo_bpm":1e999}}"#.to_vec()),
        ("a broken zip", b"PK\x03\x04 not really".to_vec()),
    ];
    for (what, bytes) in cases {
        let e = project::open(&bytes).unwrap_err();
        let m = e.to_string();
        assert!(!m.is_empty(), "{what}");
        eprintln!("{what}: {m}");
    }
    let mut p = small_project();
    p.settings.tempo_bpm = f64::NAN;
    assert!(matches!(project::save(&p), Err(ProjectError::NonFinite(_))));
}

// ---------------------------------------------------------------------------------------------
// The reference app's projects

fn check_reference_import(zip: &[u8], what: &str) {
    let (p, notes) = project::open(zip).expect("imports");
    assert!(notes.is_empty(), "{what}: {notes:?}");
    let r = reconstruct(&p.sketch, &ReconstructParams::default(), &NoClock).expect("models");
    assert!(r.warnings.is_empty(), "{what}: {:?}", r.warnings);
    let m = &r.model;
    let topo = analyze(m.vertex_count(), &m.faces);
    assert_eq!(
        (topo.boundary_edges, topo.euler_characteristic),
        (0, 2),
        "{what}: {topo:?}"
    );
    let (components, _) = face_components(m.vertex_count(), &m.faces);
    assert_clean(m, what);
    assert_eq!(components, 1, "{what}: one component");
    let front = Raster::front_view(m, DVec2::new(-0.5, -0.5), 1000, 800).covered();
    let score = iou(&front, &mask_union(zip));
    eprintln!("{what}: IoU {score}");
    assert!(score >= 0.97, "{what}: IoU {score}");
}

#[test]
fn reference_quadruped_imports_and_builds_one_watertight_model_matching_its_masks() {
    check_reference_import(QUADRUPED_ZIP, "quadruped.zip");
}

#[test]
fn reference_half_quadruped_imports_and_builds_one_watertight_model_matching_its_masks() {
    check_reference_import(QUADRUPED_HALF_ZIP, "quadruped-half.zip");
}

#[test]
fn reference_regions_are_traced_with_their_closing_segment_on_the_junction_pixels() {
    let (p, _) = project::open(QUADRUPED_ZIP).unwrap();
    let names: Vec<_> = p.sketch.parts.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(
        names,
        ["region-1", "region-2", "region-0", "region-3", "region-4", "region-5"],
        "layers.txt order"
    );
    for part in &p.sketch.parts {
        let k: usize = part.name["region-".len()..].parse().unwrap();
        let outline = gray_of(QUADRUPED_ZIP, &format!("_org_{k:03}.png"));
        let junction: Vec<DVec2> = (0..outline.h)
            .flat_map(|y| (0..outline.w).map(move |x| (x, y)))
            .filter(|&(x, y)| outline.pixels[y * outline.w + x] == 64)
            .map(|(x, y)| DVec2::new(x as f64, y as f64))
            .collect();
        let (a, b) = (*part.points.last().unwrap(), part.points[0]);
        let chord = (b - a).length();
        if junction.is_empty() {
            assert!(
                chord <= 1.5,
                "{}: drawn closed, closing segment {chord} px",
                part.name
            );
            continue;
        }
        // Every point of the closing segment is on (within 2 px of) a junction pixel, and the
        // segment spans the junction (its ends are stroke ends, the junction's ends).
        for i in 0..=chord.ceil() as usize {
            let q = a.lerp(b, i as f64 / chord.ceil());
            let d = junction
                .iter()
                .map(|j| j.distance(q))
                .fold(f64::INFINITY, f64::min);
            assert!(
                d <= 2.0,
                "{}: closing point {q} is {d} px from the junction",
                part.name
            );
        }
        let span = junction
            .iter()
            .flat_map(|u| junction.iter().map(move |v| u.distance(*v)))
            .fold(0.0, f64::max);
        assert!(
            chord >= span - 4.0 && chord <= span + 4.0,
            "{}: chord {chord} px, junction {span} px",
            part.name
        );
    }
    // Those segments are where the model is stitched: four legs and the head, all on the body.
    let r = common::model(&p.sketch);
    assert_eq!(r.model.seams.len(), 5);
    let body = r
        .model
        .parts
        .iter()
        .position(|q| q.name == "region-0")
        .unwrap();
    assert!(r.model.seams.iter().all(|s| s.host == body));
}

#[test]
fn reference_parts_match_the_fixture_sketch_they_were_drawn_from() {
    let (p, _) = project::open(QUADRUPED_ZIP).unwrap();
    let fixture = common::quadruped();
    // layers.txt lists regions 1, 2, 0, 3, 4, 5 back to front: the fixture's order.
    for (imported, drawn) in p.sketch.parts.iter().zip(&fixture.parts) {
        // Both regions rasterised over their joint bounding box (pixel centres).
        let (lo, hi) = imported.points.iter().chain(&drawn.points).fold(
            (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        );
        let (lo, hi) = (lo.floor(), hi.ceil());
        let inside = |s: &monster_mash::sketch::PartStroke| -> Vec<bool> {
            (lo.y as i64..=hi.y as i64)
                .flat_map(|y| {
                    (lo.x as i64..=hi.x as i64).map(move |x| DVec2::new(x as f64, y as f64))
                })
                .map(|q| monster_mash::geometry::polygon::point_in_polygon(q, &s.points))
                .collect()
        };
        let score = iou(&inside(imported), &inside(drawn));
        eprintln!("{} vs fixture {}: IoU {score}", imported.name, drawn.name);
        // The traced outline is the outer edge of a 3 px line drawn along the fixture's points.
        assert!(
            score >= 0.9,
            "{} vs {}: IoU {score}",
            imported.name,
            drawn.name
        );
    }
}

#[test]
fn reference_pins_keep_their_positions_sides_and_parts_and_bind_on_the_model() {
    let (p, _) = project::open(QUADRUPED_ZIP).unwrap();
    let pins = &p.sketch.pins;
    assert_eq!(pins.len(), 6);
    let first = &pins[0];
    assert_eq!(first.at, DVec2::new(403.285, 594.732));
    assert_eq!(first.to, Some(DVec2::new(400.0, 590.0)));
    assert_eq!(first.part.as_deref(), Some("region-3"));
    assert_eq!(first.side, monster_mash::sketch::Side::Front);
    assert_eq!(pins[5].part.as_deref(), Some("region-5"));
    assert!(
        pins.iter().all(|p| p.motion.is_none()),
        "the fixtures record no motion"
    );
    assert!(p.settings.show_pins);
    let r = common::model(&p.sketch);
    let grid = pins::pick_grid(&r.model);
    for (i, pin) in pins.iter().enumerate() {
        let b = pins::bind(&r.model, &grid, pin).unwrap_or_else(|e| panic!("pin {i}: {e}"));
        let part = r.model.surfaces[r.model.face_surface[b.face as usize] as usize].part;
        assert_eq!(
            Some(r.model.parts[part].name.as_str()),
            pin.part.as_deref(),
            "pin {i}"
        );
    }
}

#[test]
fn a_traced_region_encloses_its_mask_and_closes_across_its_junction() {
    let (p, notes) = project::open(&synthetic_reference()).unwrap();
    assert!(notes.is_empty(), "{notes:?}");
    let [body, leg] = &p.sketch.parts[..] else {
        panic!("two parts")
    };
    let area = |pts: &[DVec2]| monster_mash::geometry::polygon::signed_area(pts).abs();
    // The edge-midpoint polygon cuts ⅛ px² at each of the 4 corners.
    assert!(
        (area(&body.points) - 60.0 * 40.0).abs() <= 0.5 + 1e-9,
        "{}",
        area(&body.points)
    );
    assert!(
        body.points
            .first()
            .unwrap()
            .distance(*body.points.last().unwrap())
            <= 1.0
    );
    // The leg's closing segment runs along the top edge of its junction row (y = 50 − ½),
    // between the stroke pixels at its two top corners.
    let (a, b) = (*leg.points.last().unwrap(), leg.points[0]);
    assert_eq!(a.y, 49.5);
    assert_eq!(b.y, 49.5);
    assert!((a.x - b.x).abs() >= 7.0, "{a} {b}");
    let r = common::model(&p.sketch);
    assert_eq!(
        r.model.seams.len(),
        1,
        "the leg is stitched to the body along its junction"
    );
    assert_clean(&r.model, "synthetic reference");
}

/// The half-size fixture with two recorded motions, a template image, other settings, no
/// layers.txt and everything inside a folder.
fn reference_with_motions(layers: bool) -> Vec<u8> {
    let cps = "v. 261213\n2\n\
        1861 6 3 0 451.289  498.41 -10.012      450      495 -30.1144\n\
        2571 10 5 1    398.6  327.771 -26.5155      400      325 -37.6208\n\
        2\n1\n\
        0\nspeedup 1\noffset 3\nhave_timestamps 1\n90\n";
    let mut cps = cps.to_string();
    for i in 0..90 {
        let a = i as f64 / 90.0 * std::f64::consts::TAU;
        cps += &format!(
            "{} {} -30 {}\n",
            450.0 + 10.0 * a.cos(),
            495.0 + 5.0 * a.sin(),
            i * 16
        );
    }
    cps += "1\nspeedup 2\noffset -1\nhave_timestamps 0\n120\n";
    for i in 0..120 {
        cps += &format!("{} 325 -37\n", 400.0 + (i % 10) as f64);
    }
    let settings = "v. 261213\nmanipulationMode animate\nanimRecMode timescaled\nshowControlPoints 0\nfutureKey 7\n";
    let mut entries: Vec<(String, Vec<u8>)> = entries_of(QUADRUPED_HALF_ZIP)
        .into_iter()
        .filter(|(n, _)| n.ends_with(".png") || (layers && n == "layers.txt"))
        .collect();
    entries.push(("cps.txt".into(), cps.into_bytes()));
    entries.push(("settings.txt".into(), settings.as_bytes().to_vec()));
    entries.push(("template.png".into(), tiny_png()));
    for (n, _) in &mut entries {
        *n = format!("my monster/{n}");
    }
    zip_stored(&entries)
}

#[test]
fn reference_motions_settings_and_template_import_with_the_master_first() {
    let (p, notes) = project::open(&reference_with_motions(true)).unwrap();
    assert!(notes.is_empty(), "{notes:?}");
    let pins = &p.sketch.pins;
    assert_eq!(pins.len(), 2);
    assert_eq!(pins[1].side, monster_mash::sketch::Side::Back);
    let (a, b) = (
        pins[0].motion.as_ref().unwrap(),
        pins[1].motion.as_ref().unwrap(),
    );
    assert_eq!((a.len(), a.offset, a.speed_log2), (90, 3, 0));
    assert_eq!(
        (b.len(), b.offset, b.speed_log2),
        (120, 119, 1),
        "offset −1 wraps, speedup 2 = 2^1"
    );
    assert!(
        b.order < a.order,
        "syncIndex 1 is the master: it gets the smallest order"
    );
    assert!((a.samples[0][0] - 460.0).abs() < 1e-9 && (a.samples[0][1] - 495.0).abs() < 1e-9);
    assert_eq!(b.samples[3], [403.0, 325.0]);
    assert_eq!(
        p.settings.record_mode,
        monster_mash::animation::RecordMode::TimeScaled
    );
    assert!(!p.settings.show_pins);
    assert_eq!(
        p.tracing_image.as_ref().map(|i| i.mime.as_str()),
        Some("image/png")
    );
    // What was imported saves, opens and saves again to the same bytes, and fits in a link.
    let saved = project::save(&p).unwrap();
    assert_eq!(
        project::save(&project::open(&saved).unwrap().0).unwrap(),
        saved
    );
    let link = share_link::encode(&p, ShareOptions::default()).unwrap();
    eprintln!(
        "link size: quadruped-half.zip imported, 2 motions: {} chars",
        link.fragment.len()
    );
    assert!(link.fragment.len() <= 4096);
    common::model(&p.sketch);
}

#[test]
fn without_layers_txt_regions_are_layered_in_file_order() {
    let (p, _) = project::open(&reference_with_motions(false)).unwrap();
    let names: Vec<_> = p.sketch.parts.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(
        names,
        ["region-0", "region-1", "region-2", "region-3", "region-4", "region-5"]
    );
}

#[test]
fn damaged_reference_projects_are_refused_or_mended_with_a_message() {
    let good = entries_of(QUADRUPED_HALF_ZIP);
    let with = |edit: &dyn Fn(&mut Entries)| {
        let mut e = good.clone();
        edit(&mut e);
        zip_stored(&e)
    };
    // Refused as a whole.
    let zip = zip_stored(&good);
    let mut bad_crc = zip.clone();
    bad_crc[200] ^= 1;
    let cases: Vec<(&str, Vec<u8>)> = vec![
        ("cut short", zip[..zip.len() / 2].to_vec()),
        (
            "no regions",
            with(&|e| e.retain(|(n, _)| !n.contains("_org_000"))),
        ),
        (
            "every region damaged",
            with(&|e| {
                for (n, d) in e.iter_mut() {
                    if n.ends_with(".png") {
                        d.truncate(100);
                    }
                }
            }),
        ),
    ];
    for (what, bytes) in cases {
        let e = project::open(&bytes).unwrap_err();
        eprintln!("{what}: {e}");
        assert!(matches!(e, ProjectError::Reference(_)), "{what}: {e:?}");
    }
    // A damaged region is left out with a note; the rest opens.
    let (p, notes) = project::open(&bad_crc).unwrap();
    assert_eq!(p.sketch.parts.len(), 5);
    assert!(notes.iter().any(|n| n.contains("checksum")), "{notes:?}");
    let (p, notes) = project::open(&with(&|e| {
        for (n, d) in e.iter_mut() {
            if n == "cps.txt" {
                *d = b"v. 261213\n3\n1 2 3 nonsense".to_vec();
            }
        }
    }))
    .unwrap();
    assert!(p.sketch.pins.is_empty());
    assert!(notes.iter().any(|n| n.contains("cps.txt")), "{notes:?}");
    // A keypose count far beyond the file is damage, not an allocation.
    let huge = "v. 261213\n1\n1 6 3 0 1 1 1 1 1 1\n1\n0\n0\nspeedup 1\noffset 0\nhave_timestamps 0\n999999999999\n1 2 3";
    let (p, notes) = project::open(&with(&|e| {
        for (n, d) in e.iter_mut() {
            if n == "cps.txt" {
                *d = huge.as_bytes().to_vec();
            }
        }
    }))
    .unwrap();
    assert!(p.sketch.pins.is_empty() && !notes.is_empty());
    // An entry that inflates past its stated size (a zip bomb) is caught while inflating.
    let archive_bomb = {
        let zeros = miniz_oxide::deflate::compress_to_vec(&vec![0u8; 8 << 20], 6);
        let mut z = zip_stored(&[("_org_000.png".into(), zeros.clone())]);
        // Method 8, stated size 1000: patch the local and central headers.
        z[8] = 8;
        let central = z.len() - 22 - 46 - "_org_000.png".len();
        z[central + 10] = 8;
        z[central + 24..central + 28].copy_from_slice(&1000u32.to_le_bytes());
        z
    };
    let e = project::open(&archive_bomb).unwrap_err();
    assert!(e.to_string().contains("more than its stated size"), "{e}");
    assert!(matches!(
        e,
        ProjectError::Reference(ReferenceError::NoRegions(_))
    ));
}

#[test]
fn mutated_reference_zips_never_panic() {
    let zip = synthetic_reference();
    let mut rng = Rng(77);
    let (mut opened, tried) = (0, 400);
    for round in 0..tried {
        let mut z = zip.clone();
        if round % 2 == 0 {
            // The directory and headers, where sizes and offsets live.
            for _ in 0..1 + rng.next_u64() % 4 {
                let i = if rng.next_u64().is_multiple_of(2) {
                    z.len() - 1 - (rng.next_u64() % 400) as usize
                } else {
                    (rng.next_u64() % 64) as usize
                };
                z[i] = rng.next_u64() as u8;
            }
        } else {
            mutate(&mut rng, &mut z, None);
        }
        if std::panic::catch_unwind(|| project::open(&z))
            .expect("no panic")
            .is_ok()
        {
            opened += 1;
        }
    }
    eprintln!("mutated reference zips: {tried} tried, {opened} opened, 0 panics");
}

// ---------------------------------------------------------------------------------------------
// Share links

#[test]
fn quadruped_link_sizes_stay_within_4_kb_with_two_motions() {
    for (label, hand) in [("fixture", false), ("hand-drawn", true)] {
        for motions in 0..=2 {
            let mut p = quadruped_with_motions(motions);
            if hand {
                p = hand_drawn(p);
            }
            let payload = share_link::payload(&p, Default::default()).unwrap();
            let link = share_link::encode(&p, ShareOptions::default()).unwrap();
            eprintln!(
                "link size: quadruped ({label}), {motions} motions: payload {} B, fragment {} chars",
                payload.len(),
                link.fragment.len()
            );
            assert!(
                link.fragment.len() <= 4096,
                "{label} {motions}: {}",
                link.fragment.len()
            );
        }
    }
}

fn max_error_px(a: &Project, b: &Project) -> f64 {
    let mut err: f64 = 0.0;
    assert_eq!(a.sketch.parts.len(), b.sketch.parts.len());
    for (p, q) in a.sketch.parts.iter().zip(&b.sketch.parts) {
        assert_eq!(p.points.len(), q.points.len());
        for (u, v) in p.points.iter().zip(&q.points) {
            err = err.max((*u - *v).abs().max_element());
        }
    }
    assert_eq!(a.sketch.pins.len(), b.sketch.pins.len());
    for (p, q) in a.sketch.pins.iter().zip(&b.sketch.pins) {
        err = err.max((p.at - q.at).abs().max_element());
        if let (Some(u), Some(v)) = (p.to, q.to) {
            err = err.max((u - v).abs().max_element());
        }
        assert_eq!(p.motion.is_some(), q.motion.is_some());
        if let (Some(m), Some(n)) = (&p.motion, &q.motion) {
            assert_eq!(m.samples.len(), n.samples.len());
            for (u, v) in m.samples.iter().zip(&n.samples) {
                err = err.max((u[0] - v[0]).abs()).max((u[1] - v[1]).abs());
            }
        }
    }
    err
}

#[test]
fn a_link_brings_back_strokes_pins_motions_and_settings_within_a_sixteenth_of_a_pixel() {
    let mut original = hand_drawn(quadruped_with_motions(2));
    original.sketch.parts[1].pressures = Some(vec![0.4; original.sketch.parts[1].points.len()]);
    original.settings = small_project().settings;
    let link = share_link::encode(&original, ShareOptions::default()).unwrap();
    let (back, notes) = share_link::decode(&format!("#{}", link.fragment)).unwrap();
    assert!(notes.is_empty(), "{notes:?}");
    let err = max_error_px(&original, &back);
    assert!(err <= 1.0 / 16.0 + 1e-9, "max error {err} px");
    assert!(
        err > 0.0,
        "hand-drawn points are not all on the 1/8 px grid"
    );
    assert_eq!(back.title, original.title);
    assert_eq!(back.sketch.canvas, original.sketch.canvas);
    let s = &back.settings;
    assert_eq!(
        (
            s.tempo_bpm,
            s.metronome,
            s.record_mode,
            s.show_pins,
            s.rotations
        ),
        (
            123.45,
            true,
            original.settings.record_mode,
            true,
            original.settings.rotations
        )
    );
    let v = s.view.unwrap();
    assert_eq!(
        (v.scale, v.ox, v.oy, v.yaw, v.pitch),
        (0.75, 12.0, 56.5, 0.5, -0.25)
    );
    for (a, b) in original.sketch.parts.iter().zip(&back.sketch.parts) {
        assert_eq!((&a.name, a.inflation), (&b.name, b.inflation));
        assert_eq!(a.pressures.is_some(), b.pressures.is_some());
    }
    let pressures = back.sketch.parts[1].pressures.as_ref().unwrap();
    assert!(pressures.iter().all(|x| (x - 0.4).abs() <= 0.5 / 255.0));
    for (a, b) in original.sketch.pins.iter().zip(&back.sketch.pins) {
        assert_eq!((&a.name, a.side, &a.part), (&b.name, b.side, &b.part));
        if let (Some(m), Some(n)) = (&a.motion, &b.motion) {
            assert_eq!(
                (m.offset, m.speed_log2, m.order),
                (n.offset, n.speed_log2, n.order)
            );
        }
    }
    assert!(back.tracing_image.is_none() && back.background_image.is_none());
    // Decoded values are on the grid: encoding them again gives the same link.
    let again = share_link::encode(&back, ShareOptions::default()).unwrap();
    assert_eq!(again.fragment, link.fragment);
}

#[test]
fn a_small_project_round_trips_exactly_with_its_image_and_markup_names_stay_text() {
    let mut p = small_project();
    p.sketch.parts[0].name = "<img src=x onerror=alert(1)>".into();
    p.background_image = Some(project::Image::from_bytes(&tiny_jpeg()).unwrap());
    let options = ShareOptions {
        include_images: true,
        ..Default::default()
    };
    let link = share_link::encode(&p, options).unwrap();
    assert!(link.left_out.is_empty());
    let (back, _) = share_link::decode(&link.fragment).unwrap();
    assert_eq!(back.sketch.parts[0].name, "<img src=x onerror=alert(1)>");
    assert_eq!(back.title, "Tiny <b>test</b>");
    assert_eq!(back.tracing_image, p.tracing_image);
    assert_eq!(back.background_image, p.background_image);
    assert_eq!(back.sketch.pins[1].part.as_deref(), Some("leg"));
    assert_eq!(back.sketch.pins[2].part.as_deref(), Some("gone"));
    assert!(max_error_px(&p, &back) <= 1.0 / 16.0);
    // Without asking, no images.
    let (plain, _) = share_link::decode(
        &share_link::encode(&p, ShareOptions::default())
            .unwrap()
            .fragment,
    )
    .unwrap();
    assert!(plain.tracing_image.is_none() && plain.background_image.is_none());
}

#[test]
fn images_that_do_not_fit_are_left_out_and_said_so() {
    let mut p = small_project();
    let mut big = tiny_png();
    let mut rng = Rng(5);
    big.extend((0..30_000).map(|_| rng.next_u64() as u8));
    p.background_image = Some(project::Image::from_bytes(&big).unwrap());
    let bare = share_link::encode(&p, ShareOptions::default())
        .unwrap()
        .fragment
        .len();
    let options = ShareOptions {
        include_images: true,
        max_chars: bare + 400,
    };
    let link = share_link::encode(&p, options).unwrap();
    assert_eq!(link.left_out, vec!["background image"]);
    let (back, _) = share_link::decode(&link.fragment).unwrap();
    assert!(back.background_image.is_none());
    assert_eq!(
        back.tracing_image, p.tracing_image,
        "the small one still fits"
    );
    let tight = ShareOptions {
        include_images: true,
        max_chars: bare,
    };
    let link = share_link::encode(&p, tight).unwrap();
    assert_eq!(link.left_out, vec!["background image", "tracing image"]);
    let too_tight = ShareOptions {
        include_images: false,
        max_chars: 100,
    };
    let e = share_link::encode(&p, too_tight).unwrap_err();
    assert!(e.to_string().contains("more than the 100"), "{e}");
}

#[test]
fn links_from_projects_with_control_characters_or_nan_are_mended_or_refused_on_making() {
    let mut p = small_project();
    p.sketch.parts[1].name = "bo\u{7}dy\u{202E}".into();
    p.title = "x".repeat(5000);
    let (back, _) = share_link::decode(
        &share_link::encode(&p, ShareOptions::default())
            .unwrap()
            .fragment,
    )
    .unwrap();
    assert_eq!(back.sketch.parts[1].name, "bo\u{FFFD}dy\u{FFFD}");
    assert_eq!(back.title.len(), share_link::MAX_TITLE_BYTES);
    p.sketch.pins[0].at.x = f64::NAN;
    let e = share_link::encode(&p, ShareOptions::default()).unwrap_err();
    assert!(
        matches!(e, share_link::ShareLinkError::NonFinite(_)),
        "{e:?}"
    );
    assert!(e.to_string().contains("not a finite number"), "{e}");
}

/// Which refusal a hostile case expects.
type Expect = fn(&ShareLinkError) -> bool;

/// A payload written field by field, as `docs/ARCHITECTURE.md` lays it out.
struct Raw(Vec<u8>);

impl Raw {
    fn v(mut self, mut x: u64) -> Self {
        while x >= 0x80 {
            self.0.push(x as u8 | 0x80);
            x >>= 7;
        }
        self.0.push(x as u8);
        self
    }
    fn s(self, x: i64) -> Self {
        self.v(((x << 1) ^ (x >> 63)) as u64)
    }
    fn b(mut self, x: u8) -> Self {
        self.0.push(x);
        self
    }
    fn t(self, s: &str) -> Self {
        let mut r = self.v(s.len() as u64);
        r.0.extend_from_slice(s.as_bytes());
        r
    }
    fn f(mut self, x: f32) -> Self {
        self.0.extend_from_slice(&x.to_le_bytes());
        self
    }
    /// Header flags, a 1000 × 800 canvas, 100 bpm, pins shown.
    fn header(flags: u8) -> Raw {
        Raw(vec![flags]).v(8000).v(6400).v(10_000).b(2)
    }
    /// One part "a" of three points (a triangle) at inflation 1, no pressures.
    fn triangle(self) -> Raw {
        self.t("a")
            .s(1000)
            .v(3)
            .b(0)
            .s(800)
            .s(800)
            .s(80)
            .s(0)
            .s(-160)
            .s(80)
    }
    fn decode(&self) -> Result<(Project, Vec<String>), ShareLinkError> {
        share_link::decode(&share_link::fragment_from_payload(&self.0))
    }
}

#[test]
fn a_hand_written_payload_decodes_as_the_layout_says() {
    let (p, notes) = Raw::header(0)
        .v(1)
        .triangle()
        .v(1)
        .b(2)
        .s(808)
        .s(816)
        .s(-8)
        .s(8)
        .decode()
        .unwrap();
    assert!(notes.is_empty());
    assert_eq!(p.sketch.canvas, DVec2::new(1000.0, 800.0));
    assert_eq!(p.settings.tempo_bpm, 100.0);
    let pts = &p.sketch.parts[0].points;
    // Second-order residuals: (100,100), then (110,100), then 2·(110,100) − (100,100) + (−20,10).
    assert_eq!(
        pts,
        &[
            DVec2::new(100.0, 100.0),
            DVec2::new(110.0, 100.0),
            DVec2::new(100.0, 110.0)
        ]
    );
    let pin = &p.sketch.pins[0];
    assert_eq!(
        (pin.at, pin.to),
        (DVec2::new(101.0, 102.0), Some(DVec2::new(100.0, 103.0)))
    );
}

#[test]
fn hostile_payloads_are_refused_with_a_message() {
    let cases: Vec<(&str, Raw, Expect)> = vec![
        (
            "NaN in the view",
            Raw::header(2)
                .f(1.0)
                .f(f32::NAN)
                .f(0.0)
                .f(0.0)
                .f(0.0)
                .v(0)
                .v(0),
            |e| matches!(e, ShareLinkError::Invalid(_)),
        ),
        (
            "infinite view scale",
            Raw::header(2)
                .f(f32::INFINITY)
                .f(0.0)
                .f(0.0)
                .f(0.0)
                .f(0.0)
                .v(0)
                .v(0),
            |e| matches!(e, ShareLinkError::Invalid(_)),
        ),
        (
            "a huge coordinate",
            Raw::header(0)
                .v(1)
                .t("a")
                .s(1000)
                .v(1)
                .b(0)
                .s(1 << 40)
                .s(0)
                .v(0),
            |e| matches!(e, ShareLinkError::Invalid(m) if m.contains("px from the origin")),
        ),
        (
            "an overflowing residual",
            Raw::header(0)
                .v(1)
                .t("a")
                .s(1000)
                .v(2)
                .b(0)
                .s(0)
                .s(0)
                .s(i64::MAX)
                .s(0)
                .v(0),
            |e| matches!(e, ShareLinkError::Invalid(_)),
        ),
        ("a million parts", Raw::header(0).v(1_000_000), |e| {
            matches!(e, ShareLinkError::TooMany { what: "parts", .. })
        }),
        (
            "more points than bytes",
            Raw::header(0).v(1).t("a").s(1000).v(150_000).b(0).s(0),
            |e| matches!(e, ShareLinkError::Truncated("points")),
        ),
        (
            "too many points",
            Raw::header(0).v(1).t("a").s(1000).v(300_000),
            |e| matches!(e, ShareLinkError::TooMany { what: "points", .. }),
        ),
        ("too many pins", Raw::header(0).v(0).v(300), |e| {
            matches!(e, ShareLinkError::TooMany { what: "pins", .. })
        }),
        (
            "too many samples",
            Raw::header(0).v(0).v(1).b(8).s(0).s(0).v(40_000),
            |e| {
                matches!(
                    e,
                    ShareLinkError::TooMany {
                        what: "motion samples",
                        ..
                    }
                )
            },
        ),
        (
            "an empty motion",
            Raw::header(0).v(0).v(1).b(8).s(0).s(0).v(0).v(0).s(0).v(0),
            |e| matches!(e, ShareLinkError::Invalid(_)),
        ),
        (
            "a motion offset past its end",
            Raw::header(0)
                .v(0)
                .v(1)
                .b(8)
                .s(0)
                .s(0)
                .v(1)
                .v(1)
                .s(0)
                .v(0)
                .s(0)
                .s(0),
            |e| matches!(e, ShareLinkError::Invalid(_)),
        ),
        (
            "a speed of 2^9",
            Raw::header(0)
                .v(0)
                .v(1)
                .b(8)
                .s(0)
                .s(0)
                .v(1)
                .v(0)
                .s(9)
                .v(0)
                .s(0)
                .s(0),
            |e| matches!(e, ShareLinkError::Invalid(_)),
        ),
        (
            "a pin on a missing part",
            Raw::header(0).v(1).triangle().v(1).b(16).s(0).s(0).v(3),
            |e| matches!(e, ShareLinkError::Invalid(_)),
        ),
        (
            "a control character in a name",
            Raw::header(0).v(1).t("a\u{7}").s(1000).v(0).b(0).v(0),
            |e| matches!(e, ShareLinkError::Name { .. }),
        ),
        (
            "a right-to-left override in a title",
            Raw::header(1).t("evil\u{202E}gpj.exe").v(0).v(0),
            |e| matches!(e, ShareLinkError::Name { .. }),
        ),
        (
            "a name that is not UTF-8",
            Raw(Raw::header(0).v(1).v(2).0)
                .b(0xC3)
                .b(0x28)
                .s(1000)
                .v(0)
                .b(0)
                .v(0),
            |e| matches!(e, ShareLinkError::Invalid(_)),
        ),
        (
            "a 10 KB name",
            Raw::header(0).v(1).t(&"n".repeat(10_000)),
            |e| matches!(e, ShareLinkError::Name { .. }),
        ),
        (
            "a tempo of 1000 bpm",
            Raw(vec![0]).v(8000).v(6400).v(100_000).b(2).v(0).v(0),
            |e| matches!(e, ShareLinkError::Invalid(_)),
        ),
        (
            "a zero canvas",
            Raw(vec![0]).v(0).v(6400).v(10_000).b(2).v(0).v(0),
            |e| matches!(e, ShareLinkError::Invalid(_)),
        ),
        ("an unknown header flag", Raw::header(0x40).v(0).v(0), |e| {
            matches!(e, ShareLinkError::Invalid(_))
        }),
        (
            "an unknown recording mode",
            Raw(vec![0]).v(8000).v(6400).v(10_000).b(7 << 3).v(0).v(0),
            |e| matches!(e, ShareLinkError::Invalid(_)),
        ),
        (
            "an eleven-byte varint",
            Raw::header(0).v(0).v(0).b(0xFF),
            |e| {
                matches!(
                    e,
                    ShareLinkError::Truncated(_) | ShareLinkError::TrailingBytes(_)
                )
            },
        ),
        (
            "a varint past 64 bits",
            Raw(Raw::header(0).0)
                .b(0xFF)
                .b(0xFF)
                .b(0xFF)
                .b(0xFF)
                .b(0xFF)
                .b(0xFF)
                .b(0xFF)
                .b(0xFF)
                .b(0xFF)
                .b(0x7F),
            |e| matches!(e, ShareLinkError::Invalid(m) if m.contains("too large a number")),
        ),
        ("a trailing byte", Raw::header(0).v(0).v(0).b(0), |e| {
            matches!(e, ShareLinkError::TrailingBytes(1))
        }),
        (
            "a cut-short payload",
            Raw::header(0).v(1).t("a").s(1000).v(3).b(0).s(800),
            |e| matches!(e, ShareLinkError::Truncated(_)),
        ),
        (
            "an image that is not one",
            Raw::header(4)
                .v(0)
                .v(0)
                .b(1)
                .v(4)
                .b(b'<')
                .b(b's')
                .b(b'v')
                .b(b'g'),
            |e| matches!(e, ShareLinkError::Invalid(m) if m.contains("tracing image")),
        ),
    ];
    for (what, raw, expected) in cases {
        match raw.decode() {
            Ok(_) => panic!("{what}: accepted"),
            Err(e) => {
                assert!(expected(&e), "{what}: {e:?}");
                let message = e.to_string();
                assert!(message.starts_with("the link "), "{what}: {message}");
            }
        }
    }
}

#[test]
fn hostile_fragments_are_refused_with_a_message() {
    let good = share_link::encode(&small_project(), ShareOptions::default())
        .unwrap()
        .fragment;
    let raw = |bytes: &[u8]| {
        use base64::Engine;
        base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(bytes)
    };
    let bytes = {
        use base64::Engine;
        base64::engine::general_purpose::URL_SAFE_NO_PAD
            .decode(&good)
            .unwrap()
    };
    let zeros = miniz_oxide::deflate::compress_to_vec_zlib(&vec![0u8; 16 << 20], 6);
    let bomb = raw(&[&[1u8][..], &zeros].concat());
    let mut corrupt = bytes.clone();
    let mid = corrupt.len() / 2;
    corrupt[mid] ^= 0x55;
    let mut trailing = bytes.clone();
    trailing.extend_from_slice(b"junk");
    let cases: Vec<(&str, String, Expect)> = vec![
        ("empty", String::new(), |e| {
            matches!(e, ShareLinkError::Empty)
        }),
        ("a bare #", "#".into(), |e| {
            matches!(e, ShareLinkError::Empty)
        }),
        ("bad base64", format!("{}$%", &good[..20]), |e| {
            matches!(e, ShareLinkError::Base64(_))
        }),
        ("a space", format!("{} {}", &good[..20], &good[20..]), |e| {
            matches!(e, ShareLinkError::Base64(_))
        }),
        (
            "a base64 length no link has",
            good[..4 * 10 + 1].to_string(),
            |e| matches!(e, ShareLinkError::Base64(_)),
        ),
        ("version 0", raw(&[0, 1, 2, 3]), |e| {
            matches!(e, ShareLinkError::NotALink)
        }),
        (
            "a future version",
            raw(&[&[2u8][..], &bytes[1..]].concat()),
            |e| matches!(e, ShareLinkError::NewerVersion(2)),
        ),
        ("truncated deflate", raw(&bytes[..bytes.len() - 12]), |e| {
            matches!(
                e,
                ShareLinkError::Inflate(InflateError::Truncated | InflateError::Corrupt)
            )
        }),
        ("corrupt deflate", raw(&corrupt), |e| {
            matches!(e, ShareLinkError::Inflate(_))
        }),
        ("bytes after the stream", raw(&trailing), |e| {
            matches!(e, ShareLinkError::Inflate(InflateError::TrailingBytes(4)))
        }),
        ("a decompression bomb", bomb, |e| {
            matches!(e, ShareLinkError::Inflate(InflateError::TooLarge(_)))
        }),
        (
            "6 MB of text",
            "A".repeat(share_link::MAX_FRAGMENT_CHARS + 1),
            |e| matches!(e, ShareLinkError::TooLong { .. }),
        ),
    ];
    for (what, fragment, expected) in cases {
        match share_link::decode(&fragment) {
            Ok(_) => panic!("{what}: accepted"),
            Err(e) => {
                assert!(expected(&e), "{what}: {e:?}");
                let message = e.to_string();
                assert!(message.contains("link"), "{what}: {message}");
                eprintln!("{what}: {message}");
            }
        }
    }
}

#[test]
fn duplicate_part_names_in_a_link_are_made_unique_with_a_note() {
    let (p, notes) = Raw::header(0)
        .v(2)
        .triangle()
        .triangle()
        .v(1)
        .b(16)
        .s(0)
        .s(0)
        .v(1)
        .decode()
        .unwrap();
    let names: Vec<_> = p.sketch.parts.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["a", "a-2"]);
    assert_eq!(
        p.sketch.pins[0].part.as_deref(),
        Some("a-2"),
        "the pin follows its part"
    );
    assert_eq!(notes.len(), 1, "{notes:?}");
}

#[test]
fn fuzzed_links_never_panic_and_every_accepted_link_re_encodes() {
    use base64::Engine;
    let b64 = base64::engine::general_purpose::URL_SAFE_NO_PAD;
    let alphabet: Vec<u8> = (b'A'..=b'Z')
        .chain(b'a'..=b'z')
        .chain(b'0'..=b'9')
        .chain(*b"-_")
        .collect();
    let small = small_project();
    let bases: Vec<(Vec<u8>, usize)> = vec![
        (
            share_link::payload(
                &small,
                share_link::Images {
                    tracing: true,
                    background: false,
                },
            )
            .unwrap(),
            100_000,
        ),
        (
            share_link::payload(&quadruped_with_motions(2), Default::default()).unwrap(),
            14_000,
        ),
    ];
    let mut rng = Rng(0x5EED);
    let (mut tried, mut accepted) = (0usize, 0usize);
    let mut per_layer = [0usize; 3];
    for (payload, rounds) in &bases {
        let fragment = share_link::fragment_from_payload(payload);
        let compressed = b64.decode(&fragment).unwrap();
        for round in 0..*rounds {
            let layer = round % 3;
            let fragment_or_payload = match layer {
                // After base64: the text of the link.
                0 => {
                    let mut t = fragment.clone().into_bytes();
                    mutate(&mut rng, &mut t, Some(&alphabet));
                    Ok(String::from_utf8_lossy(&t).into_owned())
                }
                // After deflate: the version byte and the zlib stream.
                1 => {
                    let mut c = compressed.clone();
                    mutate(&mut rng, &mut c, None);
                    Ok(b64.encode(&c))
                }
                // Before deflate: the payload itself. Compressing costs 0.1–0.3 ms (most of it
                // setting up the compressor), so one in 16 goes through the whole link and the
                // rest straight to the payload reader behind the inflater.
                _ => {
                    let mut p = payload.clone();
                    mutate(&mut rng, &mut p, None);
                    if round % 16 == 2 {
                        Ok(share_link::fragment_from_payload(&p))
                    } else {
                        Err(p)
                    }
                }
            };
            tried += 1;
            per_layer[layer] += 1;
            let result = std::panic::catch_unwind(|| match &fragment_or_payload {
                Ok(text) => share_link::decode(text),
                Err(payload) => share_link::project_from_payload(payload),
            });
            let Ok(result) = result else {
                panic!("decoding panicked on layer {layer} mutation: {fragment_or_payload:?}");
            };
            if let Ok((p, _)) = result {
                accepted += 1;
                // Every accepted link makes a payload again, which reads back as the same
                // project (unless names had to be mended); one in 16 goes through whole links.
                let q = if accepted % 16 == 0 {
                    let options = ShareOptions {
                        include_images: true,
                        ..Default::default()
                    };
                    let again = share_link::encode(&p, options).unwrap_or_else(|e| {
                        panic!("an accepted link does not re-encode: {e}: {fragment_or_payload:?}")
                    });
                    share_link::decode(&again.fragment).unwrap().0
                } else {
                    let all = share_link::Images {
                        tracing: true,
                        background: true,
                    };
                    let again = share_link::payload(&p, all).unwrap_or_else(|e| {
                        panic!("an accepted link does not re-encode: {e}: {fragment_or_payload:?}")
                    });
                    share_link::project_from_payload(&again).unwrap().0
                };
                let unique = p
                    .sketch
                    .parts
                    .iter()
                    .map(|p| &p.name)
                    .collect::<std::collections::HashSet<_>>()
                    .len();
                if unique == p.sketch.parts.len() {
                    assert_eq!(
                        q, p,
                        "re-encoding changed the project: {fragment_or_payload:?}"
                    );
                }
            }
        }
    }
    eprintln!("fuzz: {tried} mutated links (base64 text / compressed / payload: {per_layer:?}), {accepted} accepted and re-encoded, 0 panics");
    assert!(tried >= 100_000);
    assert!(
        accepted > 1000,
        "payload mutations should often still decode: {accepted}"
    );
}

#[test]
fn a_link_keeps_the_looks_and_a_link_with_the_default_looks_is_as_before() {
    let none = share_link::Images {
        tracing: false,
        background: false,
    };
    let plain = small_project();
    assert!(plain.settings.shading && plain.settings.show_template && !plain.settings.texture);
    let before = share_link::payload(&plain, none).unwrap();
    for (texture, shading, show_template) in [
        (true, true, true),
        (false, false, true),
        (false, true, false),
        (true, false, false),
    ] {
        let mut p = small_project();
        p.settings.texture = texture;
        p.settings.shading = shading;
        p.settings.show_template = show_template;
        let link = share_link::encode(&p, ShareOptions::default()).unwrap();
        let (back, notes) = share_link::decode(&link.fragment).unwrap();
        assert!(notes.is_empty(), "{notes:?}");
        let s = &back.settings;
        assert_eq!(
            (s.texture, s.shading, s.show_template),
            (texture, shading, show_template)
        );
        // Everything else is as it was.
        assert_eq!(
            (s.tempo_bpm, s.metronome, s.record_mode, s.view),
            (
                p.settings.tempo_bpm,
                p.settings.metronome,
                p.settings.record_mode,
                p.settings.view
            )
        );
        // One byte more than the link with the default looks.
        assert_eq!(
            share_link::payload(&p, none).unwrap().len(),
            before.len() + 1
        );
        assert_eq!(
            share_link::encode(&back, ShareOptions::default())
                .unwrap()
                .fragment,
            link.fragment
        );
    }
    // The default looks add nothing: links made before this field decode to the defaults.
    let (back, _) = share_link::project_from_payload(&before).unwrap();
    assert!(back.settings.shading && back.settings.show_template && !back.settings.texture);

    // A looks byte with bits this version does not know, or none set, is refused.
    let with = |texture: bool| {
        let mut p = small_project();
        p.settings.texture = texture;
        p.settings.shading = texture;
        share_link::payload(&p, none).unwrap()
    };
    let (a, b) = (with(true), with(false));
    let at = (0..a.len()).find(|&i| a[i] != b[i]).unwrap();
    assert_eq!((a[at], b[at]), (1, 2), "the looks byte");
    for bad in [0u8, 8, 0x80] {
        let mut c = a.clone();
        c[at] = bad;
        let err = share_link::project_from_payload(&c).unwrap_err();
        assert!(
            matches!(&err, ShareLinkError::Invalid(m) if m.contains("looks")),
            "{bad:#x}: {err:?}"
        );
    }
}
