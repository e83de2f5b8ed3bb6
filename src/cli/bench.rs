//! `mm bench`: per-phase timings of the modeling pipeline on the quadruped fixture (or a given
//! sketch) at the default density and scaled by 0.5 and 1.4, several runs each.
//!
//! Plain output is a table; `--json` prints one object per line:
//! `{"name", "vertices", "runs", "min_ms", "median_ms", "max_ms"}`.

use super::Args;
use crate::clock::{Clock, SystemClock};
use crate::reconstruct::{reconstruct, ReconstructParams};
use crate::sketch::format;
use serde_json::json;

/// The fixture the benchmark uses when given no sketch (the reference's own test character).
pub const QUADRUPED: &str = include_str!("../../tests/fixtures/quadruped.json");

/// One benchmark row.
#[derive(Debug, Clone)]
pub struct Row {
    pub name: String,
    pub vertices: usize,
    pub samples: Vec<f64>,
}

impl Row {
    fn stats(&self) -> (f64, f64, f64) {
        let mut s = self.samples.clone();
        s.sort_by(f64::total_cmp);
        let n = s.len();
        if n == 0 {
            return (0.0, 0.0, 0.0);
        }
        let median = if n % 2 == 1 {
            s[n / 2]
        } else {
            0.5 * (s[n / 2 - 1] + s[n / 2])
        };
        (s[0], median, s[n - 1])
    }

    pub fn json(&self) -> serde_json::Value {
        let (min, median, max) = self.stats();
        json!({
            "name": self.name,
            "vertices": self.vertices,
            "runs": self.samples.len(),
            "min_ms": round3(min),
            "median_ms": round3(median),
            "max_ms": round3(max),
        })
    }
}

fn round3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

/// Runs the modeling benchmark: rows per phase and a total per size.
pub fn modeling_rows(text: &str, runs: usize) -> Result<Vec<Row>, String> {
    let clock = SystemClock::default();
    let mut rows = Vec::new();
    for (label, scale) in [("default", 1.0), ("x0.5", 0.5), ("x1.4", 1.4)] {
        let mut phase: Vec<(&str, Vec<f64>)> = [
            "parse",
            "cleanup",
            "triangulation",
            "stitching",
            "laplacian",
            "factorisation",
            "solve",
            "seam_closing",
        ]
        .iter()
        .map(|n| (*n, Vec::new()))
        .collect();
        let mut total = Vec::new();
        let mut vertices = 0;
        // The scaled sketch is serialised so every run parses a file of its size.
        let sketch = format::parse(text).map_err(|e| e.to_string())?;
        let scaled_text = format::to_json(&sketch.scaled(scale));
        for run in 0..runs + 1 {
            let t0 = clock.now_ms();
            let sketch = format::parse(&scaled_text).map_err(|e| e.to_string())?;
            let parse = clock.now_ms() - t0;
            let rec = reconstruct(&sketch, &ReconstructParams::default(), &clock)
                .map_err(|e| e.to_string())?;
            let t = rec.times;
            if run == 0 {
                continue; // warm-up
            }
            vertices = rec.model.vertex_count();
            let values = [
                parse,
                t.cleanup,
                t.triangulation,
                t.stitching,
                t.laplacian,
                t.factorisation,
                t.solve,
                t.seam_closing,
            ];
            for (p, v) in phase.iter_mut().zip(values) {
                p.1.push(v);
            }
            total.push(parse + t.total());
        }
        for (name, samples) in phase {
            rows.push(Row {
                name: format!("inflate/{name}@{label}"),
                vertices,
                samples,
            });
        }
        rows.push(Row {
            name: format!("inflate/total@{label}"),
            vertices,
            samples: total,
        });
    }
    Ok(rows)
}

