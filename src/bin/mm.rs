//! `mm`: the Monster Mash core from the command line.
//!
//! ```text
//! mm inflate SKETCH.json --out MODEL.obj|MODEL.glb [--space export|canvas] [--density PX]
//!                        [--settle none|depth]
//! mm pose SKETCH.json --out POSED.obj|POSED.glb [--space export|canvas]
//!                        [--rotations planar|full] [--frames N]
//! mm bench [--json] [--runs N] [SKETCH.json]
//! ```
//! Statistics go to stdout as JSON lines; messages go to stderr; exit status 1 on failure.

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match monster_mash::cli::run(&args) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("mm: {message}");
            std::process::ExitCode::FAILURE
        }
    }
}

/// The command line is native only; cargo still builds binaries when testing the wasm target.
#[cfg(target_arch = "wasm32")]
fn main() {}
