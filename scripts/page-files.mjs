// The page's wasm module and its wasm-bindgen JS as index.html in build directory `dir`
// names them on the loader's tag (Trunk.toml's pattern_script): paths relative to `dir`.
import fs from 'node:fs';
import path from 'node:path';

export function pageFiles(dir) {
  const html = fs.readFileSync(path.join(dir, 'index.html'), 'utf8');
  const named = (attr) => {
    const file = html.match(new RegExp(`${attr}="(?:\\./)?([^"]+)"`))?.[1];
    if (!file) throw new Error(`${dir}/index.html names no ${attr}`);
    return file;
  };
  return { js: named('data-tidepool-js'), wasm: named('data-tidepool-wasm') };
}
