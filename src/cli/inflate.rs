//! `mm inflate`: sketch → model file plus one JSON line of statistics.

use super::{load_sketch, Args};
use crate::clock::{Clock, SystemClock};
use crate::mesh::crease::crease_report;
use crate::mesh::topology::analyze;
use crate::mesh::Model;
use crate::reconstruct::{reconstruct, PartWarning};
use crate::solver::{ArapL, SolverParams};
use serde_json::{json, Map, Value};

/// Per-part vertex counts by name, for the statistics line.
pub fn part_vertex_counts(model: &Model) -> Map<String, Value> {
    let mut counts = vec![0usize; model.parts.len()];
    for &p in &model.vertex_part {
        counts[p as usize] += 1;
    }
    model
        .parts
        .iter()
        .zip(counts)
        .filter(|(_, c)| *c > 0)
        .map(|(p, c)| (p.name.clone(), Value::from(c)))
        .collect()
}

/// The statistics object printed by `mm inflate`.
pub fn statistics(model: &Model, ms: Value, warnings: &[PartWarning]) -> Value {
    let topo = analyze(model.vertex_count(), &model.faces);
    let crease = crease_report(model);
    json!({
        "vertices": topo.vertices,
        "faces": topo.faces,
        "components": topo.components,
        "boundary_edges": topo.boundary_edges,
        "nonmanifold_edges": topo.nonmanifold_edges,
        "nonmanifold_vertices": topo.nonmanifold_vertices,
        "misoriented_edges": topo.misoriented_edges,
        "euler_characteristic": topo.euler_characteristic,
        "volume_px3": model.volume(),
        "crease_p99_deg": crease.all.p99_deg,
        "crease_max_deg": crease.all.max_deg,
        "crease": crease,
        "parts": part_vertex_counts(model),
        "ms": ms,
        "warnings": warnings,
    })
}

/// Puts the inflated model in its drawn depth order with ARAP-L (no pins): depth QP frames
/// until the layering holds and nothing moves.
pub fn settle_depth(
    model: Model,
    params: SolverParams,
    clock: &dyn Clock,
) -> Result<(ArapL, Value), String> {
    let mut solver =
        ArapL::new(model, params).map_err(|e| format!("the depth solver could not start: {e}"))?;
    let (frames, last) = solver
        .settle(SETTLE_FRAMES, SETTLE_TOLERANCE, clock)
        .map_err(|e| format!("settling the depth order failed: {e}"))?;
    let info = json!({
        "frames": frames,
        "max_violation_px": last.max_violation,
        "active_constraints": last.active_constraints,
        "converged": last.converged,
    });
    Ok((solver, info))
}

/// Most frames `settle_depth` takes, and the mean displacement (px) that counts as at rest.
pub const SETTLE_FRAMES: usize = 60;
pub const SETTLE_TOLERANCE: f64 = 0.01;

pub fn run(args: &[String]) -> Result<(), String> {
    let a = Args::parse(args, &["out", "space", "density", "settle"], &[])?;
    let [input] = a.positional.as_slice() else {
        return Err(format!("inflate needs one sketch file\n{}", super::USAGE));
    };
    let out = a
        .value("out")
        .ok_or("inflate needs --out MODEL.obj|MODEL.glb")?;
    let space = a.space()?;
    let settle = a.value("settle").unwrap_or("depth");
    if settle != "none" && settle != "depth" {
        return Err(format!("--settle must be none or depth, not \"{settle}\""));
    }
    let params = a.reconstruct_params()?;
    let clock = SystemClock::default();
    let t0 = clock.now_ms();
    let sketch = load_sketch(input)?;
    let parse_ms = clock.now_ms() - t0;
    let rec = reconstruct(&sketch, &params, &clock).map_err(|e| e.to_string())?;
    let mut model = rec.model;
    let mut settle_ms = 0.0;
    let mut settle_info = Value::Null;
    if settle == "depth" {
        let t = clock.now_ms();
        let (solver, info) = settle_depth(model, SolverParams::default(), &clock)?;
        model = solver.posed_model();
        settle_ms = clock.now_ms() - t;
        settle_info = info;
    }
    let t1 = clock.now_ms();
    super::write_model(&model, out, space)?;
    let write_ms = clock.now_ms() - t1;
    let t = rec.times;
    let ms = json!({
        "parse": parse_ms,
        "cleanup": t.cleanup,
        "triangulation": t.triangulation,
        "stitching": t.stitching,
        "laplacian": t.laplacian,
        "factorisation": t.factorisation,
        "solve": t.solve,
        "seam_closing": t.seam_closing,
        "settle": settle_ms,
        "write": write_ms,
        "total": parse_ms + t.total() + settle_ms,
    });
    let mut stats = statistics(&model, ms, &rec.warnings);
    stats["settle"] = settle_info;
    super::emit(&stats.to_string())
}
