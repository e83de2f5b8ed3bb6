#!/usr/bin/env bash
# npm test: every test there is. Native tests of the Rust core (modeling, solver, formats, CLI).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v cargo >/dev/null || { echo "cargo is required (https://rustup.rs)"; exit 1; }
cargo test --all-targets