/// Runs the solver benchmark: settle after inflate, then a scripted drag of the fixture's pins
/// (back and forth, so the active set keeps changing) with whole frames of 4 xy iterations plus
/// the layering update and depth QP, and per-phase times per frame.
pub fn solver_rows(text: &str, frames: usize) -> Result<Vec<Row>, String> {
    use crate::solver::pins::{bind, pick_grid, targets};
    use crate::solver::{ArapL, Budget, SolverParams};
    let clock = SystemClock::default();
    let mut rows = Vec::new();
    for (label, scale) in [("default", 1.0), ("x0.5", 0.5), ("x1.4", 1.4)] {
        let sketch = format::parse(text)
            .map_err(|e| e.to_string())?
            .scaled(scale);
        let mut settle = Vec::new();
        let mut whole = Vec::new();
        let mut solver = None;
        for _ in 0..3 {
            let t0 = clock.now_ms();
            let rec = reconstruct(&sketch, &ReconstructParams::default(), &clock)
                .map_err(|e| e.to_string())?;
            let t1 = clock.now_ms();
            let mut s =
                ArapL::new(rec.model, SolverParams::default()).map_err(|e| e.to_string())?;
            s.settle(60, 0.01, &clock).map_err(|e| e.to_string())?;
            let t2 = clock.now_ms();
            settle.push(t2 - t1);
            whole.push(t2 - t0);
            solver = Some(s);
        }
        let Some(mut solver) = solver else { continue };
        let vertices = solver.rest.vertex_count();
        rows.push(Row {
            name: format!("solver/settle@{label}"),
            vertices,
            samples: settle,
        });
        rows.push(Row {
            name: format!("inflate+settle/total@{label}"),
            vertices,
            samples: whole,
        });
        let m = solver.posed_model();
        let grid = pick_grid(&m);
        let bound: Vec<_> = sketch
            .pins
            .iter()
            .filter_map(|p| bind(&m, &grid, p).ok().map(|b| (b, p)))
            .collect();
        let mut frame_ms = Vec::new();
        let mut phases: [(&str, Vec<f64>); 5] = [
            ("rotation_fit", Vec::new()),
            ("rhs", Vec::new()),
            ("back_substitution", Vec::new()),
            ("correspondence", Vec::new()),
            ("active_set", Vec::new()),
        ];
        let warmup = 10;
        for f in 0..frames + warmup {
            // 0 → 1 → 0 … along each pin's drag, 40 frames a sweep.
            let phase = (f % 80) as f64 / 40.0;
            let t = if phase <= 1.0 { phase } else { 2.0 - phase };
            let pins: Vec<_> = bound
                .iter()
                .map(|(b, p)| {
                    let to = p.to.unwrap_or(p.at);
                    (*b, Some(b.point.truncate() + (to - p.at) * t))
                })
                .collect();
            let (tg, _) = targets(&solver.rest.model, &pins);
            solver.set_pins(&tg).map_err(|e| e.to_string())?;
            let _ = solver.take_times();
            let t0 = clock.now_ms();
            solver
                .step(
                    Budget {
                        ms: f64::INFINITY,
                        iterations: Some(4),
                    },
                    &clock,
                )
                .map_err(|e| e.to_string())?;
            let dt = clock.now_ms() - t0;
            let pt = solver.take_times();
            if f >= warmup {
                frame_ms.push(dt);
                for (p, v) in phases.iter_mut().zip([
                    pt.rotation_fit,
                    pt.rhs,
                    pt.back_substitution,
                    pt.correspondence,
                    pt.active_set,
                ]) {
                    p.1.push(v);
                }
            }
        }
        for (name, samples) in phases {
            rows.push(Row {
                name: format!("solver/{name}@{label}"),
                vertices,
                samples,
            });
        }
        rows.push(Row {
            name: format!("solver/frame@{label}"),
            vertices,
            samples: frame_ms,
        });
    }
    Ok(rows)
}

pub fn run(args: &[String]) -> Result<(), String> {
    let a = Args::parse(args, &["runs"], &["json"])?;
    let runs = a.number("runs")?.map(|r| r as usize).unwrap_or(15).max(1);
    let text = match a.positional.first() {
        Some(path) => {
            std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"))?
        }
        None => QUADRUPED.to_string(),
    };
    let mut rows = modeling_rows(&text, runs)?;
    rows.extend(solver_rows(&text, (runs * 4).max(20))?);
    print_rows(&rows, a.has("json"));
    Ok(())
}

/// Prints rows as JSON lines or as an aligned table.
pub fn print_rows(rows: &[Row], as_json: bool) {
    if as_json {
        for r in rows {
            println!("{}", r.json());
        }
        return;
    }
    println!(
        "{:<36} {:>8} {:>5} {:>10} {:>10} {:>10}",
        "name", "vertices", "runs", "min ms", "median ms", "max ms"
    );
    for r in rows {
        let (min, med, max) = r.stats();
        println!(
            "{:<36} {:>8} {:>5} {:>10.3} {:>10.3} {:>10.3}",
            r.name,
            r.vertices,
            r.samples.len(),
            min,
            med,
            max
        );
    }
}
