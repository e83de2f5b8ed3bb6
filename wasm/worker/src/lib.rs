//! The workers' wasm module: reconstruction and the two halves of ARAP-L (`workers.rs`), with no
//! renderer in it; and the export baker (`export.rs`).

pub mod export;
pub mod workers;

pub use mm_bridge::{inject_panic, install as install_panic_hook};
use monster_mash::reconstruct::{reconstruct, ReconstructParams};
use monster_mash::sketch::format;
use wasm_bindgen::prelude::*;

/// Reconstructs a sketch (interchange JSON) and returns `{vertices, faces, components,
/// boundaryEdges, volume, warnings}`, for tests that compare the wasm core with the native one.
#[wasm_bindgen(js_name = reconstructStats)]
pub fn reconstruct_stats(sketch_json: &str) -> Result<JsValue, JsValue> {
    let sketch = format::parse(sketch_json).map_err(mm_bridge::err)?;
    let rec = reconstruct(&sketch, &ReconstructParams::default(), &mm_bridge::clock())
        .map_err(mm_bridge::err)?;
    let topo = monster_mash::mesh::topology::analyze(rec.model.vertex_count(), &rec.model.faces);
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
