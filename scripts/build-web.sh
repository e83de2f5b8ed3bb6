#!/usr/bin/env bash
# Builds the two wasm modules — the page's (editor and renderer) and the workers' (solver) — in
# one release build, into dist/pkg/page and dist/pkg/worker. The target directory is cargo's own
# (CARGO_TARGET_DIR or the workspace's), as `cargo metadata` reports it.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --target wasm32-unknown-unknown -p mm-page -p mm-worker
target_dir=$(cargo metadata --format-version 1 --no-deps | node -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>console.log(JSON.parse(s).target_directory))')
for m in page worker; do
  wasm-bindgen --target web --out-dir "dist/pkg/$m" "$target_dir/wasm32-unknown-unknown/release/mm_$m.wasm"
done
