//! The two solver workers' wasm objects. Each worker reconstructs the model from the same
//! sketch (deterministic, so both hold identical meshes) and owns one half of ARAP-L; they
//! exchange plain position arrays (xy → z over a `MessageChannel`, see `web/worker-*.js`).

use super::{clock, panic};
use crate::mesh::Model;
use crate::reconstruct::{reconstruct, ReconstructParams};
use crate::sketch::{format, Side};
use crate::solver::xy::XySolver;
use crate::solver::z::ZSolver;
use crate::solver::{Budget, RestModel, SolverParams, StepReport};
use glam::DVec2;
use std::sync::Arc;
use wasm_bindgen::prelude::*;

fn err(e: impl std::fmt::Display) -> JsValue {
    JsValue::from_str(&e.to_string())
}

fn set(o: &js_sys::Object, k: &str, v: impl Into<JsValue>) {
    let _ = js_sys::Reflect::set(o, &JsValue::from_str(k), &v.into());
}

fn build(sketch_json: &str, density: f64) -> Result<(Model, Vec<String>, f64), JsValue> {
    panic::install();
    let t0 = super::now_ms();
    let sketch = format::parse(sketch_json).map_err(err)?;
    let params = if density.is_finite() && density > 0.0 {
        ReconstructParams::with_density(density)
    } else {
        ReconstructParams::default()
    };
    let rec = reconstruct(&sketch, &params, &clock()).map_err(err)?;
    let warnings = rec
        .warnings
        .iter()
        .map(|w| format!("{} ({}): {}", w.part, w.index, w.message))
        .collect();
    Ok((rec.model, warnings, super::now_ms() - t0))
}

fn report(r: &StepReport) -> JsValue {
    let o = js_sys::Object::new();
    set(&o, "iterations", r.iterations as u32);
    set(&o, "energy", r.energy);
    set(&o, "maxViolation", r.max_violation);
    set(&o, "active", r.active_constraints as u32);
    set(&o, "factorizations", r.numeric_factorizations as u32);
    set(&o, "displacement", r.displacement);
    set(&o, "converged", r.converged);
    set(&o, "ms", r.ms);
    o.into()
}

/// The mesh as the page needs it: rest positions (xyz, px, model space), triangle indices, per
/// face the part and side (0 front, 1 back), part names, warnings.
fn mesh_object(m: &Model, warnings: &[String], build_ms: f64) -> JsValue {
    let o = js_sys::Object::new();
    let pos: Vec<f32> = m
        .positions
        .iter()
        .flat_map(|p| p.as_vec3().to_array())
        .collect();
    let idx: Vec<u32> = m.faces.iter().flatten().copied().collect();
    let part: Vec<u32> = m
        .face_surface
        .iter()
        .map(|&s| m.surfaces[s as usize].part as u32)
        .collect();
    let side: Vec<u8> = m
        .face_surface
        .iter()
        .map(|&s| u8::from(m.surfaces[s as usize].side == Side::Back))
        .collect();
    set(&o, "positions", js_sys::Float32Array::from(&pos[..]));
    set(&o, "indices", js_sys::Uint32Array::from(&idx[..]));
    set(&o, "facePart", js_sys::Uint32Array::from(&part[..]));
    set(&o, "faceSide", js_sys::Uint8Array::from(&side[..]));
    let names = js_sys::Array::new();
    for p in &m.parts {
        names.push(&JsValue::from_str(&p.name));
    }
    set(&o, "parts", names);
    let w = js_sys::Array::new();
    for s in warnings {
        w.push(&JsValue::from_str(s));
    }
    set(&o, "warnings", w);
    set(&o, "buildMs", build_ms);
    o.into()
}

/// Worker xy: ARAP with pins.
#[wasm_bindgen]
pub struct XyWorker {
    model: Model,
    warnings: Vec<String>,
    build_ms: f64,
    solver: XySolver,
}

