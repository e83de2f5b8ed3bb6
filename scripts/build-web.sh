#!/usr/bin/env bash
# Builds the wasm module for the page and the workers into dist/pkg (one release build). The
# target directory is cargo's own (CARGO_TARGET_DIR or the workspace's), as `cargo metadata`
# reports it.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --target wasm32-unknown-unknown --lib
target_dir=$(cargo metadata --format-version 1 --no-deps | node -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>console.log(JSON.parse(s).target_directory))')
wasm-bindgen --target web --out-dir dist/pkg "$target_dir/wasm32-unknown-unknown/release/monster_mash.wasm"
