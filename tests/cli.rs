//! The `mm` command line, run as a process: outputs, statistics line, exit codes.

mod common;

use common::mm;
use monster_mash::formats::obj::read_obj;
use monster_mash::mesh::topology::analyze;
use std::path::PathBuf;
use std::process::Command;

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mm-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

const FIXTURE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/quadruped.json");

#[test]
fn inflate_writes_a_closed_obj_with_named_groups_and_a_statistics_line() {
    let out = tmp("q.obj");
    let (code, stdout, stderr) = mm(&[
        "inflate",
        FIXTURE,
        "--out",
        out.to_str().unwrap(),
        "--space",
        "canvas",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let stats: serde_json::Value = serde_json::from_str(stdout.trim()).expect("one JSON line");
    for key in [
        "vertices",
        "faces",
        "components",
        "boundary_edges",
        "nonmanifold_edges",
        "parts",
        "ms",
        "warnings",
    ] {
        assert!(stats.get(key).is_some(), "missing {key}: {stats}");
    }
    assert_eq!(stats["components"], 1);
    assert_eq!(stats["boundary_edges"], 0);
    assert!(stats["ms"]["total"].as_f64().unwrap() > 0.0);
    assert_eq!(stats["parts"].as_object().unwrap().len(), 6);

    let text = std::fs::read_to_string(&out).unwrap();
    let (v, f, groups) = read_obj(&text);
    assert_eq!(v.len() as u64, stats["vertices"].as_u64().unwrap());
    let topo = analyze(v.len(), &f);
    assert!(topo.is_clean(), "{topo:?}");
    assert_eq!(topo.euler_characteristic, 2);
    let names: Vec<&str> = groups.iter().map(|(g, _)| g.as_str()).collect();
    for part in [
        "backLegL",
        "backLegR",
        "body",
        "frontLegL",
        "frontLegR",
        "head",
    ] {
        assert!(
            names.contains(&format!("{part}/front").as_str()),
            "{names:?}"
        );
        assert!(
            names.contains(&format!("{part}/back").as_str()),
            "{names:?}"
        );
    }
    // Canvas space: the model lies where it was drawn, front toward −z.
    let min_z = v.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
    let max_z = v.iter().map(|p| p.z).fold(f64::NEG_INFINITY, f64::max);
    assert!(min_z < -20.0 && max_z > 20.0, "{min_z} {max_z}");
    assert!(v
        .iter()
        .all(|p| p.x > 200.0 && p.x < 800.0 && p.y > 150.0 && p.y < 650.0));
}

#[test]
fn inflate_writes_glb_in_export_space() {
    let out = tmp("q.glb");
    let (code, _, stderr) = mm(&["inflate", FIXTURE, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let bytes = std::fs::read(&out).unwrap();
    let gltf = gltf::Gltf::from_slice(&bytes).expect("valid glb");
    let names: Vec<String> = gltf
        .nodes()
        .filter_map(|n| n.name().map(String::from))
        .collect();
    assert_eq!(names.len(), 12, "{names:?}");
    assert!(names.contains(&"body/front".to_string()));
    let mesh = gltf.meshes().next().unwrap();
    let prim = mesh.primitives().next().unwrap();
    let pos = prim.get(&gltf::Semantic::Positions).unwrap();
    assert!(pos.count() > 6000);
    assert_eq!(
        prim.indices().unwrap().data_type(),
        gltf::accessor::DataType::U32,
        "32-bit indices"
    );
    // Export space: metres, centred.
    let (min, max) = (pos.min().unwrap(), pos.max().unwrap());
    for k in 0..3 {
        let (lo, hi) = (min[k].as_f64().unwrap(), max[k].as_f64().unwrap());
        assert!((lo + hi).abs() < 1e-3, "axis {k} not centred: {lo} {hi}");
        assert!(hi < 3.0, "axis {k} not in metres: {hi}");
    }
}

#[test]
fn bad_input_exits_non_zero_with_a_message() {
    let bad = tmp("bad.json");
    std::fs::write(&bad, "{ not json").unwrap();
    let nan = tmp("nan.json");
    std::fs::write(
        &nan,
        r#"{"format":"monster-mash-sketch","version":1,"parts":[{"points":[[1e999,1],[2,2],[3,1]]}]}"#,
    )
    .unwrap();
    let version = tmp("v9.json");
    std::fs::write(
        &version,
        r#"{"format":"monster-mash-sketch","version":9,"parts":[]}"#,
    )
    .unwrap();
    let degenerate = tmp("degenerate.json");
    std::fs::write(
        &degenerate,
        r#"{"format":"monster-mash-sketch","version":1,"parts":[{"name":"dot","points":[[5,5],[5,5],[5,5]]}]}"#,
    )
    .unwrap();
    let o = tmp("never.obj");
    let o = o.to_str().unwrap();
    for (file, expect) in [
        ("/nonexistent/sketch.json", "cannot read"),
        (bad.to_str().unwrap(), "could not be read"),
        (nan.to_str().unwrap(), "non-finite"),
        (version.to_str().unwrap(), "version 9"),
        (degenerate.to_str().unwrap(), "dot"),
    ] {
        let (code, stdout, stderr) = mm(&["inflate", file, "--out", o]);
        assert_ne!(code, 0, "{file}");
        assert!(stderr.contains(expect), "{file}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(stdout.is_empty());
    }
    let (code, _, stderr) = mm(&["inflate", FIXTURE, "--out", o, "--density", "-3"]);
    assert_ne!(code, 0);
    assert!(stderr.contains("positive"), "{stderr}");
}

#[test]
fn one_degenerate_part_is_a_warning_not_a_failure() {
    let s = tmp("partly.json");
    std::fs::write(
        &s,
        r#"{"format":"monster-mash-sketch","version":1,"parts":[
            {"name":"dot","points":[[5,5],[5,5]]},
            {"name":"blob","points":[[100,100],[200,100],[200,200],[100,200]]}]}"#,
    )
    .unwrap();
    let o = tmp("partly.obj");
    let (code, stdout, stderr) =
        mm(&["inflate", s.to_str().unwrap(), "--out", o.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let stats: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    let w = stats["warnings"].as_array().unwrap();
    assert_eq!(w.len(), 1);
    assert_eq!(w[0]["part"], "dot");
    assert_eq!(w[0]["index"], 0);
}

#[test]
fn pose_drags_pins_and_reports_every_frame() {
    let out = tmp("posed.obj");
    let (code, stdout, stderr) = mm(&[
        "pose",
        FIXTURE,
        "--out",
        out.to_str().unwrap(),
        "--space",
        "canvas",
        "--frames",
        "12",
        // A budget no frame reaches, so every frame's QP converges whatever the machine's load.
        "--budget-ms",
        "10000",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let lines: Vec<serde_json::Value> = stdout
        .lines()
        .map(|l| serde_json::from_str(l).expect("json line"))
        .collect();
    assert_eq!(
        lines.len(),
        12 + 1 + 1,
        "frames 0..=12 and the statistics line"
    );
    for (f, l) in lines[..13].iter().enumerate() {
        assert_eq!(l["frame"], f);
        for k in [
            "ms",
            "max_violation_px",
            "active_constraints",
            "numeric_factorizations",
            "energy",
        ] {
            assert!(l.get(k).is_some(), "{l}");
        }
        let expected = if f == 0 { 1 } else { 0 };
        assert_eq!(l["numeric_factorizations"], expected, "frame {f}");
        assert!(l["max_violation_px"].as_f64().unwrap() < 0.01, "{l}");
    }
    let stats = &lines[13];
    assert_eq!(stats["components"], 1);
    assert_eq!(stats["boundary_edges"], 0);
    assert_eq!(stats["pins"], 6);
    let (v, _, _) = read_obj(&std::fs::read_to_string(&out).unwrap());
    // The head pin went from (300, 250) to (220, 190): something is now left of x = 230.
    assert!(v.iter().any(|p| p.x < 230.0), "nothing moved left");
}

#[test]
fn inflate_settles_depth_by_default() {
    let out = tmp("settled.obj");
    let (code, stdout, stderr) = mm(&[
        "inflate",
        FIXTURE,
        "--out",
        out.to_str().unwrap(),
        "--space",
        "canvas",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let stats: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(stats["settle"]["converged"], true, "{stats}");
    assert!(stats["settle"]["max_violation_px"].as_f64().unwrap() < 1e-6);
    assert!(stats["settle"]["active_constraints"].as_u64().unwrap() > 50);
    let (code, stdout, _) = mm(&[
        "inflate",
        FIXTURE,
        "--out",
        out.to_str().unwrap(),
        "--settle",
        "none",
    ]);
    assert_eq!(code, 0);
    let stats: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    assert!(stats["settle"].is_null());
}

#[test]
fn bench_prints_json_rows_for_three_sizes() {
    let (code, stdout, stderr) = mm(&["bench", "--json", "--runs", "1"]);
    // Whole-frame rows are marked by "frame" in their names.
    assert!(stdout.contains("\"solver/frame@"));
    assert_eq!(code, 0, "{stderr}");
    let rows: Vec<serde_json::Value> = stdout
        .lines()
        .map(|l| serde_json::from_str(l).expect("json row"))
        .collect();
    let names: Vec<&str> = rows.iter().map(|r| r["name"].as_str().unwrap()).collect();
    for n in [
        "inflate/total@default",
        "inflate/total@x0.5",
        "inflate/total@x1.4",
        "inflate/triangulation@default",
        "inflate/seam_closing@default",
    ] {
        assert!(names.contains(&n), "{names:?}");
    }
    for r in &rows {
        for k in ["vertices", "runs", "min_ms", "median_ms", "max_ms"] {
            assert!(r.get(k).is_some(), "{r}");
        }
    }
    let v = |n: &str| {
        rows.iter().find(|r| r["name"] == n).unwrap()["vertices"]
            .as_u64()
            .unwrap()
    };
    assert!(v("inflate/total@x0.5") < v("inflate/total@default"));
    assert!(v("inflate/total@default") < v("inflate/total@x1.4"));
}

/// `mm pose … | head -3`: the reader goes away after three lines; mm ends quietly.
#[test]
fn a_closed_output_pipe_ends_quietly() {
    use std::io::{BufRead, BufReader};
    use std::process::Stdio;
    let out = tmp("pipe.obj");
    for args in [
        vec![
            "pose",
            FIXTURE,
            "--out",
            out.to_str().unwrap(),
            "--frames",
            "200",
        ],
        vec!["fuzz", "--count", "60", "--hostile", "0", "--density", "48"],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_mm"))
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("mm runs");
        let stdout = child.stdout.take().unwrap();
        let mut lines = BufReader::new(stdout).lines();
        if args[0] == "pose" {
            for _ in 0..3 {
                lines.next().expect("a line").expect("readable");
            }
        }
        drop(lines);
        let result = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert!(
            result.status.success(),
            "{args:?}: {:?} {stderr}",
            result.status
        );
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert!(stderr.is_empty(), "{args:?}: {stderr}");
    }
}

#[test]
fn fuzz_prints_one_line_of_counts() {
    let (code, stdout, stderr) = mm(&[
        "fuzz",
        "--count",
        "12",
        "--seed",
        "40",
        "--hostile",
        "18",
        "--density",
        "30",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 1, "{stdout}");
    let v: serde_json::Value = serde_json::from_str(lines[0]).unwrap();
    assert_eq!(v["characters"], 12);
    assert_eq!(v["hostile"], 18);
    assert_eq!(v["seed"], 40);
    assert_eq!(v["failures"], 0, "{v}");
    let counted = ["models", "warnings", "messages"]
        .iter()
        .map(|k| v[k].as_u64().unwrap())
        .sum::<u64>();
    assert_eq!(counted, 30, "{v}");
    assert!(
        v["messages"].as_u64().unwrap() > 0,
        "hostile files include refusals: {v}"
    );
    assert_eq!(v["hostile_kinds"].as_object().unwrap().len(), 18);
    assert!(v.get("crease").is_none(), "only with --crease: {v}");
    let (code, stdout, stderr) = mm(&[
        "fuzz",
        "--count",
        "8",
        "--seed",
        "40",
        "--hostile",
        "0",
        "--density",
        "30",
        "--crease",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    let c = &v["crease"];
    let built = ["models", "warnings"]
        .iter()
        .map(|k| v[k].as_u64().unwrap())
        .sum::<u64>();
    assert_eq!(c["models"].as_u64(), Some(built), "{v}");
    let (median, worst) = (
        c["p99_deg_median"].as_f64().unwrap(),
        c["p99_deg_worst"].as_f64().unwrap(),
    );
    assert!(
        0.0 < median && median <= worst && worst <= c["max_deg_worst"].as_f64().unwrap(),
        "{c}"
    );
    assert!(c["max_deg_worst"].as_f64().unwrap() <= 180.0, "{c}");
    let seed = c["p99_deg_worst_seed"].as_u64().unwrap();
    assert!((40..48).contains(&seed), "{c}");
    assert_eq!(c["settled"], false, "{c}");
    // After the depth settle: the same characters, other figures (the settle moves the
    // surface), and none of these two folded (they were, before the crotch rule).
    let fuzz_creases = |count: &str, seed: &str, extra: &[&str]| {
        let mut args = vec![
            "fuzz",
            "--count",
            count,
            "--seed",
            seed,
            "--hostile",
            "0",
            "--crease",
        ];
        args.extend_from_slice(extra);
        let (code, stdout, stderr) = mm(&args);
        assert_eq!(code, 0, "{stderr}");
        let v: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
        v["crease"].clone()
    };
    let (rest, settled) = (
        fuzz_creases("1", "8", &[]),
        fuzz_creases("1", "8", &["--settle"]),
    );
    assert_eq!(settled["settled"], true, "{settled}");
    assert_eq!(settled["models"], 1, "{settled}");
    assert_ne!(
        rest["p99_deg_median"], settled["p99_deg_median"],
        "{rest} {settled}"
    );
    assert_eq!(settled["folded_over_150_deg"], 0, "{settled}");
    assert_eq!(settled["folded_seen_from_the_front"], 0, "{settled}");
    // Of the folded characters, those with a fold the drawn view shows (what it leaves out is
    // tested in tests/modeling.rs, `the_front_view_figures_leave_out_what_is_covered`).
    let c = fuzz_creases("20", "0", &["--settle"]);
    let (folded, seen) = (
        c["folded_over_150_deg"].as_u64().unwrap(),
        c["folded_seen_from_the_front"].as_u64().unwrap(),
    );
    assert!(seen <= folded, "{c}");
    let (code, _, stderr) = mm(&["fuzz", "--count", "1", "--settle"]);
    assert_ne!(code, 0);
    assert!(stderr.contains("--settle goes with --crease"), "{stderr}");
    let (code, _, stderr) = mm(&["fuzz", "--count", "x"]);
    assert_ne!(code, 0);
    assert!(
        stderr.contains("--count must be a whole number"),
        "{stderr}"
    );
}

#[test]
fn bench_says_how_many_threads_reconstructed_and_one_thread_means_one() {
    let (code, stdout, stderr) = mm(&["bench", "--runs", "1", "--only", "modeling"]);
    assert_eq!(code, 0, "{stderr}");
    let threads = |out: &str| -> usize {
        let line = out
            .lines()
            .find(|l| l.starts_with("threads for the reconstruction: "))
            .unwrap_or_else(|| panic!("no threads line in {out}"));
        line["threads for the reconstruction: ".len()..]
            .split_whitespace()
            .next()
            .and_then(|n| n.parse().ok())
            .expect("a count")
    };
    let expected = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
        .min(monster_mash::parallel::MAX_THREADS);
    assert_eq!(threads(&stdout), expected);
    let (code, stdout, stderr) =
        mm(&["bench", "--runs", "1", "--only", "modeling", "--one-thread"]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(threads(&stdout), 1);
    assert!(stdout.contains("inflate/total@default"));
}
