//! The two solver workers' wasm objects. Worker xy reconstructs the model and hands it to worker
//! z as a byte packet (one build per edit); each owns one half of ARAP-L. They exchange plain
//! position arrays (xy → z over a `MessageChannel`, see `web/worker-*.js`), and z hands xy the
//! settled depths once, on which xy binds the pins.
//!
//! With full 3D rotations (the project's `settings.rotations: "full"`, paper Fig. 7) the halves
//! are coupled as in [`monster_mash::bake`]: xy fits its rotations on the newest depth it has,
//! and z solves depth with those rotations. So xy also sends its rotations with each xy
//! ([`XyWorker::rotations`] → [`ZWorker::set_rotations`]) and z sends each depth back
//! ([`ZWorker::z`] → [`XyWorker::set_z`]); neither waits for the other. With planar rotations
//! nothing more crosses: xy does not depend on depth.

use glam::DQuat;
use glam::DVec2;
use mm_bridge::{clock, err};
use monster_mash::mesh::Model;
use monster_mash::reconstruct::{reconstruct, ReconstructParams};
use monster_mash::sketch::format;
use monster_mash::sketch::jiggle::Jiggle;
use monster_mash::solver::jiggle::Springs;
use monster_mash::solver::layer_order::LayerOrder;
use monster_mash::solver::pin_set::{PinSet, PinsMessage};
use monster_mash::solver::xy::XySolver;
use monster_mash::solver::z::ZSolver;
use monster_mash::solver::{Budget, PhaseTimes, RestModel, SolverParams, StepReport};
use std::sync::Arc;
use wasm_bindgen::prelude::*;

fn set(o: &js_sys::Object, k: &str, v: impl Into<JsValue>) {
    let _ = js_sys::Reflect::set(o, &JsValue::from_str(k), &v.into());
}

/// A built model, its warnings, the build's ms and each model part's jiggle.
type Built = (Model, Vec<String>, f64, Vec<Option<Jiggle>>);

fn build(sketch_json: &str, density: f64) -> Result<Built, JsValue> {
    mm_bridge::install();
    let t0 = mm_bridge::now_ms();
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
    let jiggle = monster_mash::solver::jiggle::of_sketch(&rec.model, &sketch);
    Ok((rec.model, warnings, mm_bridge::now_ms() - t0, jiggle))
}

/// The model as bytes for worker z (`ZWorker::fromPacket`), to be transferred.
fn packet_bytes(m: &Model) -> js_sys::Uint8Array {
    js_sys::Uint8Array::from(&monster_mash::mesh::packet::encode(m)[..])
}

fn report(r: &StepReport) -> JsValue {
    let o = js_sys::Object::new();
    set(&o, "iterations", r.iterations as u32);
    set(&o, "maxViolation", r.max_violation);
    set(&o, "active", r.active_constraints as u32);
    set(&o, "factorizations", r.numeric_factorizations as u32);
    set(&o, "displacement", r.displacement);
    set(&o, "converged", r.converged);
    set(&o, "ms", r.ms);
    o.into()
}

/// The phase times (ms) a solver half has summed since they were last taken: what
/// `scripts/bench-wasm.mjs` prints per phase, the wasm counterpart of `mm bench`'s.
fn times_object(t: PhaseTimes) -> JsValue {
    let o = js_sys::Object::new();
    set(&o, "rotationFit", t.rotation_fit);
    set(&o, "rhs", t.rhs);
    set(&o, "backSubstitution", t.back_substitution);
    set(&o, "correspondence", t.correspondence);
    set(&o, "activeSet", t.active_set);
    set(&o, "relief", t.relief);
    o.into()
}

