#!/usr/bin/env bash
# The project's test command: installs what is missing, then runs formatting, lints (native
# and wasm32), every Rust test (GPU tests on Mesa's lavapipe where there is no GPU), builds
# the web app with trunk and runs the browser tests in headless Chromium (SwiftShader WebGPU).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
source scripts/setup-web.sh
source scripts/setup-browser.sh

step() { printf '\n==> %s (at %d s)\n' "$*" "$SECONDS"; }

step "cargo fmt --check"
cargo fmt --all -- --check
step "clippy (native, all targets)"
cargo clippy --all-targets --locked -- -D warnings
step "clippy (wasm32, library)"
cargo clippy --lib --target wasm32-unknown-unknown --locked -- -D warnings
step "clippy (wasm32, the sim worker's module)"
cargo clippy --lib --target wasm32-unknown-unknown --locked --no-default-features --features worker -- -D warnings
step "cargo test"
cargo test --locked
step "trunk build --release --offline"
trunk build --release --offline
step "browser tests (headless Chromium)"
npm test
printf "\\n==> done in %d s\\n" "$SECONDS"
