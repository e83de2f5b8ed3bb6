#!/usr/bin/env bash
# npm test: every test. Native tests of the core, wasm-bindgen tests in headless Chromium, and
# the end-to-end browser tests (WebGPU and WebGL2).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --browser
echo "== native tests (cargo test)"
cargo test --all-targets
echo "== exported glTF in the Khronos validator (node)"
node --test tests/formats/
echo "== wasm build"
bash scripts/build-web.sh
echo "== wasm-bindgen tests in headless Chromium"
# Both page variants: with the WebGL2 renderer the offscreen render draws with it (the runner's
# Chromium has no WebGPU); the WebGPU-only one refuses WebGL2 before it touches the canvas.
cargo test --profile web --target wasm32-unknown-unknown -p mm-page --no-default-features --features webgl --test wasm
cargo test --profile web --target wasm32-unknown-unknown -p mm-page --test wasm
echo "== end-to-end tests in headless Chromium"
node --test --test-concurrency=1 tests/e2e/
