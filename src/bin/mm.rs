//! `mm`: the Monster Mash core from the command line.
//!
//! ```text
//! mm inflate SKETCH.json --out MODEL.obj|MODEL.glb [--space export|canvas] [--density PX]
//!                        [--settle none|depth]
//! mm pose SKETCH.json --out POSED.obj|POSED.glb [--space export|canvas]
//!                        [--rotations planar|full] [--frames N]
//! mm bench [--json] [--runs N] [--only modeling|solver] [--big] [--one-thread] [SKETCH.json]
//! mm fuzz [--count N] [--seed S] [--density PX] [--hostile N] [--jobs J] [--dump DIR]
//! ```
//! Statistics go to stdout as JSON lines; messages go to stderr; exit status 1 on failure.
//! When stdout's reader goes away (`mm pose … | head -3`) the command ends quietly.

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    use monster_mash::cli;
    let args: Vec<String> = std::env::args().skip(1).collect();
    // `println!` panics on a closed pipe: such a panic is the reader going away, not a bug.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if !closed_pipe_panic(info.payload()) {
            default_hook(info);
        }
    }));
    match std::panic::catch_unwind(|| cli::run(&args)) {
        Ok(Ok(())) => std::process::ExitCode::SUCCESS,
        Ok(Err(message)) if message == cli::OUTPUT_CLOSED => std::process::ExitCode::SUCCESS,
        Ok(Err(message)) => {
            eprintln!("mm: {message}");
            std::process::ExitCode::FAILURE
        }
        Err(payload) if closed_pipe_panic(payload.as_ref()) => std::process::ExitCode::SUCCESS,
        Err(_) => std::process::ExitCode::from(101),
    }
}

#[cfg(not(target_arch = "wasm32"))]
fn closed_pipe_panic(payload: &(dyn std::any::Any + Send)) -> bool {
    let text = payload
        .downcast_ref::<String>()
        .map(String::as_str)
        .or_else(|| payload.downcast_ref::<&str>().copied())
        .unwrap_or("");
    text.contains("failed printing to stdout") && text.contains("Broken pipe")
}

/// The command line is native only; cargo still builds binaries when testing the wasm target.
#[cfg(target_arch = "wasm32")]
fn main() {}
