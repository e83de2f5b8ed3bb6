//! Hostile sketch files, as text: what a corrupt save, a hand-edited file or a crafted share
//! link can hold. Each must end quickly in a model or a clear message — never a panic, an
//! abort, a hang or NaN.
//!
//! [`file`] picks one of [`KINDS`] by seed; [`file_of_kind`] makes a given one.

use super::characters::character;
use super::Rng;
use crate::sketch::format;
use glam::DVec2;
use serde_json::{json, Value};
use std::f64::consts::TAU;

/// The kinds of hostile file, by name.
pub const KINDS: &[&str] = &[
    "truncated",
    "deep-nesting",
    "huge-numbers",
    "long-stroke",
    "dense-circle",
    "many-parts",
    "too-many-parts",
    "duplicated-points",
    "zero-area",
    "far-pins",
    "giant-part",
    "beyond-limits",
    "wrong-types",
    "garbage",
    "mutated",
    "tangled",
    "tiny",
    "overlapping-slivers",
    "bad-animation",
];

fn file_with(parts: Vec<Value>, pins: Vec<Value>) -> String {
    json!({
        "format": format::FORMAT_NAME,
        "version": format::FORMAT_VERSION,
        "canvas": {"width": 1000, "height": 800},
        "parts": parts,
        "pins": pins,
    })
    .to_string()
}

fn part(name: &str, points: &[DVec2]) -> Value {
    json!({"name": name, "points": points.iter().map(|p| [p.x, p.y]).collect::<Vec<_>>()})
}

fn circle(c: DVec2, r: f64, n: usize) -> Vec<DVec2> {
    (0..n)
        .map(|i| {
            let a = TAU * i as f64 / n as f64;
            c + r * DVec2::new(a.cos(), a.sin())
        })
        .collect()
}

/// A hostile file for `seed` (its kind is chosen by the seed too).
pub fn file(seed: u64) -> (String, &'static str) {
    let kind = KINDS[(seed % KINDS.len() as u64) as usize];
    (file_of_kind(kind, seed), kind)
}

