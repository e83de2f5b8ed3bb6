//! Regression scenes as folders (`tests/scenes/<name>/sketch.json` and `expect.json`), replayed
//! natively: each sketch is modelled and settled, and the figures its `expect.json` names are
//! checked within the tolerances written beside them. A scene marked `known_failure` must still
//! fail — the test fails loudly the day it starts to pass, so the mark is taken off.
//!
//! `expect.json` fields (all optional but `note`): `density` (px), `vertices` ([min, max]),
//! `components`, `boundary_edges`, `nonmanifold_edges`, `warnings` (count), `volume_px3`
//! ([min, max]), `silhouette_iou_min` (front view against the drawn outlines, 1 px raster),
//! `settle_violation_px_max` (after settling the depth order), `known_failure`, `note`.

mod common;

use common::{drawn_union, iou, Raster};
use glam::DVec2;
use monster_mash::clock::NoClock;
use monster_mash::mesh::topology::analyze;
use monster_mash::reconstruct::{reconstruct, ReconstructParams};
use monster_mash::sketch::format;
use monster_mash::solver::{ArapL, SolverParams};
use serde_json::Value;
use std::path::Path;

fn range(v: &Value) -> Option<(f64, f64)> {
    let a = v.as_array()?;
    Some((a.first()?.as_f64()?, a.get(1)?.as_f64()?))
}

/// Checks one scene; the reasons it does not meet its expectations (empty when it does).
fn check(dir: &Path, expect: &Value) -> Vec<String> {
    let mut out = Vec::new();
    let text = std::fs::read_to_string(dir.join("sketch.json")).expect("sketch.json");
    let sketch = match format::parse(&text) {
        Ok(s) => s,
        Err(e) => return vec![format!("does not parse: {e}")],
    };
    let density = expect["density"].as_f64().unwrap_or(12.0);
    let rec = match reconstruct(&sketch, &ReconstructParams::with_density(density), &NoClock) {
        Ok(r) => r,
        Err(e) => return vec![format!("no model: {e}")],
    };
    let m = &rec.model;
    let topo = analyze(m.vertex_count(), &m.faces);
    let mut want = |name: &str, got: f64| {
        if let Some(w) = expect[name].as_f64() {
            if got != w {
                out.push(format!("{name}: {got}, expected {w}"));
            }
        } else if let Some((lo, hi)) = range(&expect[name]) {
            if !(lo..=hi).contains(&got) {
                out.push(format!("{name}: {got}, expected {lo}..={hi}"));
            }
        }
    };
    want("vertices", m.vertex_count() as f64);
    want("components", topo.components as f64);
    want("boundary_edges", topo.boundary_edges as f64);
    want("nonmanifold_edges", topo.nonmanifold_edges as f64);
    want("warnings", rec.warnings.len() as f64);
    want("volume_px3", m.volume());
    if let Some(min) = expect["silhouette_iou_min"].as_f64() {
        let (lo, hi) = monster_mash::geometry::polygon::bounds(
            sketch.parts.iter().flat_map(|p| p.points.iter().copied()),
        );
        let origin = (lo - DVec2::splat(4.0)).floor();
        let size = (hi - origin + DVec2::splat(4.0)).ceil();
        let (w, h) = (size.x as usize, size.y as usize);
        let got = iou(
            &Raster::front_view(m, origin, w, h).covered(),
            &drawn_union(&sketch, origin, w, h),
        );
        if got < min {
            out.push(format!("silhouette IoU {got:.4} < {min}"));
        }
    }
    if let Some(max) = expect["settle_violation_px_max"].as_f64() {
        match ArapL::new(m.clone(), SolverParams::default()) {
            Ok(mut s) => match s.settle(60, 0.01, &NoClock) {
                Ok((_, last)) if last.max_violation <= max => {}
                Ok((_, last)) => out.push(format!(
                    "settled with a violation of {} px > {max}",
                    last.max_violation
                )),
                Err(e) => out.push(format!("settling failed: {e}")),
            },
            Err(e) => out.push(format!("the solver could not start: {e}")),
        }
    }
    out
}

#[test]
fn every_regression_scene_meets_its_expectations() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes");
    let mut dirs: Vec<_> = std::fs::read_dir(&root)
        .expect("tests/scenes")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.join("sketch.json").exists())
        .collect();
    dirs.sort();
    assert!(dirs.len() >= 4, "scenes: {dirs:?}");
    let mut problems = Vec::new();
    for dir in &dirs {
        let name = dir.file_name().unwrap().to_string_lossy().to_string();
        let expect: Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join("expect.json")).expect("expect.json"),
        )
        .expect("expect.json parses");
        assert!(
            expect["note"].is_string(),
            "{name}: expect.json says what it is"
        );
        let failures = check(dir, &expect);
        let known = expect["known_failure"].as_bool().unwrap_or(false);
        match (known, failures.is_empty()) {
            (false, false) => problems.push(format!("{name}: {}", failures.join("; "))),
            (true, true) => problems.push(format!(
                "{name} passes now: take `known_failure` off its expect.json"
            )),
            _ => {}
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