#[wasm_bindgen]
impl XyWorker {
    #[wasm_bindgen(constructor)]
    pub fn new(sketch_json: &str, density: f64) -> Result<XyWorker, JsValue> {
        let (model, warnings, build_ms) = build(sketch_json, density)?;
        let rest = Arc::new(RestModel::new(model.clone(), SolverParams::default()));
        let symbolic = rest.analyse().map_err(err)?;
        let solver = XySolver::new(rest, &symbolic).map_err(err)?;
        Ok(XyWorker {
            model,
            warnings,
            build_ms,
            solver,
        })
    }

    /// The rest mesh (see `mesh_object`).
    pub fn mesh(&self) -> JsValue {
        mesh_object(&self.model, &self.warnings, self.build_ms)
    }

    /// Pins as a flat array of (vertex, x, y) triples (px).
    #[wasm_bindgen(js_name = setPins)]
    pub fn set_pins(&mut self, flat: &[f64]) -> Result<(), JsValue> {
        let pins: Vec<(u32, DVec2)> = flat
            .chunks_exact(3)
            .filter(|c| c.iter().all(|v| v.is_finite()) && c[0] >= 0.0)
            .map(|c| (c[0] as u32, DVec2::new(c[1], c[2])))
            .collect();
        self.solver.set_pins(&pins).map_err(err)
    }

    pub fn reset(&mut self) {
        self.solver.reset();
    }

    /// Runs iterations within `budget_ms` (on `performance.now()`).
    pub fn step(&mut self, budget_ms: f64) -> Result<JsValue, JsValue> {
        let r = self
            .solver
            .step(Budget::ms(budget_ms), &clock())
            .map_err(err)?;
        Ok(report(&r))
    }

    /// A copy of the current xy (px), interleaved.
    pub fn xy(&self) -> js_sys::Float32Array {
        let v: Vec<f32> = self
            .solver
            .xy
            .iter()
            .flat_map(|p| [p.x as f32, p.y as f32])
            .collect();
        js_sys::Float32Array::from(&v[..])
    }
}

/// Worker z: depth with the layering constraints.
#[wasm_bindgen]
pub struct ZWorker {
    solver: ZSolver,
}

#[wasm_bindgen]
impl ZWorker {
    /// Builds the model and settles its depth order (xy at rest).
    #[wasm_bindgen(constructor)]
    pub fn new(sketch_json: &str, density: f64) -> Result<ZWorker, JsValue> {
        let (model, _, _) = build(sketch_json, density)?;
        let rest = Arc::new(RestModel::new(model, SolverParams::default()));
        let symbolic = rest.analyse().map_err(err)?;
        let mut solver = ZSolver::new(rest, &symbolic).map_err(err)?;
        for _ in 0..60 {
            let r = solver
                .step(Budget::ms(f64::INFINITY), &clock())
                .map_err(err)?;
            if r.converged && r.displacement < 0.01 {
                break;
            }
        }
        Ok(ZWorker { solver })
    }

    /// The latest xy from worker xy (interleaved px).
    #[wasm_bindgen(js_name = setXy)]
    pub fn set_xy(&mut self, xy: &[f32]) {
        let v: Vec<DVec2> = xy
            .chunks_exact(2)
            .map(|c| DVec2::new(c[0] as f64, c[1] as f64))
            .collect();
        self.solver.set_xy(&v);
    }

    pub fn reset(&mut self) {
        self.solver.reset();
    }

    pub fn step(&mut self, budget_ms: f64) -> Result<JsValue, JsValue> {
        let r = self
            .solver
            .step(Budget::ms(budget_ms), &clock())
            .map_err(err)?;
        Ok(report(&r))
    }

    /// A copy of the current depth (px, into the screen).
    pub fn z(&self) -> js_sys::Float32Array {
        let v: Vec<f32> = self.solver.z.iter().map(|&z| z as f32).collect();
        js_sys::Float32Array::from(&v[..])
    }
}
