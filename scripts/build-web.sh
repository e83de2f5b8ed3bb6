#!/usr/bin/env bash
# Builds the two wasm modules — the page's (editor and renderer) and the workers' (solver) — in
# one cargo build with the `web` profile (Cargo.toml), into dist/pkg/page and dist/pkg/worker;
# shrinks them with wasm-opt (npm `binaryen`, pinned in package.json: the page's for size, the
# workers' for speed); then writes the icons, the build's file list, the service worker (sw.js)
# and gzip/brotli copies (scripts/web-dist.mjs). The site to upload is then the repository's
# index.html, sw.js, web/ and dist/ (see README). The target directory is cargo's own
# (CARGO_TARGET_DIR or the workspace's), as `cargo metadata` reports it.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --profile web --target wasm32-unknown-unknown -p mm-page -p mm-worker
target_dir=$(cargo metadata --format-version 1 --no-deps | node -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>console.log(JSON.parse(s).target_directory))')
rm -rf dist/pkg
for m in page worker; do
  wasm-bindgen --target web --out-dir "dist/pkg/$m" "$target_dir/wasm32-unknown-unknown/web/mm_$m.wasm"
done
# The features rustc's wasm32 output uses (some crates compile SIMD functions with target_feature
# even without +simd128); wasm-opt must be told, or it refuses the module.
wasm_opt=node_modules/.bin/wasm-opt
features=(--enable-bulk-memory --enable-mutable-globals --enable-nontrapping-float-to-int --enable-sign-ext
  --enable-reference-types --enable-multivalue --enable-simd)
if [ -x "$wasm_opt" ]; then
  "$wasm_opt" "${features[@]}" -Oz --strip-debug --strip-producers -o dist/pkg/page/mm_page_bg.wasm dist/pkg/page/mm_page_bg.wasm
  "$wasm_opt" "${features[@]}" -O3 --strip-debug --strip-producers -o dist/pkg/worker/mm_worker_bg.wasm dist/pkg/worker/mm_worker_bg.wasm
else
  echo "wasm-opt not found (npm install): the modules are left unoptimised" >&2
fi
node scripts/web-dist.mjs
