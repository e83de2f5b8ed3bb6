//! The page's wasm module: the editor (`editor.rs`, which translates DOM events into the core
//! editor's inputs and its effects back) and the renderer (`render/`, `scene.rs`). The solver is
//! not in it: it runs in the workers' module.

pub mod editor;
pub mod metronome;
mod render;
pub mod scene;

pub use mm_bridge::{inject_panic, install as install_panic_hook};
