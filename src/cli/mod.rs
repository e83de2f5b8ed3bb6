//! The `mm` command line (native only): argument parsing and the subcommands. Kept in the
//! library so tests can drive it without spawning a process.

pub mod bench;
pub mod export;
pub mod fuzz;
pub mod inflate;
pub mod pose;

use std::io::Write;

/// What [`run`] returns when stdout's reader went away (`mm pose … | head -3`): not a failure
/// to report, the command just ends (quietly, exit status 0).
pub const OUTPUT_CLOSED: &str = "the output was closed";

/// Writes one line to stdout. A closed pipe ends the command through [`OUTPUT_CLOSED`]
/// instead of the panic `println!` gives.
pub fn emit(line: &str) -> Result<(), String> {
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{line}").and_then(|_| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Err(OUTPUT_CLOSED.into()),
        Err(e) => Err(format!("cannot write the output: {e}")),
    }
}

/// Runs `mm` with `args` (without the program name). Errors are user-facing messages.
pub fn run(args: &[String]) -> Result<(), String> {
    match args.first().map(String::as_str) {
        Some("inflate") => inflate::run(&args[1..]),
        Some("bench") => bench::run(&args[1..]),
        Some("pose") => pose::run(&args[1..]),
        Some("export") => export::run(&args[1..]),
        Some("fuzz") => fuzz::run(&args[1..]),
        Some("-h") | Some("--help") | Some("help") | None => emit(USAGE),
        Some(other) => Err(format!("unknown command \"{other}\"\n{USAGE}")),
    }
}

pub const USAGE: &str = "usage:
  mm inflate SKETCH.json --out MODEL.obj|MODEL.glb [--space export|canvas] [--density PX]
             [--settle none|depth]
  mm pose SKETCH.json --out POSED.obj|POSED.glb [--space export|canvas]
          [--rotations planar|full] [--frames N] [--density PX] [--budget-ms MS]
  mm export PROJECT --out ANIM.glb|FRAMES/|POSE.obj|POSE.glb [--fps N] [--cycles K]
            [--space export|canvas] [--time S] [--density PX] [--rotations planar|full]
            [--tolerance PX] [--float] [--texture]
  mm bench [--json] [--runs N] [--only modeling|solver] [--big] [--one-thread] [SKETCH.json]
  mm fuzz [--count N] [--seed S] [--density PX] [--hostile N] [--jobs J] [--dump DIR] [--crease [--settle]]";

/// Flag parsing shared by the subcommands: `--name value` pairs, bare `--switch`es, positionals.
pub struct Args {
    pub positional: Vec<String>,
    pub options: Vec<(String, Option<String>)>,
}

impl Args {
    /// `takes_value` lists the flags that take a value.
    pub fn parse(args: &[String], takes_value: &[&str], switches: &[&str]) -> Result<Args, String> {
        let mut out = Args {
            positional: Vec::new(),
            options: Vec::new(),
        };
        let mut it = args.iter();
        while let Some(a) = it.next() {
            if let Some(name) = a.strip_prefix("--") {
                if takes_value.contains(&name) {
                    let v = it.next().ok_or_else(|| format!("--{name} needs a value"))?;
                    out.options.push((name.to_string(), Some(v.clone())));
                } else if switches.contains(&name) {
                    out.options.push((name.to_string(), None));
                } else {
                    return Err(format!("unknown option --{name}"));
                }
            } else {
                out.positional.push(a.clone());
            }
        }
        Ok(out)
    }

    pub fn value(&self, name: &str) -> Option<&str> {
        self.options
            .iter()
            .rev()
            .find(|(n, _)| n == name)
            .and_then(|(_, v)| v.as_deref())
    }

    pub fn has(&self, name: &str) -> bool {
        self.options.iter().any(|(n, _)| n == name)
    }

    /// `--space export|canvas` (default export).
    pub fn space(&self) -> Result<crate::formats::space::Space, String> {
        match self.value("space") {
            None => Ok(crate::formats::space::Space::Export),
            Some(s) => crate::formats::space::Space::parse(s)
                .ok_or(format!("--space must be export or canvas, not \"{s}\"")),
        }
    }

    /// Reconstruction parameters from `--density PX`.
    pub fn reconstruct_params(&self) -> Result<crate::reconstruct::ReconstructParams, String> {
        Ok(match self.number("density")? {
            Some(d) => crate::reconstruct::ReconstructParams::with_density(d),
            None => crate::reconstruct::ReconstructParams::default(),
        })
    }

    pub fn number(&self, name: &str) -> Result<Option<f64>, String> {
        match self.value(name) {
            None => Ok(None),
            Some(v) => match v.parse::<f64>() {
                Ok(x) if x.is_finite() && x > 0.0 => Ok(Some(x)),
                _ => Err(format!("--{name} must be a positive number, not \"{v}\"")),
            },
        }
    }
}

/// Writes `model` to `out` as GLB or OBJ (by extension) in `space`.
pub fn write_model(
    model: &crate::mesh::Model,
    out: &str,
    space: crate::formats::space::Space,
) -> Result<(), String> {
    let bytes = if out.ends_with(".glb") {
        crate::formats::glb::write_glb(model, space)?
    } else if out.ends_with(".obj") {
        crate::formats::obj::write_obj(model, space).into_bytes()
    } else {
        return Err(format!("--out must end in .obj or .glb, not \"{out}\""));
    };
    std::fs::write(out, bytes).map_err(|e| format!("cannot write {out}: {e}"))
}

/// Reads and parses a sketch file, with the file name in any message. Files larger than
/// [`crate::sketch::limits::MAX_FILE_BYTES`] are refused before they are read.
pub fn load_sketch(path: &str) -> Result<crate::sketch::Sketch, String> {
    use crate::sketch::limits::MAX_FILE_BYTES;
    let size = std::fs::metadata(path)
        .map_err(|e| format!("cannot read {path}: {e}"))?
        .len();
    if size > MAX_FILE_BYTES as u64 {
        return Err(format!(
            "{path}: the file is {size} bytes; sketch files of more than {MAX_FILE_BYTES} bytes are not read"
        ));
    }
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"))?;
    crate::sketch::format::parse(&text).map_err(|e| format!("{path}: {e}"))
}
