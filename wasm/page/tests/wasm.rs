//! wasm-bindgen tests, run in headless Chromium (`cargo test --target wasm32-unknown-unknown
//! --test wasm`): the core gives the same mesh in wasm as natively, the worker objects'
//! protocol (pins bound on the settled model, xy → z exchange) round-trips, their phase times
//! are sound, the editor takes pointer events across the boundary, and an offscreen render
//! returns the expected pixels (on WebGL2: `--features webgl`, as scripts/test.sh runs them;
//! without it, the WebGPU-only module refuses WebGL2 before it touches the canvas).
#![cfg(target_arch = "wasm32")]

use mm_worker::workers::{XyWorker, ZWorker};
use wasm_bindgen::JsValue;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

const QUADRUPED: &str = include_str!("../../../tests/fixtures/quadruped.json");
const EXPECTED: &str = include_str!("../../../tests/fixtures/quadruped-mesh.json");

fn get(o: &JsValue, k: &str) -> JsValue {
    js_sys::Reflect::get(o, &JsValue::from_str(k)).unwrap()
}

#[wasm_bindgen_test]
fn core_gives_the_native_mesh() {
    let expected: serde_json::Value = serde_json::from_str(EXPECTED).unwrap();
    let stats = mm_worker::reconstruct_stats(QUADRUPED).unwrap();
    assert_eq!(
        get(&stats, "vertices").as_f64().unwrap() as u64,
        expected["vertices"].as_u64().unwrap()
    );
    assert_eq!(
        get(&stats, "faces").as_f64().unwrap() as u64,
        expected["faces"].as_u64().unwrap()
    );
    assert_eq!(get(&stats, "components").as_f64().unwrap(), 1.0);
    assert_eq!(get(&stats, "boundaryEdges").as_f64().unwrap(), 0.0);
    let v = get(&stats, "volume").as_f64().unwrap();
    let e = expected["volume_px3"].as_f64().unwrap();
    assert!((v - e).abs() / e < 1e-9, "volume {v} vs native {e}");
}

#[wasm_bindgen_test]
fn worker_objects_bind_pins_on_the_settled_model_and_round_trip_xy_and_z() {
    let mut xy = XyWorker::new(QUADRUPED, f64::NAN, false).unwrap();
    assert!(!xy.full_rotations());
    assert_eq!(xy.rotations().length(), 0, "planar: no rotations cross");
    // Worker z settles the model worker xy built, handed over as bytes.
    let mut z = ZWorker::from_packet(&xy.packet().to_vec()).unwrap();
    assert!(ZWorker::from_packet(&[1, 2, 3]).is_err());
    let mesh = xy.mesh();
    let positions = js_sys::Float32Array::from(get(&mesh, "positions")).to_vec();
    let n = positions.len() / 3;
    // Pins sent before the model is settled are held, then bound on the settled depths.
    let pins =
        r#"{"pins":[{"id":1,"at":[500,340],"to":[470,340]},{"id":2,"at":[990,20],"to":[990,20]}]}"#;
    assert!(xy.set_pins(pins).unwrap().is_empty());
    assert!(!xy.has_pins());
    let lost = xy.settled(&z.z().to_vec()).unwrap();
    assert_eq!(lost, vec![2.0], "nothing is under pin 2");
    assert!(xy.has_pins());
    for _ in 0..10 {
        xy.step(50.0).unwrap();
    }
    let moved = xy.xy().to_vec();
    assert_eq!(moved.len(), 2 * n);
    // The pinned triangle's vertices moved exactly with the pin, 30 px left.
    let exact = (0..n)
        .filter(|&v| {
            (moved[2 * v] - positions[3 * v] + 30.0).abs() < 1e-3
                && (moved[2 * v + 1] - positions[3 * v + 1]).abs() < 1e-3
        })
        .count();
    assert!(exact >= 3, "{exact} vertices followed the pin exactly");
    z.set_xy(&moved);
    let report = z.step(1000.0).unwrap();
    let depth = z.z().to_vec();
    assert_eq!(depth.len(), n);
    assert!(depth.iter().all(|d| d.is_finite()));
    let violation = get(&report, "maxViolation").as_f64().unwrap();
    assert!(violation < 0.01, "violation {violation}");
    assert!(xy.set_pins("not json").is_err());
}

