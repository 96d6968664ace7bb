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
# The test crate's run leaves about a tenth of two cores idle (tests wait on readbacks), which
# the web build fills; it starts once the test binaries are built, so the two compiles do not
# take turns at cargo's lock.
cargo test --locked --no-run
web_log=$(mktemp)
trunk build --release --offline >"$web_log" 2>&1 &
web=$!
tests=0
cargo test --locked || tests=$?
web_ok=0
wait "$web" || web_ok=$?
step "trunk build's output"
cat "$web_log"
rm -f "$web_log"
[ "$tests" -eq 0 ] || { echo "cargo test failed"; exit "$tests"; }
[ "$web_ok" -eq 0 ] || { echo "trunk build failed"; exit "$web_ok"; }
step "browser tests (headless Chromium, two test files at a time)"
npm test
printf "\\n==> done in %d s\\n" "$SECONDS"
