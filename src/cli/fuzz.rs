//! `mm fuzz`: models generated characters and hostile files by the thousand and prints one
//! JSON line of counts.
//!
//! ```text
//! mm fuzz [--count N] [--seed S] [--density PX] [--hostile H] [--jobs J] [--dump DIR] [--crease [--settle]]
//! ```
//! `--crease` also reports the generated characters' dihedral statistics at rest (each model's
//! crease p99 and maximum, see [`crate::mesh::crease`], measured inside the case's timing):
//! their median and worst, with seeds (the first [`LISTED_FOLDS`] folded ones), and how many
//! characters have a fold (over 150°) seen from the front, not covered by another face (see
//! [`crate::mesh::crease::CreaseReport::front_view`]). With `--settle`
//! they are measured after the depth settle that puts the parts in their drawn order (what the
//! app shows once a model is built; [`super::inflate::settle_depth`]), and a settle that fails
//! is a failure.
//! Characters use seeds `S, S+1, …, S+N−1`; hostile files (default `H = N/20`) seeds
//! `S, …, S+H−1`, their kind chosen by the seed. A case fails when a character gives no model
//! or loses its body, any model is not closed, oriented, manifold and finite, anything
//! panics, or a case takes longer than [`SLOW_MS`]. The seeds of failures are listed; one is
//! reproduced with `mm fuzz --count 1 --seed SEED --hostile 0` (or `--count 0 --hostile 1`).

use super::Args;
use crate::clock::{Clock, SystemClock};
use crate::fuzz::{characters, check_file, check_sketch_then, hostile, Outcome};
use crate::reconstruct::ReconstructParams;
use crate::sketch::format;
use serde_json::{json, Map, Value};
use std::collections::BTreeMap;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// A case that takes longer than this (ms) counts as a hang.
pub const SLOW_MS: f64 = 2_000.0;
/// Most failing seeds listed in the summary.
const LISTED: usize = 20;
/// Most folded characters' seeds listed in the crease summary.
const LISTED_FOLDS: usize = 50;

#[derive(Default)]
struct Tally {
    models: usize,
    warnings: usize,
    messages: usize,
    failures: usize,
    panics: usize,
    slow: usize,
    total_ms: f64,
    max_ms: f64,
    max_seed: u64,
    failed: Vec<Value>,
    by_kind: BTreeMap<String, ([usize; 3], f64)>,
    /// With `--crease`: each generated character's crease figures, at rest or settled.
    creases: Vec<CreaseFigures>,
}

/// One character's crease figures (degrees), for the summary.
#[derive(Clone, Copy)]
struct CreaseFigures {
    seed: u64,
    p99: f64,
    max: f64,
    /// The largest angle among the edges seen from the front.
    seen_max: f64,
}

#[derive(Clone, Copy)]
enum Case {
    Character(u64),
    Hostile(u64),
}

/// What `mm fuzz` measures of each generated character's model besides its outcome.
#[derive(Clone, Copy, PartialEq)]
enum Creases {
    None,
    AtRest,
    Settled,
}

/// Runs one case; with `creases`, a character's model's crease p99 and maximum (degrees) too.
fn run_case(
    case: Case,
    params: &ReconstructParams,
    clock: &dyn Clock,
    creases: Creases,
) -> (Outcome, String, Option<CreaseFigures>) {
    match case {
        Case::Character(seed) => {
            let c = characters::character(seed);
            let mut figures = None;
            let mut settle_failed = None;
            let mut outcome = check_sketch_then(&c.sketch, params, Some(c.body), clock, &mut |m| {
                let report = match creases {
                    Creases::None => return,
                    Creases::AtRest => crate::mesh::crease::crease_report(m),
                    Creases::Settled => {
                        let solver = crate::solver::SolverParams::default();
                        match super::inflate::settle_depth(m.clone(), solver, clock) {
                            Ok((s, _)) => crate::mesh::crease::crease_report(&s.posed_model()),
                            Err(e) => {
                                settle_failed = Some(e);
                                return;
                            }
                        }
                    }
                };
                figures = Some(CreaseFigures {
                    seed,
                    p99: report.all.p99_deg,
                    max: report.all.max_deg,
                    seen_max: report.front_view.max_deg,
                });
            });
            if let Some(e) = settle_failed {
                outcome = Outcome::Failure(e);
            }
            (outcome, "character".into(), figures)
        }
        Case::Hostile(seed) => {
            let (text, kind) = hostile::file(seed);
            (check_file(&text, params, clock), kind.to_string(), None)
        }
    }
}

