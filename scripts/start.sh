#!/usr/bin/env bash
# npm start: install what is missing, build the wasm, serve the app on localhost.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build-web.sh
exec node scripts/serve.mjs
