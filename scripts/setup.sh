#!/usr/bin/env bash
# Installs what the build and the tests need, skipping whatever is already there:
# the wasm32 target, the wasm-bindgen CLI matching Cargo.lock, npm packages, and (with
# --browser) Debian's chromium and chromium-driver for the browser tests. npm brings binaryen's
# wasm-opt for scripts/build-web.sh (never Debian's binaryen: it breaks the output).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v cargo >/dev/null || { echo "cargo is required (https://rustup.rs)" >&2; exit 1; }
command -v node >/dev/null || { echo "Node.js is required" >&2; exit 1; }

if ! rustup target list --installed 2>/dev/null | grep -q '^wasm32-unknown-unknown$'; then
  rustup target add wasm32-unknown-unknown
fi

want=$(awk '/^name = "wasm-bindgen"$/{getline; gsub(/version = |"/, ""); print; exit}' Cargo.lock)
have=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
if [ "$have" != "$want" ]; then
  echo "Installing wasm-bindgen-cli $want (a few minutes, once)…"
  # Not --locked: the registry mirror lags the CLI's own lock file.
  cargo install wasm-bindgen-cli --version "$want"
fi

if [ "${1:-}" = "--browser" ] && { [ ! -x /usr/bin/chromium ] || [ ! -x /usr/bin/chromedriver ]; }; then
  echo "Installing chromium and chromium-driver…"
  sudo_cmd=""
  [ "$(id -u)" = 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq chromium chromium-driver
fi

if [ ! -d node_modules/playwright-core ] || [ ! -d node_modules/gltf-validator ] || [ ! -d node_modules/three ] || [ ! -x node_modules/.bin/wasm-opt ]; then
  npm install --no-audit --no-fund
fi