/// The phase times a worker hands out (`takeTimes`, what `scripts/bench-wasm.mjs` prints): each
/// at least zero, together within the steps' own time, the longest seen (the rotation fit and
/// the solves of xy, the layering search of z: a millisecond or more at the default size), and
/// zero once taken.
#[wasm_bindgen_test]
fn worker_phase_times_fit_in_the_steps_and_start_again_once_taken() {
    let phases = |t: &JsValue, names: &[&str]| -> Vec<f64> {
        names.iter().map(|k| get(t, k).as_f64().unwrap()).collect()
    };
    let xy_names = ["rotationFit", "rhs", "backSubstitution"];
    let z_names = [
        "rhs",
        "backSubstitution",
        "correspondence",
        "activeSet",
        "relief",
    ];
    let mut xy = XyWorker::new(QUADRUPED, f64::NAN, false).unwrap();
    let mut z = ZWorker::from_packet(&xy.packet().to_vec()).unwrap();
    xy.settled(&z.z().to_vec()).unwrap();
    xy.set_pins(r#"{"pins":[{"id":1,"at":[500,340],"to":[440,360]}]}"#)
        .unwrap();
    // The settle's and the setup's times are not the steps'.
    xy.take_times();
    z.take_times();
    let (mut xy_ms, mut z_ms) = (0.0, 0.0);
    for _ in 0..5 {
        xy_ms += get(&xy.step(1e9).unwrap(), "ms").as_f64().unwrap();
        z.set_xy(&xy.xy().to_vec());
        z_ms += get(&z.step(1e9).unwrap(), "ms").as_f64().unwrap();
    }
    for (t, names, total, big) in [
        (xy.take_times(), &xy_names[..], xy_ms, &[0, 2][..]),
        (z.take_times(), &z_names[..], z_ms, &[2][..]),
    ] {
        let p = phases(&t, names);
        assert!(p.iter().all(|&x| x.is_finite() && x >= 0.0), "{p:?}");
        let sum: f64 = p.iter().sum();
        assert!(sum <= total + 1e-6, "phases {sum} ms, steps {total} ms");
        for &k in big {
            assert!(p[k] > 0.0, "{} was not timed: {p:?}", names[k]);
        }
    }
    for (t, names) in [
        (xy.take_times(), &xy_names[..]),
        (z.take_times(), &z_names[..]),
    ] {
        assert!(phases(&t, names).iter().all(|&x| x == 0.0), "taken twice");
    }
}

#[wasm_bindgen_test]
fn full_rotation_workers_exchange_rotations_and_depth_and_pose_out_of_the_plane() {
    let pins = r#"{"pins":[{"id":1,"at":[500,340],"to":[500,340]},{"id":2,"at":[600,590],"to":[600,500]},{"id":3,"at":[400,590],"to":[400,590]}]}"#;
    // The same drag solved by a planar pair and by a full pair, as the workers run it.
    let solve = |full: bool| {
        let mut xy = XyWorker::new(QUADRUPED, 40.0, full).unwrap();
        assert_eq!(xy.full_rotations(), full);
        let mut z = ZWorker::from_packet(&xy.packet().to_vec()).unwrap();
        let rest = z.z().to_vec();
        xy.settled(&rest).unwrap();
        xy.set_pins(pins).unwrap();
        for _ in 0..60 {
            xy.step(1000.0).unwrap();
            z.set_xy(&xy.xy().to_vec());
            let rot = xy.rotations().to_vec();
            if full {
                z.set_rotations(&rot);
            }
            z.step(1000.0).unwrap();
            xy.set_z(&z.z().to_vec());
        }
        (
            xy.xy().to_vec(),
            z.z().to_vec(),
            xy.rotations().to_vec(),
            rest,
        )
    };
    let (pxy, pz, prot, prest) = solve(false);
    let (fxy, fz, frot, frest) = solve(true);
    let n = pz.len();
    assert!(prot.is_empty());
    assert_eq!(frot.len(), 4 * n, "a quaternion per vertex");
    assert!(fxy.iter().chain(&fz).chain(&frot).all(|v| v.is_finite()));
    // Unit quaternions, some turning the view axis (planar ones never do).
    let tilt = frot
        .chunks_exact(4)
        .map(|q| {
            let (x, y) = (q[0] as f64, q[1] as f64);
            assert!((q.iter().map(|c| (*c as f64).powi(2)).sum::<f64>() - 1.0).abs() < 1e-3);
            // The angle between R·z and z: 1 − 2(x² + y²) is its cosine.
            (1.0 - 2.0 * (x * x + y * y)).clamp(-1.0, 1.0).acos()
        })
        .fold(0.0, f64::max);
    assert!(
        tilt.to_degrees() > 10.0,
        "largest tilt {}°",
        tilt.to_degrees()
    );
    // The depth answers to those rotations: the two poses differ.
    let dz = (0..n)
        .map(|i| ((fz[i] - frest[i]) - (pz[i] - prest[i])).abs())
        .fold(0.0f32, f32::max);
    assert!(dz > 0.5, "full and planar depth differ by at most {dz} px");
    assert_eq!(pxy.len(), fxy.len());
    // Bad input is ignored, not trusted: a wrong-sized depth or rotation set changes nothing.
    let mut xy = XyWorker::new(QUADRUPED, 40.0, true).unwrap();
    xy.set_z(&[1.0, 2.0]);
    let mut z = ZWorker::from_packet(&xy.packet().to_vec()).unwrap();
    z.set_rotations(&[f32::NAN; 8]);
    assert!(z.step(1000.0).is_ok());
    assert!(z.z().to_vec().iter().all(|v| v.is_finite()));
}

#[wasm_bindgen_test]
fn the_editor_takes_pointer_events_and_hands_back_effects() {
    use mm_page::editor::WebEditor;
    let mut e = WebEditor::new(false);
    e.resize(1200.0, 900.0, 0.0);
    // A circle drawn with the mouse, in screen px.
    let c = e.screen_from_canvas(500.0, 400.0);
    let at = |k: usize| {
        let a = k as f64 / 40.0 * std::f64::consts::TAU;
        (c[0] + 100.0 * a.cos(), c[1] + 100.0 * a.sin())
    };
    let (x, y) = at(0);
    e.pointer_down(1, x, y, 0, "mouse", 0.5, false, false, false, 10.0);
    let mut samples = Vec::new();
    for k in 1..40 {
        let (x, y) = at(k);
        samples.extend([x, y, 0.5]);
    }
    e.pointer_move(1, &samples, 20.0);
    let effects: serde_json::Value = serde_json::from_str(&e.pointer_up(1, 30.0)).unwrap();
    let kinds: Vec<&str> = effects
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["type"].as_str().unwrap())
        .collect();
    assert!(
        kinds.contains(&"autosave") && kinds.contains(&"toolbar"),
        "{kinds:?}"
    );
    let doc: serde_json::Value = serde_json::from_str(&e.document_json()).unwrap();
    assert_eq!(doc["parts"].as_array().unwrap().len(), 1);
    // The build after the last edit, as the workers get it.
    let effects: serde_json::Value = serde_json::from_str(&e.wake(1000.0)).unwrap();
    let build = effects
        .as_array()
        .unwrap()
        .iter()
        .find(|x| x["type"] == "build")
        .expect("a build");
    assert!(build["sketch"].as_str().unwrap().contains("part-0"));
    assert_eq!(e.command("no-such-command", 1000.0), "[]");
    assert!(WebEditor::is_shortcut("z", false, true, false));
    assert!(!WebEditor::is_shortcut("q", false, false, false));
}