/// A hostile file of the named kind (one of [`KINDS`]).
pub fn file_of_kind(kind: &str, seed: u64) -> String {
    let mut rng = Rng::new(seed ^ 0xBAD_F11E);
    let plain = || format::to_json(&character(seed).sketch);
    match kind {
        "truncated" => {
            let t = plain();
            let cut = rng.int(0, t.len().saturating_sub(1));
            t[..cut].to_string()
        }
        "deep-nesting" => {
            let depth = [100, 1_000, 100_000][rng.int(0, 2)];
            format!(
                "{{\"format\":\"{}\",\"version\":1,\"parts\":[{{\"points\":{}{}}}]}}",
                format::FORMAT_NAME,
                "[".repeat(depth),
                "]".repeat(depth)
            )
        }
        "huge-numbers" => {
            let big = [1e12, 1e100, 1e300, -1.7e308, 1e6 + 1.0, 5e-324][rng.int(0, 5)];
            let mut pts = circle(DVec2::new(500.0, 400.0), 100.0, 50);
            let k = rng.int(0, pts.len() - 1);
            pts[k] = DVec2::new(big, if rng.chance(0.5) { big } else { 400.0 });
            let t = file_with(vec![part("p", &pts)], vec![]);
            if rng.chance(0.3) {
                t.replacen("100.0", "1e999", 1)
            } else {
                t
            }
        }
        "long-stroke" => {
            // 100,000 points of a scribble: a random walk over the canvas.
            let mut p = DVec2::new(500.0, 400.0);
            let step = rng.range(0.5, 20.0);
            let pts: Vec<DVec2> = (0..100_000)
                .map(|_| {
                    p += DVec2::new(rng.normal(step), rng.normal(step));
                    p = p.clamp(DVec2::ZERO, DVec2::new(1000.0, 800.0));
                    p
                })
                .collect();
            file_with(vec![part("scribble", &pts)], vec![])
        }
        "dense-circle" => {
            let r = rng.range(10.0, 400.0);
            let pts = circle(DVec2::new(500.0, 400.0), r, 100_000);
            file_with(vec![part("dense", &pts)], vec![])
        }
        "many-parts" => {
            // 256 parts (the most allowed), all overlapping, half of them open over the rest.
            let parts = (0..crate::sketch::limits::MAX_PARTS)
                .map(|i| {
                    let c = DVec2::new(rng.range(300.0, 700.0), rng.range(250.0, 550.0));
                    let mut pts = circle(c, rng.range(20.0, 200.0), rng.int(10, 200));
                    if i % 2 == 1 {
                        let keep = pts.len() * 2 / 3;
                        pts.truncate(keep.max(3));
                    }
                    part(&format!("p{i}"), &pts)
                })
                .collect();
            file_with(parts, vec![])
        }
        "too-many-parts" => {
            let parts = (0..500)
                .map(|i| {
                    part(
                        &format!("p{i}"),
                        &circle(DVec2::new(2.0 * i as f64, 400.0), 30.0, 20),
                    )
                })
                .collect();
            file_with(parts, vec![])
        }
        "duplicated-points" => {
            let times = rng.int(2, 50);
            let mut pts = Vec::new();
            for p in circle(DVec2::new(500.0, 400.0), rng.range(5.0, 200.0), 60) {
                pts.extend(std::iter::repeat_n(p, times));
            }
            let all_same = vec![DVec2::new(300.0, 300.0); 1000];
            file_with(vec![part("dup", &pts), part("same", &all_same)], vec![])
        }
        "zero-area" => {
            let line: Vec<DVec2> = (0..100)
                .map(|i| DVec2::new(i as f64, 2.0 * i as f64))
                .collect();
            let back_and_forth: Vec<DVec2> = (0..100)
                .map(|i| DVec2::new(if i % 2 == 0 { 10.0 } else { 90.0 }, 50.0))
                .collect();
            let two = vec![DVec2::new(1.0, 1.0), DVec2::new(5.0, 5.0)];
            let body = circle(DVec2::new(500.0, 400.0), 100.0, 80);
            file_with(
                vec![
                    part("line", &line),
                    part("zigzag", &back_and_forth),
                    part("two", &two),
                    part("body", &body),
                ],
                vec![],
            )
        }
        "far-pins" => {
            let far = [1e5, 9.9e5, 1e9, 1e300][rng.int(0, 3)];
            let pins = vec![
                json!({"at": [far, far]}),
                json!({"at": [500, 400], "to": [far, -far]}),
                json!({"at": [500, 400], "motion": {"samples": [[0, 0], [far, far]], "offset": 0, "order": 0}}),
            ];
            let body = circle(DVec2::new(500.0, 400.0), 100.0, 80);
            file_with(vec![part("body", &body)], pins)
        }
        "bad-animation" => {
            // Keys, parents, the loop and the per-part fields: one of them at or past its limits
            // (or none), the rest as a user leaves them, so accepted files are played too.
            let bad = rng.int(0, 9);
            let body = circle(DVec2::new(500.0, 400.0), 100.0, 80);
            let pick = |rng: &mut Rng, hostile: bool, worse: &[f64], fine: &[f64]| {
                let from = if hostile { worse } else { fine };
                from[rng.int(0, from.len() - 1)]
            };
            let t = pick(
                &mut rng,
                bad == 0,
                &[-1.0, 600.5, 1e300],
                &[0.0, 0.5, 599.99],
            );
            let many = if bad == 1 {
                rng.int(513, 700)
            } else {
                rng.int(1, 512)
            };
            let keys: Vec<Value> = (0..many)
                .map(|k| json!({"t": k as f64 / 60.0, "to": [500.0 + (k % 40) as f64, 400.0]}))
                .collect();
            let far = pick(&mut rng, bad == 2, &[1e300, 2e6], &[520.0, 480.0]);
            let parent = pick(&mut rng, bad == 3, &[1.0, 2.0, 99.0, 4e18], &[0.0]) as u64;
            let mut pins = vec![
                json!({"at": [500, 400], "keys": keys}),
                json!({"at": [520, 400], "parent": parent, "keys": [{"t": t, "to": [far, 400]}]}),
                json!({"at": [480, 400], "parent": 1}),
            ];
            if bad == 3 && rng.int(0, 1) == 0 {
                pins[0]["parent"] = json!(2);
            }
            let mut p = part("body", &body);
            let stiffness = pick(
                &mut rng,
                bad == 4,
                &[0.0, -5.0, 1e-300, 1e300],
                &[0.5, 1.0, 3.0],
            );
            p["stiffness"] = json!(stiffness);
            let amplitude = pick(&mut rng, bad == 5, &[5.0, -1.0, 1e300], &[0.0, 0.2, 0.3]);
            let beats = pick(&mut rng, bad == 5, &[0.0, 1.5, 1e9], &[1.0, 4.0]);
            p["breathing"] = json!({"amplitude": amplitude, "beats": beats});
            let springy = pick(&mut rng, bad == 8, &[1.5, -0.1, 1e300], &[0.0, 0.5, 1.0]);
            let damping = pick(
                &mut rng,
                bad == 8,
                &[0.0, 2.0, -1.0, 1e-300],
                &[0.05, 0.3, 1.0],
            );
            p["jiggle"] = json!({"stiffness": springy, "damping": damping});
            let arm = part("arm", &circle(DVec2::new(620.0, 400.0), 40.0, 40));
            let mut f: Value =
                serde_json::from_str(&file_with(vec![p, arm], pins)).unwrap_or_default();
            // Layer keys: a missing part, the same part twice, an empty span, far or too many.
            let (front, behind, from, to, count) = if bad == 7 {
                match rng.int(0, 4) {
                    0 => ("arm", "tail", 0.5, 1.0, 1),
                    1 => ("arm", "arm", 0.5, 1.0, 1),
                    2 => ("arm", "body", 0.5, 0.5, 1),
                    3 => ("arm", "body", 0.5, 1e300, 1),
                    _ => ("arm", "body", 0.5, 1.0, 300),
                }
            } else {
                ("arm", "body", 0.25, 1.0, rng.int(0, 3))
            };
            f["layer_keys"] = json!(vec![
                json!({"front": front, "behind": behind, "from": from, "to": to});
                count
            ]);
            let loop_s = pick(
                &mut rng,
                bad == 6,
                &[0.0, -1.0, 1e-6, 1e9],
                &[1.5, 3.0, 12.0],
            );
            f["loop"] = json!(loop_s);
            f.to_string()
        }
        "giant-part" => {
            let r = [5_000.0, 50_000.0, 400_000.0, 999_000.0][rng.int(0, 3)];
            let n = rng.int(8, 2_000);
            file_with(vec![part("giant", &circle(DVec2::ZERO, r, n))], vec![])
        }
        "beyond-limits" => {
            let c = [DVec2::splat(1e12), DVec2::new(500.0, 400.0)][rng.int(0, 1)];
            let r = [10.0, 1e6, 1e12][rng.int(0, 2)];
            file_with(vec![part("far", &circle(c, r, 100))], vec![])
        }
        "wrong-types" => {
            let cases = [
                r#"{"format":"monster-mash-sketch","version":1,"parts":[{"points":[["a","b"]]}]}"#,
                r#"{"format":"monster-mash-sketch","version":1,"parts":null}"#,
                r#"{"format":"monster-mash-sketch","version":1,"parts":[{"points":[[1,2,3]]}]}"#,
                r#"{"format":"monster-mash-sketch","version":1,"parts":[{"points":[[1,2]],"inflation":"x"}]}"#,
                r#"{"format":"monster-mash-sketch","version":"1","parts":[]}"#,
                r#"{"format":"monster-mash-sketch","version":1,"parts":[{"points":[[0,0],[10,0],[0,10]],"inflation":-1}]}"#,
                r#"{"format":"monster-mash-sketch","version":1,"parts":[{"points":[[0,0],[10,0],[0,10]],"inflation":1e-300}]}"#,
                r#"{"format":"monster-mash-sketch","version":1,"canvas":{"width":-5,"height":1e300},"parts":[]}"#,
                r#"[]"#,
                r#""#,
            ];
            cases[rng.int(0, cases.len() - 1)].to_string()
        }
        "garbage" => {
            let n = rng.int(0, 2_000);
            let alphabet = b"{}[],:\"0123456789.eE-+ abcdefnulltrue\n\t\\";
            let bytes: Vec<u8> = (0..n)
                .map(|_| alphabet[rng.int(0, alphabet.len() - 1)])
                .collect();
            String::from_utf8_lossy(&bytes).into_owned()
        }
        "mutated" => {
            let mut s = character(seed).sketch;
            for _ in 0..rng.int(1, 4) {
                let pi = rng.int(0, s.parts.len() - 1);
                let p = &mut s.parts[pi];
                match rng.int(0, 5) {
                    0 if !p.points.is_empty() => {
                        let k = rng.int(0, p.points.len() - 1);
                        p.points[k] = DVec2::new(rng.range(-9e5, 9e5), rng.range(-9e5, 9e5));
                    }
                    1 => p.inflation = [0.0, -1.0, 1e-300, 1e300, 1e-4, 5e3][rng.int(0, 5)],
                    2 => p.points.truncate(rng.int(0, 3)),
                    3 => p.points.reverse(),
                    4 => {
                        let copy = s.parts[pi].clone();
                        s.parts.push(copy);
                    }
                    _ => {
                        let n = p.points.len();
                        if n > 4 {
                            p.points.swap(rng.int(0, n - 1), rng.int(0, n - 1));
                        }
                    }
                }
            }
            format::to_json(&s)
        }
        "tangled" => {
            // A star with many spikes crossing each other, or a spiral wound many times.
            let n = rng.int(100, 3_000);
            let pts: Vec<DVec2> = if rng.chance(0.5) {
                let k = rng.int(3, 500) as f64;
                (0..n)
                    .map(|i| {
                        let a = TAU * i as f64 / n as f64;
                        DVec2::new(500.0, 400.0)
                            + 300.0 * DVec2::new((k * a).cos(), (a * (k + 1.0)).sin())
                    })
                    .collect()
            } else {
                (0..n)
                    .map(|i| {
                        let a = 40.0 * TAU * i as f64 / n as f64;
                        DVec2::new(500.0, 400.0)
                            + (10.0 + i as f64 * 0.1) * DVec2::new(a.cos(), a.sin())
                    })
                    .collect()
            };
            file_with(vec![part("tangle", &pts)], vec![])
        }
        "tiny" => {
            let r = [1e-9, 1e-3, 0.5, 2.0][rng.int(0, 3)];
            let body = circle(DVec2::new(500.0, 400.0), 100.0, 80);
            file_with(
                vec![
                    part("body", &body),
                    part("tiny", &circle(DVec2::new(500.0, 400.0), r, 30)),
                ],
                vec![],
            )
        }
        _ => {
            // "overlapping-slivers": long thin open strokes, all over one another and a body.
            let mut parts = vec![part("body", &circle(DVec2::new(500.0, 400.0), 200.0, 300))];
            for i in 0..rng.int(20, 200) {
                let a = rng.range(0.0, TAU);
                let d = DVec2::new(a.cos(), a.sin());
                let c = DVec2::new(500.0, 400.0) + d * rng.range(0.0, 150.0);
                let w = rng.range(0.2, 8.0);
                let perp = DVec2::new(-d.y, d.x) * w;
                let l = rng.range(50.0, 400.0);
                let pts = vec![c + perp, c + perp + d * l, c - perp + d * l, c - perp];
                parts.push(part(&format!("s{i}"), &pts));
            }
            file_with(parts, vec![])
        }
    }
}
