#!/usr/bin/env bash
# Trunk's post_build hook (Trunk.toml): the sim worker's own modules, which the page's module
# does not carry (the CPU twin runs only there). First the `worker` feature's build, one
# thread; then its threaded build for cross-origin isolated pages: the crate again for wasm32
# with atomics and shared memory, the `threads` feature (wasm-bindgen-rayon's pool) and a
# standard library rebuilt with atomics, which stable rustc only does with
# RUSTC_BOOTSTRAP=1 (-Z build-std). Each goes through wasm-bindgen --target web into the
# staged dist as worker-<hash>/ and threads-<hash>/, named on the loader tag of the staged
# index.html.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
staging="${TRUNK_STAGING_DIR:?run by trunk as a post_build hook (Trunk.toml)}"

profile=release
flag=--release
if [ "${TRUNK_PROFILE:-release}" != release ]; then
  profile=debug
  flag=
fi
html="$staging/index.html"
if ! grep -q "data-tidepool-js=" "$html"; then
  echo "build-workers: $html has no loader tag (data-tidepool-js) to name the workers' modules on" >&2
  exit 1
fi

# wasm-bindgen's output of $1 into $2, copied into the staged dist as <$3>-<hash>/ and named
# on the loader tag as data-tidepool-<$3>-js and -wasm.
publish() {
  local wasm=$1 out=$2 name=$3
  rm -rf "$out"
  wasm-bindgen --target web --no-typescript --out-name tidepool --out-dir "$out" "$wasm"
  if [ "$name" = threads ]; then
    # wasm-bindgen-rayon's helper imports its main module as `../../..`, a directory that
    # only a bundler resolves; without one the pool's workers import it by its file name.
    local helpers=("$out"/snippets/wasm-bindgen-rayon-*/src/workerHelpers.js)
    if [ ${#helpers[@]} -ne 1 ] || ! grep -qF "import('../../..')" "${helpers[0]}"; then
      echo "build-workers: wasm-bindgen-rayon's workerHelpers.js is not where or what it was" >&2
      exit 1
    fi
    sed -i "s#import('../../..')#import('../../../tidepool.js')#" "${helpers[0]}"
  fi
  # Named by content, so a cache never pairs a page with another build's worker.
  local dir
  dir="$name-$(cat "$out/tidepool_bg.wasm" "$out/tidepool.js" | sha256sum | cut -c1-16)"
  rm -rf "${staging:?}/$dir"
  cp -r "$out" "$staging/$dir"
  sed -i "s#data-tidepool-js=#data-tidepool-$name-js=\"./$dir/tidepool.js\" data-tidepool-$name-wasm=\"./$dir/tidepool_bg.wasm\" data-tidepool-js=#" "$html"
}

# One thread: the `worker` feature alone, in a target dir of its own so that it and the
# page's build do not rebuild each other.
cargo build --lib $flag --locked --offline --quiet \
  --target wasm32-unknown-unknown --no-default-features --features worker \
  --target-dir target/worker
publish "target/worker/wasm32-unknown-unknown/$profile/tidepool.wasm" target/worker/bindgen worker

# Threaded: a target dir of its own too: its std and every crate differ from the others'.
target=target/threads
# The link makes the one memory shared and imported (each thread instantiates the module on
# it; 1 GiB at most, as it must declare a maximum) and exports the thread-local storage
# wasm-bindgen sets up per thread. Given to the crate's own link alone (`cargo rustc`), so
# changing them rebuilds no dependency.
link=(--shared-memory --import-memory --max-memory=1073741824
  --export=__wasm_init_tls --export=__tls_size --export=__tls_align --export=__tls_base)
RUSTC_BOOTSTRAP=1 \
  RUSTFLAGS="-C target-feature=+atomics,+bulk-memory,+mutable-globals" \
  cargo rustc --lib $flag --locked --offline --quiet \
  --target wasm32-unknown-unknown --no-default-features --features threads \
  -Z build-std=panic_abort,std --target-dir "$target" \
  -- "${link[@]/#/-Clink-arg=}"

publish "$target/wasm32-unknown-unknown/$profile/tidepool.wasm" "$target/bindgen" threads
