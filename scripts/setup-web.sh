# Sourced by the web scripts after setup.sh: the tools that build the browser app, each
# installed only when missing. Trunk then runs --offline and never downloads anything.

# node_modules/.bin holds wasm-opt from the npm package binaryen (package.json), the version
# Trunk.toml's [tools] wasm_opt names; trunk finds it on PATH and downloads nothing.
export PATH="$PWD/node_modules/.bin:$HOME/.cargo/bin:$PATH"

# wasm-bindgen-cli must match the wasm-bindgen crate in Cargo.lock exactly.
bindgen_version=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
if [ "$(wasm-bindgen --version 2>/dev/null | awk '{print $2}')" != "$bindgen_version" ]; then
  echo "installing wasm-bindgen-cli $bindgen_version (about 3 minutes)"
  # Not --locked: its lockfile names a crate version this registry lacks.
  cargo install --quiet --force wasm-bindgen-cli --version "$bindgen_version"
fi

TRUNK_VERSION=0.21.14
if [ "$(trunk --version 2>/dev/null | awk '{print $2}')" != "$TRUNK_VERSION" ]; then
  echo "installing trunk $TRUNK_VERSION (about 8 minutes)"
  cargo install --quiet --locked --force trunk --version "$TRUNK_VERSION"
fi

# npm ci only when the packages are missing or package-lock.json changed since: the build
# needs binaryen's wasm-opt, and terser in its post_build hook (scripts/post-build.mjs).
if [ "$(wasm-opt --version 2>/dev/null | awk '{print $3}')" != "132" ] || [ package-lock.json -nt node_modules/.tidepool-installed ]; then
  echo "installing the npm packages (binaryen's wasm-opt, terser, the browser tests' driver)"
  npm ci --no-audit --no-fund --loglevel=error
  touch node_modules/.tidepool-installed
fi
# The sim worker's threaded build (scripts/build-workers.sh) rebuilds the standard library
# with atomics: it needs std's source and, fetched here once, the crates std depends on.
if ! rustup component list --installed | grep -qx rust-src; then
  rustup component add rust-src
fi
RUSTC_BOOTSTRAP=1 cargo fetch --locked --quiet --target wasm32-unknown-unknown -Z build-std=panic_abort,std
