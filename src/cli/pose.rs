//! `mm pose`: settle the model, bind the sketch's pins, drag the moved ones from `at` to `to`
//! over N frames the way a user's drag would (one solver frame per step, with its budget), let
//! it settle, and write the posed model. One JSON line per frame, then the statistics line.

use super::inflate::{settle_depth, statistics};
use super::{load_sketch, Args};
use crate::clock::{Clock, SystemClock};
use crate::reconstruct::reconstruct;
use crate::solver::pins::{bind, pick_grid, targets};
use crate::solver::{Budget, SolverParams};
use glam::DVec2;
use serde_json::json;

/// The default per-frame budget of a drag (ms): one display frame at 60 Hz (`--budget-ms`).
pub const FRAME_BUDGET_MS: f64 = 16.0;
/// Frames allowed for settling after the drag.
pub const SETTLE_FRAMES: usize = 300;

pub fn run(args: &[String]) -> Result<(), String> {
    let a = Args::parse(
        args,
        &[
            "out",
            "space",
            "rotations",
            "frames",
            "density",
            "budget-ms",
        ],
        &[],
    )?;
    let [input] = a.positional.as_slice() else {
        return Err(format!("pose needs one sketch file\n{}", super::USAGE));
    };
    let out = a
        .value("out")
        .ok_or("pose needs --out POSED.obj|POSED.glb")?;
    let space = a.space()?;
    let mut params = SolverParams::default();
    match a.value("rotations").unwrap_or("planar") {
        "planar" => {}
        "full" => params.full_rotations = true,
        other => {
            return Err(format!(
                "--rotations must be planar or full, not \"{other}\""
            ))
        }
    }
    let budget = a.number("budget-ms")?.unwrap_or(FRAME_BUDGET_MS);
    let frames = a.number("frames")?.map(|f| f as usize).unwrap_or(30).max(1);
    let rparams = a.reconstruct_params()?;
    let clock = SystemClock::default();
    let t0 = clock.now_ms();
    let sketch = load_sketch(input)?;
    let rec = reconstruct(&sketch, &rparams, &clock).map_err(|e| e.to_string())?;
    // The rest shape stays the inflated model (layered regions that are uncovered later must
    // relax back); settling and posing run in the same solver.
    let (mut solver, _) = settle_depth(rec.model, params, &clock)?;
    let settled = solver.posed_model();
    let setup_ms = clock.now_ms() - t0;

    let grid = pick_grid(&settled);
    let mut bound = Vec::new();
    let mut warnings: Vec<serde_json::Value> = rec
        .warnings
        .iter()
        .map(|w| serde_json::to_value(w).unwrap_or_default())
        .collect();
    for (i, pin) in sketch.pins.iter().enumerate() {
        match bind(&settled, &grid, pin) {
            Ok(b) => bound.push((i, b)),
            Err(e) => warnings.push(json!({
                "pin": pin.name.clone().unwrap_or_else(|| format!("pin-{i}")),
                "index": i,
                "message": format!("not bound: {e}"),
            })),
        }
    }
    let at_frame = |f: usize| -> Vec<(crate::solver::pins::PinBinding, Option<DVec2>)> {
        bound
            .iter()
            .map(|&(i, b)| {
                let pin = &sketch.pins[i];
                let to = pin.to.unwrap_or(pin.at);
                let t = f as f64 / frames as f64;
                (b, Some(b.point.truncate() + (to - pin.at) * t))
            })
            .collect()
    };
    let (t, conflicts) = targets(&solver.rest.model, &at_frame(0));
    for (a, b) in conflicts {
        warnings.push(json!({"pin": a, "index": b, "message": "pins hold the same vertex with different targets; the first wins"}));
    }
    solver.set_pins(&t).map_err(|e| e.to_string())?;
    // The energy is asked for separately: a step no longer reports it (nothing shown needs it).
    let frame_log = |frame: usize, r: &crate::solver::StepReport, energy: f64| {
        super::emit(
            &json!({
                "frame": frame,
                "ms": r.ms,
                "max_violation_px": r.max_violation,
                "active_constraints": r.active_constraints,
                "numeric_factorizations": r.numeric_factorizations,
                "energy": energy,
            })
            .to_string(),
        )
    };
    // Frame 0 binds the pins (the one numeric factorisation); frames 1..=N drag.
    let r0 = solver
        .step(Budget::ms(budget), &clock)
        .map_err(|e| e.to_string())?;
    frame_log(0, &r0, solver.energy())?;
    for f in 1..=frames {
        let (t, _) = targets(&solver.rest.model, &at_frame(f));
        solver.set_pins(&t).map_err(|e| e.to_string())?;
        let r = solver
            .step(Budget::ms(budget), &clock)
            .map_err(|e| e.to_string())?;
        frame_log(f, &r, solver.energy())?;
    }
    let t1 = clock.now_ms();
    let (settle_frames, last) = solver
        .settle(SETTLE_FRAMES, 0.01, &clock)
        .map_err(|e| e.to_string())?;
    let settle_ms = clock.now_ms() - t1;
    let posed = solver.posed_model();
    super::write_model(&posed, out, space)?;
    let mut stats = statistics(&posed, json!({"setup": setup_ms, "settle": settle_ms}), &[]);
    stats["warnings"] = json!(warnings);
    stats["pins"] = json!(bound.len());
    stats["settle"] = json!({
        "frames": settle_frames,
        "max_violation_px": last.max_violation,
        "active_constraints": last.active_constraints,
        "converged": last.converged,
    });
    super::emit(&stats.to_string())
}
