#!/usr/bin/env bash
# Times the native solver at a git revision and at the working tree alternately, in one run,
# so both see the same machine and load (lavapipe varies ±20–40% between runs), then prints
# the median and range of each figure per build.
#   scripts/bench-against.sh REV ROUNDS [tidepool bench options…]
#   scripts/bench-against.sh d1f1add 3 --particles 16000 --solver both --frames 3
set -euo pipefail
cd "$(dirname "$0")/.."
rev=${1:?a git revision to compare against}
rounds=${2:?how many rounds}
shift 2
source scripts/setup.sh
work=target/bench-against
tree="$work/tree"
rm -rf "$tree"
mkdir -p "$work"
git worktree prune
git worktree add --force --detach "$tree" "$rev" >/dev/null
(cd "$tree" && CARGO_TARGET_DIR="../target" cargo build --release --locked --bin tidepool)
cargo build --release --locked --bin tidepool
cp "$work/target/release/tidepool" "$work/tidepool-old"
git worktree remove --force "$tree"
out="$work/runs"
rm -rf "$out"
mkdir -p "$out"
for round in $(seq 1 "$rounds"); do
  for build in old new; do
    bin="$work/tidepool-old"
    [ "$build" = new ] && bin=target/release/tidepool
    echo "round $round: $build" >&2
    "$bin" bench "$@" --json >"$out/$build-$round.json"
  done
done
python3 - "$out" "$rev" <<'PY'
import json, pathlib, statistics, sys
out, rev = pathlib.Path(sys.argv[1]), sys.argv[2]
keys = ["substeps", "iterations", "ms_per_substep", "wall_ms_per_sim_second", "realtime",
        "median_density_error", "max_density_error"]
runs = {}
for f in sorted(out.glob("*.json")):
    build = f.stem.split("-")[0]
    report = json.loads(f.read_text())
    for row in report["rows"]:
        runs.setdefault((row["particles"], row["solver"], build), []).append(row)
print(f"adapter: {report['adapter']}; old = {rev}, new = working tree")
print("| particles | solver | build | " + " | ".join(keys) + " |")
print("|---" * (3 + len(keys)) + "|")
for (n, solver, build), rows in sorted(runs.items(), key=lambda kv: (kv[0][0], kv[0][1], kv[0][2] != "old")):
    cells = []
    for k in keys:
        v = [float(r[k]) for r in rows if k in r]
        cells.append(f"{statistics.median(v):.4g} ({min(v):.4g}–{max(v):.4g})" if v else "–")
    print(f"| {n} | {solver} | {build} | " + " | ".join(cells) + " |")
PY
