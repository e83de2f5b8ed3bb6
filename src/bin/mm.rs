//! `mm`: the Monster Mash core from the command line.
//!
//! ```text
//! mm inflate SKETCH.json --out MODEL.obj|MODEL.glb [--space export|canvas] [--density PX]
//!                        [--settle none|depth]
//! mm bench [--json] [--runs N] [SKETCH.json]
//! ```
//! Statistics go to stdout as one JSON line; messages go to stderr; exit status 1 on failure.

use monster_mash::cli;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match cli::run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("mm: {message}");
            ExitCode::FAILURE
        }
    }
}
