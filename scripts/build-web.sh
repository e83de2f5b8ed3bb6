#!/usr/bin/env bash
# Builds the wasm module for the page and the workers into dist/pkg (one release build).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --target wasm32-unknown-unknown --lib
wasm-bindgen --target web --out-dir dist/pkg target/wasm32-unknown-unknown/release/monster_mash.wasm
