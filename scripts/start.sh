#!/usr/bin/env bash
# npm start: set up and build. The browser app lands with the browser issue; until then this
# builds the native core and the `mm` command line in release mode and says how to use them.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v cargo >/dev/null || { echo "cargo is required (https://rustup.rs)"; exit 1; }
cargo build --release --bin mm
echo
echo "Built target/release/mm. Try:"
echo "  target/release/mm inflate tests/fixtures/quadruped.json --out quadruped.glb"
echo "  target/release/mm bench"