fn dump(dir: &str, case: Case) {
    let (name, text) = match case {
        Case::Character(s) => (
            format!("character-{s}.json"),
            format::to_json(&characters::character(s).sketch),
        ),
        Case::Hostile(s) => (format!("hostile-{s}.json"), hostile::file(s).0),
    };
    let _ = std::fs::create_dir_all(dir);
    let _ = std::fs::write(std::path::Path::new(dir).join(name), text);
}

pub fn run(args: &[String]) -> Result<(), String> {
    let a = Args::parse(
        args,
        &["count", "seed", "density", "hostile", "jobs", "dump"],
        &["crease", "settle"],
    )?;
    let creases = match (a.has("crease"), a.has("settle")) {
        (false, false) => Creases::None,
        (true, false) => Creases::AtRest,
        (true, true) => Creases::Settled,
        (false, true) => return Err("--settle goes with --crease".into()),
    };
    let int = |name: &str, default: u64| -> Result<u64, String> {
        match a.value(name) {
            None => Ok(default),
            Some(v) => v
                .parse::<u64>()
                .map_err(|_| format!("--{name} must be a whole number, not \"{v}\"")),
        }
    };
    let count = int("count", 1_000)?;
    let seed = int("seed", 1)?;
    let hostile_count = int("hostile", count / 20)?;
    let jobs = int("jobs", 1)?.clamp(1, 64) as usize;
    let params = a.reconstruct_params()?;
    let dump_dir = a.value("dump").map(str::to_string);

    let cases: Vec<Case> = (0..count)
        .map(|i| Case::Character(seed.wrapping_add(i)))
        .chain((0..hostile_count).map(|i| Case::Hostile(seed.wrapping_add(i))))
        .collect();
    let next = AtomicUsize::new(0);
    let tally = Mutex::new(Tally::default());
    // Panics are counted, not printed (the seeds say where to look).
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let started = SystemClock::default();
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| {
                let clock = SystemClock::default();
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&case) = cases.get(i) else { break };
                    let t0 = clock.now_ms();
                    // With several jobs every core is already busy: each case stays on its
                    // job's thread.
                    let run = || run_case(case, &params, &clock, creases);
                    let result = catch_unwind(AssertUnwindSafe(|| {
                        if jobs > 1 {
                            crate::parallel::in_order(run)
                        } else {
                            run()
                        }
                    }));
                    let ms = clock.now_ms() - t0;
                    let (case_seed, hostile) = match case {
                        Case::Character(s) => (s, false),
                        Case::Hostile(s) => (s, true),
                    };
                    let mut t = match tally.lock() {
                        Ok(t) => t,
                        Err(p) => p.into_inner(),
                    };
                    t.total_ms += ms;
                    if ms > t.max_ms {
                        t.max_ms = ms;
                        t.max_seed = case_seed;
                    }
                    let (failure, kind) = match result {
                        Err(_) => {
                            t.panics += 1;
                            (Some("panic".to_string()), None)
                        }
                        Ok((outcome, kind, creases)) => {
                            if let Some(figures) = creases {
                                t.creases.push(figures);
                            }
                            let slot = match &outcome {
                                Outcome::Model | Outcome::Warnings(_) => 0,
                                Outcome::Message(_) => 1,
                                Outcome::Failure(_) => 2,
                            };
                            if hostile {
                                let k = t.by_kind.entry(kind.clone()).or_default();
                                k.0[slot] += 1;
                                k.1 = k.1.max(ms);
                            }
                            match outcome {
                                Outcome::Model => t.models += 1,
                                Outcome::Warnings(_) => t.warnings += 1,
                                Outcome::Message(_) => t.messages += 1,
                                Outcome::Failure(why) => {
                                    t.failures += 1;
                                    return_failure(&mut t, case_seed, hostile, &why);
                                }
                            }
                            (None, Some(kind))
                        }
                    };
                    if let Some(why) = failure {
                        return_failure(&mut t, case_seed, hostile, &why);
                    }
                    if ms > SLOW_MS {
                        t.slow += 1;
                        let why = format!("took {ms:.0} ms ({})", kind.unwrap_or_default());
                        return_failure(&mut t, case_seed, hostile, &why);
                    }
                    let failed = t.failed.last().is_some_and(|f| {
                        f["seed"] == json!(case_seed) && f["hostile"] == json!(hostile)
                    });
                    drop(t);
                    if failed {
                        if let Some(dir) = &dump_dir {
                            dump(dir, case);
                        }
                    }
                }
            });
        }
    });
    std::panic::set_hook(hook);
    let wall_ms = started.now_ms();
    let t = match tally.into_inner() {
        Ok(t) => t,
        Err(p) => p.into_inner(),
    };
    let n = cases.len().max(1) as f64;
    let by_kind: Map<String, Value> = t
        .by_kind
        .iter()
        .map(|(k, ([ok, msg, fail], max_ms))| {
            let counts = json!({"models": ok, "messages": msg, "failures": fail, "max_ms": max_ms});
            (k.clone(), counts)
        })
        .collect();
    let mut line = json!({
        "characters": count,
        "hostile": hostile_count,
        "seed": seed,
        "density_px": params.density.interior_edge,
        "models": t.models,
        "warnings": t.warnings,
        "messages": t.messages,
        "failures": t.failures + t.panics + t.slow,
        "panics": t.panics,
        "slow": t.slow,
        "mean_ms": t.total_ms / n,
        "max_ms": t.max_ms,
        "max_ms_seed": t.max_seed,
        "wall_ms": wall_ms,
        "failed": t.failed,
        "hostile_kinds": by_kind,
    });
    if creases != Creases::None {
        line["crease"] = crease_summary(t.creases);
        line["crease"]["settled"] = json!(creases == Creases::Settled);
    }
    super::emit(&line.to_string())?;
    if t.failures + t.panics + t.slow > 0 {
        Err(format!(
            "{} case(s) failed; their seeds are listed above",
            t.failures + t.panics + t.slow
        ))
    } else {
        Ok(())
    }
}

