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
step "cargo test (trunk build --release --offline beside it)"
# Running, the test crate left the two cores 10-13% idle (docs/TESTING.md); the web build
# starts once the test binaries are built, so it fills that gap rather than slowing their
# compile. Its log prints after the tests.
cargo test --locked --no-run
web_log=$(mktemp)
trap 'kill "${web:-}" 2>/dev/null || true; rm -f "$web_log"' EXIT
trunk build --release --offline >"$web_log" 2>&1 &
web=$!
cargo test --locked
step "trunk build's output"
wait "$web" || { cat "$web_log"; echo "trunk build failed"; exit 1; }
web=
cat "$web_log"
step "browser tests (headless Chromium, two test files at a time)"
npm test
printf "\\n==> done in %d s\\n" "$SECONDS"
