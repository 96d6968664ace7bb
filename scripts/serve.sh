#!/usr/bin/env bash
# Builds the web app and serves it on localhost: ./scripts/serve.sh [port]
# Installs what is missing first (wasm32 target, wasm-bindgen-cli, trunk).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
source scripts/setup-web.sh

port="${1:-8080}"
echo "Tidepool: building, then serving on http://127.0.0.1:$port/"
exec trunk serve --release --offline --port "$port" --address 127.0.0.1
