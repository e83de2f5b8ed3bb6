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

pub fn run(args: &[String]) -> Result<(), String> {
    let a = Args::parse(args, &["runs"], &["json"])?;
    let runs = a.number("runs")?.map(|r| r as usize).unwrap_or(15).max(1);
    let text = match a.positional.first() {
        Some(path) => {
            std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"))?
        }
        None => QUADRUPED.to_string(),
    };
    let rows = modeling_rows(&text, runs)?;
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