fn new_canvas() -> web_sys::HtmlCanvasElement {
    use wasm_bindgen::JsCast;
    let document = web_sys::window().unwrap().document().unwrap();
    let canvas: web_sys::HtmlCanvasElement = document
        .create_element("canvas")
        .unwrap()
        .dyn_into()
        .unwrap();
    canvas.set_width(64);
    canvas.set_height(64);
    document.body().unwrap().append_child(&canvas).unwrap();
    canvas
}

#[cfg(not(feature = "webgl"))]
#[wasm_bindgen_test]
async fn the_webgpu_only_module_refuses_webgl2_and_leaves_the_canvas_free() {
    let canvas = new_canvas();
    let err = match mm_page::scene::Scene::create(canvas.clone(), true).await {
        Ok(_) => panic!("a WebGL2 scene from the WebGPU-only module"),
        Err(e) => e.as_string().unwrap(),
    };
    assert!(err.contains("page-gl"), "{err}");
    // The canvas handed out no context: the WebGL2 module can still take it.
    assert!(canvas.get_context("webgl2").unwrap().is_some());
}

#[cfg(feature = "webgl")]
#[wasm_bindgen_test]
async fn offscreen_render_returns_the_expected_pixels() {
    let canvas = new_canvas();
    let mut scene = mm_page::scene::Scene::create(canvas, true).await.unwrap();
    // A 60 × 60 px square facing the viewer (front: normals toward −z), part 0, in a 100 px view.
    let positions = [
        20.0, 20.0, 0.0, 80.0, 20.0, 0.0, 80.0, 80.0, 0.0, 20.0, 80.0, 0.0,
    ];
    scene.set_model(&positions, &[0, 2, 1, 0, 3, 2], &[0, 0]);
    // clip_from_model: x 0..100 → −1..1, y 0..100 → 1..−1, z → depth 0.5 + z/8000.
    let clip = vec![
        0.02,
        0.0,
        0.0,
        0.0,
        0.0,
        -0.02,
        0.0,
        0.0,
        0.0,
        0.0,
        1.0 / 8000.0,
        0.0,
        -1.0,
        1.0,
        0.5,
        1.0,
    ];
    let view = vec![
        1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    ];
    let px = scene.render_pixels(clip, view, 1.0, 64, 64).await.unwrap();
    assert_eq!(px.len(), 64 * 64 * 4);
    let at = |x: usize, y: usize| &px[(y * 64 + x) * 4..(y * 64 + x) * 4 + 4];
    let centre = at(32, 32);
    // Part 0's colour is warm orange: red over green over blue, fully opaque.
    assert!(
        centre[0] > centre[1] && centre[1] > centre[2],
        "centre {centre:?}"
    );
    assert_eq!(centre[3], 255);
    // Outside the square: the clear colour (transparent, or the page grey when the canvas cannot
    // be composited with alpha).
    let corner = at(2, 2);
    assert!(
        corner[3] == 0 || (corner[0] > 200 && corner[1] > 200 && corner[2] > 200),
        "corner {corner:?}"
    );
}
