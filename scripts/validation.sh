#!/usr/bin/env bash
# Runs the physics validation (tests/it/physics.rs) on the native adapter, prints its figures and
# copies its charts into docs/, where docs/VALIDATION.md shows them.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
mkdir -p artifacts
cargo test --release --locked --test it physics:: -- --nocapture --test-threads 2 | tee artifacts/validation.log
for chart in dam-break-front-pbf dam-break-front-wcsph spheric-2-heights-pbf spheric-2-heights-wcsph \
  spheric-2-pressure-pbf spheric-2-pressure-wcsph; do
  cp "artifacts/$chart.svg" "docs/$chart.svg"
done
echo "charts copied to docs/; figures in artifacts/validation.log"
