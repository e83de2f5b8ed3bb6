//! wasm-bindgen tests, run in headless Chromium (`cargo test --target wasm32-unknown-unknown
//! --test wasm`): the core gives the same mesh in wasm as natively, the worker objects'
//! protocol (xy → z exchange) round-trips, and an offscreen render returns the expected pixels.
#![cfg(target_arch = "wasm32")]

use monster_mash::web::workers::{XyWorker, ZWorker};
use wasm_bindgen::JsValue;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

const QUADRUPED: &str = include_str!("fixtures/quadruped.json");
const EXPECTED: &str = include_str!("fixtures/quadruped-mesh.json");

fn get(o: &JsValue, k: &str) -> JsValue {
    js_sys::Reflect::get(o, &JsValue::from_str(k)).unwrap()
}

#[wasm_bindgen_test]
fn core_gives_the_native_mesh() {
    let expected: serde_json::Value = serde_json::from_str(EXPECTED).unwrap();
    let stats = monster_mash::web::reconstruct_stats(QUADRUPED).unwrap();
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
fn worker_objects_round_trip_xy_and_z() {
    let mut xy = XyWorker::new(QUADRUPED, f64::NAN).unwrap();
    let mut z = ZWorker::new(QUADRUPED, f64::NAN).unwrap();
    let mesh = xy.mesh();
    let positions = js_sys::Float32Array::from(get(&mesh, "positions")).to_vec();
    let n = positions.len() / 3;
    // Pin one vertex and drag it 30 px left.
    let v = 0usize;
    xy.set_pins(&[v as f64, positions[0] as f64 - 30.0, positions[1] as f64])
        .unwrap();
    for _ in 0..10 {
        xy.step(50.0).unwrap();
    }
    let moved = xy.xy().to_vec();
    assert_eq!(moved.len(), 2 * n);
    assert!(
        (moved[0] - (positions[0] - 30.0)).abs() < 1e-3,
        "pinned vertex at {}",
        moved[0]
    );
    z.set_xy(&moved);
    let report = z.step(1000.0).unwrap();
    let depth = z.z().to_vec();
    assert_eq!(depth.len(), n);
    assert!(depth.iter().all(|d| d.is_finite()));
    let violation = get(&report, "maxViolation").as_f64().unwrap();
    assert!(violation < 0.01, "violation {violation}");
}

#[wasm_bindgen_test]
async fn offscreen_render_returns_the_expected_pixels() {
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
    let mut scene = monster_mash::web::scene::Scene::create(canvas, true)
        .await
        .unwrap();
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

#[wasm_bindgen_test]
fn timeline_records_plays_and_round_trips_motions() {
    use monster_mash::web::timeline::Timeline;
    let mut tl = Timeline::new();
    tl.set_tracks("[null, null]").unwrap();
    tl.begin_recording(&[1], &[100.0, 100.0], "overwrite")
        .unwrap();
    let mut other = Timeline::new();
    other.set_tracks("[null]").unwrap();
    let e = other
        .begin_recording(&[0], &[0.0, 0.0], "sideways")
        .unwrap_err();
    assert!(e.as_string().unwrap().contains("unknown recording mode"));
    // 500 ms in frames of 1000/60 ms, the pin moving right 1 px per frame.
    for k in 1..=30 {
        tl.record(1000.0 / 60.0, &[100.0 + k as f64, 100.0]);
    }
    tl.end_recording(f64::NAN).unwrap();
    assert_eq!(tl.master(), 1);
    assert!((tl.cycle_ms() - 31.0 / 60.0 * 1000.0).abs() < 1e-6);
    let pos = tl.positions();
    assert!(
        pos.len() == 4
            && pos[0].is_nan()
            && pos[1].is_nan()
            && pos[2].is_finite()
            && pos[3].is_finite(),
        "only pin 1 moves: {pos:?}"
    );
    // The trajectory: closed (gap -1), then x, y per sample.
    let tr = tl.trajectory(1);
    assert_eq!(tr[0], -1.0);
    assert_eq!(tr.len(), 1 + 2 * 31);
    assert!(tl.trajectory(0).is_empty());
    // What the page stores comes back identical.
    let json = tl.tracks_json();
    let mut again = Timeline::new();
    again.set_tracks(&json).unwrap();
    assert_eq!(again.tracks_json(), json);
    // A damaged set is refused with a message, keeping what was there.
    let e = again.set_tracks("[{\"samples\": []}]").unwrap_err();
    assert!(e.as_string().unwrap().contains("no samples"));
    assert_eq!(again.tracks_json(), json);
    assert!(again.set_tracks("not json").is_err());
}