/// The mesh as the page needs it: rest positions (xyz, px, model space), triangle indices, per
/// face the part and side (0 front, 1 back), part names, warnings.
fn mesh_object(m: &Model, warnings: &[String], build_ms: f64) -> JsValue {
    let b = monster_mash::editor::BuiltModel::from_model(0, m, warnings.to_vec());
    let o = js_sys::Object::new();
    set(
        &o,
        "positions",
        js_sys::Float32Array::from(&b.positions[..]),
    );
    set(&o, "indices", js_sys::Uint32Array::from(&b.indices[..]));
    set(&o, "facePart", js_sys::Uint32Array::from(&b.face_part[..]));
    set(&o, "faceSide", js_sys::Uint8Array::from(&b.face_side[..]));
    let names = js_sys::Array::new();
    for p in &b.parts {
        names.push(&JsValue::from_str(p));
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

/// The most xy iterations one paced step runs.
pub const XY_ITERATIONS_PER_STEP: usize = 24;

/// Worker xy: ARAP with pins.
#[wasm_bindgen]
pub struct XyWorker {
    model: Model,
    warnings: Vec<String>,
    build_ms: f64,
    solver: XySolver,
    /// The pins, bound on the settled model once z has settled it.
    pins: Option<PinSet>,
    /// The newest pins message, held until the model is settled.
    pending: PinsMessage,
    /// Full 3D rotations (xy fits them on the depth worker z sends back).
    full: bool,
    /// The settled depths (px), where a reset puts the depth xy fits on back.
    settled_z: Vec<f64>,
    /// The depth xy fits full rotations on (px): the newest from worker z.
    depth: Vec<f64>,
    /// Jiggling parts' springs (`None`: no part jiggles), whether they run (the editor's
    /// `jiggle` effect), the `performance.now()` of their last step, and the jiggled xy of it.
    springs: Option<Springs>,
    /// Rest xy (px), what the springs' drivers are measured from.
    rest_xy: Vec<DVec2>,
    jiggle_on: bool,
    jiggle_ms: Option<f64>,
    jiggled: Option<Vec<DVec2>>,
}

/// Worker xy's model before its solver: the packet can go to worker z, and the mesh to the
/// page, while worker xy sets up its half ([`XyWorker::from_build`]) — worker z's set-up and
/// settle then run beside it instead of after it.
#[wasm_bindgen]
pub struct XyBuild {
    built: Built,
}

#[wasm_bindgen]
impl XyBuild {
    /// Builds the model of `sketch_json` at `density` (px; NaN: the default).
    #[wasm_bindgen(constructor)]
    pub fn new(sketch_json: &str, density: f64) -> Result<XyBuild, JsValue> {
        Ok(XyBuild {
            built: build(sketch_json, density)?,
        })
    }

    /// The rest mesh (see `mesh_object`).
    pub fn mesh(&self) -> JsValue {
        let (model, warnings, build_ms, _) = &self.built;
        mesh_object(model, warnings, *build_ms)
    }

    /// The model as bytes for worker z (`ZWorker::fromPacket`), to be transferred.
    pub fn packet(&self) -> js_sys::Uint8Array {
        packet_bytes(&self.built.0)
    }
}

#[wasm_bindgen]
impl XyWorker {
    /// Builds the model of `sketch_json` at `density` (px; NaN: the default) and a solver with
    /// full 3D rotations (`full_rotations`) or rotations about the view axis (one call for
    /// [`XyBuild::new`] and [`Self::from_build`]).
    #[wasm_bindgen(constructor)]
    pub fn new(sketch_json: &str, density: f64, full_rotations: bool) -> Result<XyWorker, JsValue> {
        XyWorker::from_build(XyBuild::new(sketch_json, density)?, full_rotations)
    }

    /// The solver for a built model (which it takes over), with full 3D rotations
    /// (`full_rotations`) or rotations about the view axis.
    #[wasm_bindgen(js_name = fromBuild)]
    pub fn from_build(build: XyBuild, full_rotations: bool) -> Result<XyWorker, JsValue> {
        let (model, warnings, build_ms, jiggle) = build.built;
        let params = SolverParams {
            full_rotations,
            ..SolverParams::default()
        };
        let rest = Arc::new(RestModel::new(model.clone(), params));
        let symbolic = rest.analyse().map_err(err)?;
        let springs = Springs::new(&rest, &jiggle);
        let rest_xy = rest.rest_xy.clone();
        let solver = XySolver::new(rest, &symbolic).map_err(err)?;
        Ok(XyWorker {
            springs,
            rest_xy,
            jiggle_on: false,
            jiggle_ms: None,
            jiggled: None,
            settled_z: model.positions.iter().map(|p| p.z).collect(),
            depth: model.positions.iter().map(|p| p.z).collect(),
            model,
            warnings,
            build_ms,
            solver,
            pins: None,
            pending: PinsMessage::default(),
            full: full_rotations,
        })
    }

    /// Whether this solver uses full 3D rotations.
    #[wasm_bindgen(getter, js_name = fullRotations)]
    pub fn full_rotations(&self) -> bool {
        self.full
    }

    /// The rest mesh (see `mesh_object`).
    pub fn mesh(&self) -> JsValue {
        mesh_object(&self.model, &self.warnings, self.build_ms)
    }

    /// The model as bytes for worker z (`ZWorker::fromPacket`), to be transferred.
    pub fn packet(&self) -> js_sys::Uint8Array {
        packet_bytes(&self.model)
    }

    /// The settled depths from worker z (px): pins bind on the model with them, from now on.
    /// Returns the ids of pins with nothing under them.
    pub fn settled(&mut self, z: &[f32]) -> Result<Vec<f64>, JsValue> {
        if z.len() != self.model.vertex_count() {
            return Err(err("the settled depths do not fit the model"));
        }
        let mut settled = self.model.clone();
        for (p, &d) in settled.positions.iter_mut().zip(z) {
            if d.is_finite() {
                p.z = d as f64;
            }
        }
        self.settled_z = settled.positions.iter().map(|p| p.z).collect();
        self.depth.clone_from(&self.settled_z);
        if self.full {
            self.solver.set_z(&self.depth);
        }
        self.pins = Some(PinSet::new(settled));
        let pending = std::mem::take(&mut self.pending);
        self.apply(pending)
    }

    /// The pins and pulls to hold (JSON of `solver::pin_set::PinsMessage`). Before the model is
    /// settled they are kept and applied then. Returns the ids of pins with nothing under them.
    #[wasm_bindgen(js_name = setPins)]
    pub fn set_pins(&mut self, json: &str) -> Result<Vec<f64>, JsValue> {
        let msg: PinsMessage = serde_json::from_str(json)
            .map_err(|e| err(format!("the pins could not be read ({e})")))?;
        self.apply(msg)
    }

    fn apply(&mut self, msg: PinsMessage) -> Result<Vec<f64>, JsValue> {
        let Some(pins) = self.pins.as_mut() else {
            self.pending = msg;
            return Ok(Vec::new());
        };
        let t = pins.targets(&msg);
        self.pending = msg;
        self.solver.set_pins(&t.targets).map_err(err)?;
        Ok(t.lost.iter().map(|&id| id as f64).collect())
    }

    /// Whether any vertex is held.
    #[wasm_bindgen(getter, js_name = hasPins)]
    pub fn has_pins(&self) -> bool {
        self.solver.pin_count() > 0
    }

    pub fn reset(&mut self) {
        self.solver.reset();
        if let Some(s) = self.springs.as_mut() {
            s.reset();
        }
        self.jiggle_ms = None;
        self.jiggled = None;
        self.depth.clone_from(&self.settled_z);
        if self.full {
            self.solver.set_z(&self.depth);
        }
    }

    /// Breathing: each part's rest-shape factor now (one per model part, 1 = as built; the
    /// editor's `partScales` effect). Out-of-range or non-finite factors count as 1. Worker z
    /// is given the same factors with each xy (`ZWorker::setPartScales`).
    #[wasm_bindgen(js_name = setPartScales)]
    pub fn set_part_scales(&mut self, scales: &[f64]) {
        self.solver.set_part_scales(&sane_scales(scales));
    }

    /// The newest depth from worker z (px, into the screen), which full rotations are fitted
    /// on from the next step; ignored with planar rotations or when it does not fit the model.
    /// A non-finite depth keeps the vertex's last one.
    #[wasm_bindgen(js_name = setZ)]
    pub fn set_z(&mut self, z: &[f32]) {
        if !self.full || z.len() != self.settled_z.len() {
            return;
        }
        for (d, &v) in self.depth.iter_mut().zip(z) {
            if v.is_finite() {
                *d = v as f64;
            }
        }
        self.solver.set_z(&self.depth);
    }

    /// The rotations of the last step for worker z (`ZWorker::setRotations`): a unit
    /// quaternion (x, y, z, w) per vertex with full rotations, empty with planar ones (depth
    /// then keeps the rest's depth differentials and needs none).
    pub fn rotations(&self) -> js_sys::Float32Array {
        if !self.full {
            return js_sys::Float32Array::new_with_length(0);
        }
        let v: Vec<f32> = self
            .solver
            .full_rotations()
            .iter()
            .flat_map(|q| q.to_array().map(|c| c as f32))
            .collect();
        js_sys::Float32Array::from(&v[..])
    }

    /// Runs as many iterations as fit in `budget_ms` (on `performance.now()`), up to
    /// [`XY_ITERATIONS_PER_STEP`]: the worker steps once per frame shown, so the frame's time
    /// goes into convergence.
    pub fn step(&mut self, budget_ms: f64) -> Result<JsValue, JsValue> {
        let budget = Budget {
            ms: budget_ms,
            iterations: Some(XY_ITERATIONS_PER_STEP),
        };
        let mut r = self.solver.step(budget, &clock()).map_err(err)?;
        self.step_springs(&mut r);
        Ok(report(&r))
    }

    /// The phase times (ms) of the steps since the last call (rotation fit, right-hand side,
    /// back-substitution), and starts them again from zero.
    #[wasm_bindgen(js_name = takeTimes)]
    pub fn take_times(&mut self) -> JsValue {
        times_object(std::mem::take(&mut self.solver.times))
    }

    /// Jiggle: whether the springs run (Animate playing) or rest (nothing jiggles).
    #[wasm_bindgen(js_name = setJiggle)]
    pub fn set_jiggle(&mut self, active: bool) {
        self.jiggle_on = active;
        if !active {
            if let Some(s) = self.springs.as_mut() {
                s.reset();
            }
            self.jiggle_ms = None;
            self.jiggled = None;
        }
    }

    /// A copy of the current xy (px), interleaved: jiggled while the springs run.
    pub fn xy(&self) -> js_sys::Float32Array {
        let v: Vec<f32> = self
            .jiggled
            .as_ref()
            .unwrap_or(&self.solver.xy)
            .iter()
            .flat_map(|p| [p.x as f32, p.y as f32])
            .collect();
        js_sys::Float32Array::from(&v[..])
    }
}

impl XyWorker {
    /// Steps the springs by the time since their last step, on the xy just solved; while they
    /// swing, the step's displacement counts their motion so the worker does not sleep.
    fn step_springs(&mut self, r: &mut StepReport) {
        let Some(springs) = self.springs.as_mut().filter(|_| self.jiggle_on) else {
            return;
        };
        let now = mm_bridge::now_ms();
        let dt = self.jiggle_ms.map_or(0.0, |t| (now - t) / 1000.0);
        self.jiggle_ms = Some(now);
        springs.advance(&springs.drivers(&self.rest_xy, &self.solver.xy), dt);
        let jiggled = springs.jiggled(&self.solver.xy);
        if let Some(before) = &self.jiggled {
            r.displacement += monster_mash::solver::xy::mean_displacement(before, &jiggled);
        }
        if !springs.resting() {
            r.displacement = r.displacement.max(0.02);
        }
        self.jiggled = Some(jiggled);
    }
}

/// Depth frames settling may take after a build.
const SETTLE_FRAMES: usize = 60;

/// Worker z: depth with the layering constraints.
#[wasm_bindgen]
pub struct ZWorker {
    solver: ZSolver,
}

#[wasm_bindgen]
impl ZWorker {
    /// Takes the model worker xy built (see `XyWorker::packet`) and settles its depth order (xy
    /// at rest): one build per edit, not one per worker.
    #[wasm_bindgen(js_name = fromPacket)]
    pub fn from_packet(packet: &[u8]) -> Result<ZWorker, JsValue> {
        mm_bridge::install();
        let model = monster_mash::mesh::packet::decode(packet).map_err(err)?;
        let rest = Arc::new(RestModel::new(model, SolverParams::default()));
        let symbolic = rest.analyse().map_err(err)?;
        let mut solver = ZSolver::new(rest, &symbolic).map_err(err)?;
        for _ in 0..SETTLE_FRAMES {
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

    /// The rotations worker xy fitted (`XyWorker::rotations`: x, y, z, w per vertex) for the
    /// next depth solve, with full rotations; empty (or not fitting the model): planar
    /// rotations, depth keeps the rest's depth differentials. A quaternion that is not finite
    /// or not near unit length is taken as no rotation.
    #[wasm_bindgen(js_name = setRotations)]
    pub fn set_rotations(&mut self, q: &[f32]) {
        if q.len() != 4 * self.solver.z.len() {
            self.solver.set_rotations(None);
            return;
        }
        let r: Vec<DQuat> = q
            .chunks_exact(4)
            .map(|c| {
                let q = DQuat::from_xyzw(c[0] as f64, c[1] as f64, c[2] as f64, c[3] as f64);
                if q.is_finite() && (q.length() - 1.0).abs() < 1e-2 {
                    q.normalize()
                } else {
                    DQuat::IDENTITY
                }
            })
            .collect();
        self.solver.set_rotations(Some(&r));
    }

    pub fn reset(&mut self) {
        self.solver.reset();
    }

    /// Breathing: the part factors the xy it was given was solved with (see
    /// `XyWorker::setPartScales`), so depth swells with the outline.
    #[wasm_bindgen(js_name = setPartScales)]
    pub fn set_part_scales(&mut self, scales: &[f64]) {
        self.solver.set_part_scales(&sane_scales(scales));
    }

    /// Layer keys: the depth order to keep from the next step, `[front, behind, slack, …]`
    /// (model part indices; the editor's `layerOrder` effect). Entries that do not name two
    /// parts of the model are dropped; empty: the drawn order.
    #[wasm_bindgen(js_name = setLayerOrder)]
    pub fn set_layer_order(&mut self, pairs: &[f64]) {
        let parts = self.solver.rest_model().model.parts.len();
        self.solver
            .set_layer_order(LayerOrder::from_flat(pairs, parts));
    }

    pub fn step(&mut self, budget_ms: f64) -> Result<JsValue, JsValue> {
        let r = self
            .solver
            .step(Budget::ms(budget_ms), &clock())
            .map_err(err)?;
        Ok(report(&r))
    }

    /// The phase times (ms) of the steps since the last call (right-hand side,
    /// back-substitution, correspondence search, active set, fold easing), and starts them
    /// again from zero.
    #[wasm_bindgen(js_name = takeTimes)]
    pub fn take_times(&mut self) -> JsValue {
        times_object(std::mem::take(&mut self.solver.times))
    }

    /// A copy of the current depth (px, into the screen).
    pub fn z(&self) -> js_sys::Float32Array {
        let v: Vec<f32> = self.solver.z.iter().map(|&z| z as f32).collect();
        js_sys::Float32Array::from(&v[..])
    }
}

/// Part factors from the page: a factor that is not finite or not within 0.5–2 (breathing
/// stays within 0.3 of the volume, so within ±0.1 of size) is taken as 1.
fn sane_scales(scales: &[f64]) -> Vec<f64> {
    scales
        .iter()
        .map(|&s| {
            if s.is_finite() && (0.5..=2.0).contains(&s) {
                s
            } else {
                1.0
            }
        })
        .collect()
}