fn return_failure(t: &mut Tally, seed: u64, hostile: bool, why: &str) {
    if t.failed.len() < LISTED {
        t.failed
            .push(json!({"seed": seed, "hostile": hostile, "why": why}));
    }
}

/// Median and worst of the characters' crease figures, with the worst ones' seeds.
fn crease_summary(mut c: Vec<CreaseFigures>) -> Value {
    if c.is_empty() {
        return json!({"models": 0});
    }
    let mut folded: Vec<u64> = c.iter().filter(|x| x.max > 150.0).map(|x| x.seed).collect();
    folded.sort_unstable();
    let seen = c.iter().filter(|x| x.seen_max > 150.0).count();
    c.sort_by(|a, b| a.p99.total_cmp(&b.p99).then(a.seed.cmp(&b.seed)));
    let worst_p99 = c[c.len() - 1];
    let worst_max = c
        .iter()
        .copied()
        .max_by(|a, b| a.max.total_cmp(&b.max).then(b.seed.cmp(&a.seed)))
        .unwrap_or(worst_p99);
    let mut maxes: Vec<f64> = c.iter().map(|x| x.max).collect();
    maxes.sort_by(f64::total_cmp);
    json!({
        "models": c.len(),
        "p99_deg_median": c[c.len() / 2].p99,
        "p99_deg_worst": worst_p99.p99,
        "p99_deg_worst_seed": worst_p99.seed,
        "max_deg_median": maxes[maxes.len() / 2],
        "max_deg_worst": worst_max.max,
        "max_deg_worst_seed": worst_max.seed,
        "folded_over_150_deg": folded.len(),
        "folded_seen_from_the_front": seen,
        "folded_seeds": folded.iter().take(LISTED_FOLDS).collect::<Vec<_>>(),
    })
}
