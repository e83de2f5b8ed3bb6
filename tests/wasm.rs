//! wasm-bindgen tests, run in headless Chromium (`cargo test --target wasm32-unknown-unknown
//! --test wasm`): the core gives the same mesh in wasm as natively, and the worker objects'
//! protocol (xy → z exchange) round-trips.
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
