#!/usr/bin/env bash
# Trunk's post_build hook (Trunk.toml): the sim worker's threaded build, for cross-origin
# isolated pages. The crate again for wasm32 with atomics and shared memory, the `threads`
# feature (wasm-bindgen-rayon's pool) and a standard library rebuilt with atomics, which
# stable rustc only does with RUSTC_BOOTSTRAP=1 (-Z build-std); then wasm-bindgen --target
# web into the staged dist as threads-<hash>/, named on the loader tag of the staged
# index.html. The page itself keeps trunk's single-thread build.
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
# A target dir of its own: its std and every crate differ from the normal build's, and
# sharing one would rebuild both in turn.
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

out="$target/bindgen"
rm -rf "$out"
wasm-bindgen --target web --no-typescript --out-name tidepool --out-dir "$out" \
  "$target/wasm32-unknown-unknown/$profile/tidepool.wasm"

# wasm-bindgen-rayon's helper imports its main module as `../../..`, a directory that only a
# bundler resolves; without one the pool's workers import it by its file name.
helpers=("$out"/snippets/wasm-bindgen-rayon-*/src/workerHelpers.js)
if [ ${#helpers[@]} -ne 1 ] || ! grep -qF "import('../../..')" "${helpers[0]}"; then
  echo "build-threads: wasm-bindgen-rayon's workerHelpers.js is not where or what it was" >&2
  exit 1
fi
sed -i "s#import('../../..')#import('../../../tidepool.js')#" "${helpers[0]}"

# Named by content, so a cache never pairs a page with another build's threads.
dir="threads-$(cat "$out/tidepool_bg.wasm" "$out/tidepool.js" | sha256sum | cut -c1-16)"
rm -rf "${staging:?}/$dir"
cp -r "$out" "$staging/$dir"
html="$staging/index.html"
sed -i "s#data-tidepool-js=#data-tidepool-threads-js=\"./$dir/tidepool.js\" data-tidepool-threads-wasm=\"./$dir/tidepool_bg.wasm\" data-tidepool-js=#" "$html"
if ! grep -q "data-tidepool-threads-js" "$html"; then
  echo "build-threads: $html has no loader tag (data-tidepool-js) to name the threaded build on" >&2
  exit 1
fi
