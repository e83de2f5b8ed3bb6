//! The browser layer: wasm-bindgen entry points for the page and the two solver workers. It
//! translates between JS values and the core; it decides nothing the core could.

pub mod editor;
pub mod metronome;
pub mod panic;
pub mod scene;
pub mod workers;

use crate::reconstruct::{reconstruct, ReconstructParams};
use crate::sketch::format;
use wasm_bindgen::prelude::*;

/// Milliseconds from `performance.now()` (window or worker).
pub fn now_ms() -> f64 {
    js_sys::Reflect::get(&js_sys::global(), &JsValue::from_str("performance"))
        .ok()
        .and_then(|p| p.dyn_into::<web_sys::Performance>().ok())
        .map(|p| p.now())
        .unwrap_or(0.0)
}

/// The caller's clock for budgets, as the core wants it.
pub fn clock() -> impl Fn() -> f64 {
    now_ms
}

/// Reconstructs a sketch (interchange JSON) and returns `{vertices, faces, components,
/// boundaryEdges, warnings}`, for tests that compare the wasm core with the native one.
#[wasm_bindgen(js_name = reconstructStats)]
pub fn reconstruct_stats(sketch_json: &str) -> Result<JsValue, JsValue> {
    let sketch = format::parse(sketch_json).map_err(|e| JsValue::from_str(&e.to_string()))?;
    let rec = reconstruct(&sketch, &ReconstructParams::default(), &clock())
        .map_err(|e| JsValue::from_str(&e.to_string()))?;
    let topo = crate::mesh::topology::analyze(rec.model.vertex_count(), &rec.model.faces);
    let out = js_sys::Object::new();
    let set = |k: &str, v: JsValue| {
        let _ = js_sys::Reflect::set(&out, &JsValue::from_str(k), &v);
    };
    set("vertices", (topo.vertices as u32).into());
    set("faces", (topo.faces as u32).into());
    set("components", (topo.components as u32).into());
    set("boundaryEdges", (topo.boundary_edges as u32).into());
    set("volume", rec.model.volume().into());
    set("warnings", (rec.warnings.len() as u32).into());
    Ok(out.into())
}
