#!/usr/bin/env bash
# Builds the wasm modules with the `web` profile (Cargo.toml): the page's (editor and renderer)
# twice — WebGPU only into dist/pkg/page, and WebGL2 only (mm-page without its default `webgpu`
# feature, with `webgl`) into dist/pkg/page-gl, which the page loads only where WebGPU gives it no renderer —
# and the workers' (solver) once, into dist/pkg/worker; shrinks them with wasm-opt (npm `binaryen`,
# pinned in package.json: the page's for size, the workers' for speed); then writes the icons, the
# build's file list, the service worker (sw.js) and gzip/brotli copies (scripts/web-dist.mjs). The
# site to upload is then the repository's index.html, sw.js, web/ and dist/ (see README). The
# target directory is cargo's own (CARGO_TARGET_DIR or the workspace's), as `cargo metadata`
# reports it.
set -euo pipefail
cd "$(dirname "$0")/.."
target_dir=$(cargo metadata --format-version 1 --no-deps | node -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>console.log(JSON.parse(s).target_directory))')
out="$target_dir/wasm32-unknown-unknown/web"
rm -rf dist/pkg
# Features unify within one cargo invocation, so the WebGL2 page is a build of its own, of the
# page alone: the worker is built once, in the first. Both page variants link to the same file;
# wasm-bindgen takes each before the next build replaces it.
cargo build --profile web --target wasm32-unknown-unknown -p mm-page -p mm-worker
wasm-bindgen --target web --out-dir dist/pkg/page "$out/mm_page.wasm"
wasm-bindgen --target web --out-dir dist/pkg/worker "$out/mm_worker.wasm"
cargo build --profile web --target wasm32-unknown-unknown -p mm-page --no-default-features --features webgl
wasm-bindgen --target web --out-dir dist/pkg/page-gl "$out/mm_page.wasm"
# The features rustc's wasm32 output uses (some crates compile SIMD functions with target_feature
# even without +simd128); wasm-opt must be told, or it refuses the module.
wasm_opt=node_modules/.bin/wasm-opt
features=(--enable-bulk-memory --enable-mutable-globals --enable-nontrapping-float-to-int --enable-sign-ext
  --enable-reference-types --enable-multivalue --enable-simd)
if [ -x "$wasm_opt" ]; then
  for m in page page-gl; do
    "$wasm_opt" "${features[@]}" -Oz --strip-debug --strip-producers -o "dist/pkg/$m/mm_page_bg.wasm" "dist/pkg/$m/mm_page_bg.wasm"
  done
  "$wasm_opt" "${features[@]}" -O3 --strip-debug --strip-producers -o dist/pkg/worker/mm_worker_bg.wasm dist/pkg/worker/mm_worker_bg.wasm
else
  echo "wasm-opt not found (npm install): the modules are left unoptimised" >&2
fi
node scripts/web-dist.mjs
