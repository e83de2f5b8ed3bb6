//! `mm bench`: per-phase timings of the modeling pipeline and the solver on the quadruped fixture
//! (or a given sketch) at the default density and scaled by 0.5 and 1.4 (and 2 with `--big`),
//! several runs each. `--only modeling|solver` runs one half.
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

/// The sizes the solver benchmark runs: label, sketch scale and whether only `--big` runs it.
/// `x2` is the quadruped scaled by 2 at the default density (about 25,000 vertices): the "big
/// character" of issue 10.
const SOLVER_SIZES: [(&str, f64, bool); 4] = [
    ("default", 1.0, false),
    ("x0.5", 0.5, false),
    ("x1.4", 1.4, false),
    ("x2", 2.0, true),
];

/// Runs the solver benchmark: settle after inflate, then a scripted drag of the fixture's pins
/// (back and forth, so the active set keeps changing) with whole frames of 4 xy iterations plus
/// the layering update and depth QP, and per-phase times per frame. The xy and z halves are
/// timed apart too (`xy_step`, `z_step`: what each worker does per step), and the vertex
/// normals the renderer needs per frame (`normals`, computed by the core's `vertex_normals`).
/// `frame_overlapped` is the same drag with the halves on two cores, frame k's depth beside
/// frame k + 1's xy: the time from one completed frame to the next (as `frame` on one thread).
pub fn solver_rows(text: &str, frames: usize, big: bool) -> Result<Vec<Row>, String> {
    use crate::formats::space::vertex_normals;
    use crate::solver::overlapped::Overlapped;
    use crate::solver::pins::{bind, pick_grid, targets};
    use crate::solver::{ArapL, Budget, SolverParams};
    let clock = SystemClock::default();
    let mut rows = Vec::new();
    for (label, scale, only_big) in SOLVER_SIZES {
        if only_big && !big {
            continue;
        }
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
        let mut xy_ms = Vec::new();
        let mut z_ms = Vec::new();
        let mut normals_ms = Vec::new();
        let mut phases: [(&str, Vec<f64>); 6] = [
            ("rotation_fit", Vec::new()),
            ("rhs", Vec::new()),
            ("back_substitution", Vec::new()),
            ("correspondence", Vec::new()),
            ("active_set", Vec::new()),
            ("relief", Vec::new()),
        ];
        let warmup = 10;
        let iterations = Budget {
            ms: f64::INFINITY,
            iterations: Some(4),
        };
        // 0 → 1 → 0 … along each pin's drag, 40 frames a sweep.
        let pins_at = |f: usize, model: &crate::mesh::Model| {
            let phase = (f % 80) as f64 / 40.0;
            let t = if phase <= 1.0 { phase } else { 2.0 - phase };
            let pins: Vec<_> = bound
                .iter()
                .map(|(b, p)| {
                    let to = p.to.unwrap_or(p.at);
                    (*b, Some(b.point.truncate() + (to - p.at) * t))
                })
                .collect();
            targets(model, &pins).0
        };
        for f in 0..frames + warmup {
            let tg = pins_at(f, &solver.rest.model);
            solver.set_pins(&tg).map_err(|e| e.to_string())?;
            let _ = solver.take_times();
            // One whole frame as `ArapL::step` does it (planar rotations), with each half timed.
            let t0 = clock.now_ms();
            solver
                .xy
                .step(iterations, &clock)
                .map_err(|e| e.to_string())?;
            let t1 = clock.now_ms();
            solver.z.set_xy(&solver.xy.xy);
            solver
                .z
                .step(Budget::ms(f64::INFINITY), &clock)
                .map_err(|e| e.to_string())?;
            let t2 = clock.now_ms();
            let pt = solver.take_times();
            let positions = solver.positions();
            let t3 = clock.now_ms();
            let normals = vertex_normals(&positions, &solver.rest.model.faces);
            let t4 = clock.now_ms();
            std::hint::black_box(normals);
            if f >= warmup {
                frame_ms.push(t2 - t0);
                xy_ms.push(t1 - t0);
                z_ms.push(t2 - t1);
                normals_ms.push(t4 - t3);
                for (p, v) in phases.iter_mut().zip([
                    pt.rotation_fit,
                    pt.rhs,
                    pt.back_substitution,
                    pt.correspondence,
                    pt.active_set,
                    pt.relief,
                ]) {
                    p.1.push(v);
                }
            }
        }
        // The same drag with the halves overlapped (frame k's depth beside frame k + 1's xy,
        // as the page's two workers run them): the time between completed frames.
        let mut overlapped = Overlapped::new(solver);
        let mut interval_ms = Vec::new();
        for f in 0..frames + warmup + 1 {
            let tg = pins_at(f, &overlapped.solver().rest.model);
            let t0 = clock.now_ms();
            let done = overlapped
                .frame(&tg, iterations, &clock)
                .map_err(|e| e.to_string())?;
            if f > warmup && done.is_some() {
                interval_ms.push(clock.now_ms() - t0);
            }
        }
        for (name, samples) in phases {
            rows.push(Row {
                name: format!("solver/{name}@{label}"),
                vertices,
                samples,
            });
        }
        for (name, samples) in [
            ("xy_step", xy_ms),
            ("z_step", z_ms),
            ("normals", normals_ms),
            ("frame", frame_ms),
            ("frame_overlapped", interval_ms),
        ] {
            rows.push(Row {
                name: format!("solver/{name}@{label}"),
                vertices,
                samples,
            });
        }
    }
    Ok(rows)
}

pub fn run(args: &[String]) -> Result<(), String> {
    let a = Args::parse(args, &["runs", "only"], &["json", "big", "one-thread"])?;
    let runs = a.number("runs")?.map(|r| r as usize).unwrap_or(15).max(1);
    let (modeling, solver) = match a.value("only") {
        None => (true, true),
        Some("modeling") => (true, false),
        Some("solver") => (false, true),
        Some(other) => {
            return Err(format!(
                "--only must be modeling or solver, not \"{other}\""
            ))
        }
    };
    let text = match a.positional.first() {
        Some(path) => {
            std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"))?
        }
        None => QUADRUPED.to_string(),
    };
    // `--one-thread`: everything in order on one core, as in a browser worker.
    let one_thread = a.has("one-thread");
    let measure = || -> Result<(Vec<Row>, usize), String> {
        let mut rows = Vec::new();
        if modeling {
            rows.extend(modeling_rows(&text, runs)?);
        }
        if solver {
            rows.extend(solver_rows(&text, (runs * 4).max(20), a.has("big"))?);
        }
        Ok((rows, crate::parallel::threads()))
    };
    let (rows, threads) = if one_thread {
        crate::parallel::in_order(measure)?
    } else {
        measure()?
    };
    print_rows(&rows, a.has("json"));
    if !a.has("json") {
        println!("threads for the reconstruction: {threads} (a browser worker uses 1)");
    }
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
    // Steps per second of each half: what a worker can do at most, one step after another.
    let rates: Vec<String> = rows
        .iter()
        .filter(|r| r.name.contains("/xy_step@") || r.name.contains("/z_step@"))
        .map(|r| {
            let (_, med, _) = r.stats();
            format!(
                "{} {:.0}/s",
                r.name.trim_start_matches("solver/"),
                1000.0 / med.max(1e-9)
            )
        })
        .collect();
    if !rates.is_empty() {
        println!("steps per second (1000 / median): {}", rates.join(", "));
    }
}
