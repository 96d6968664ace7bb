// trunk's post_build hook (Trunk.toml), on the staging directory trunk is about to publish:
// in a release build, gives the page's wasm imports short names (scripts/short-imports.mjs),
// minifies wasm-bindgen's JS glue with terser (trunk's own minifier cannot parse it) and
// gives index.html's preloads of both the new integrity; then writes the service worker over
// the finished files (scripts/precache.mjs).

import crypto from 'node:crypto';
import fs from 'node:fs';
import path from 'node:path';
import { minify } from 'terser';
import { precache } from './precache.mjs';
import { pageFiles } from './page-files.mjs';
import { shortenImports } from './short-imports.mjs';

// The module wasm-bindgen's glue is imported as, named after the crate.
const GLUE_MODULE = './tidepool_bg.js';

const dir = process.env.TRUNK_STAGING_DIR;
if (!dir) {
  console.error('post-build: run by trunk (TRUNK_STAGING_DIR is not set); by hand, use scripts/precache.mjs');
  process.exit(2);
}

if (process.env.TRUNK_PROFILE === 'release') {
  const indexPath = path.join(dir, 'index.html');
  let html = fs.readFileSync(indexPath, 'utf8');
  const { js: glue, wasm: module } = pageFiles(dir);
  const source = fs.readFileSync(path.join(dir, glue), 'utf8');
  const wasm = fs.readFileSync(path.join(dir, module));
  const short = shortenImports(wasm, source, GLUE_MODULE);
  const { code } = await minify(short.js, { module: true, compress: true, mangle: true });
  fs.writeFileSync(path.join(dir, glue), code);
  fs.writeFileSync(path.join(dir, module), short.wasm);
  const sri = (bytes) => `sha384-${crypto.createHash('sha384').update(bytes).digest('base64')}`;
  for (const [file, before, after] of [[glue, source, code], [module, wasm, short.wasm]]) {
    if (!html.includes(sri(before))) throw new Error(`index.html has no integrity ${sri(before)} for ${file} to replace`);
    html = html.replaceAll(sri(before), sri(after));
  }
  fs.writeFileSync(indexPath, html);
  console.log(`post-build: ${short.renamed} imports renamed; ${module} ${wasm.length} → ${short.wasm.length} bytes, ${glue} minified ${source.length} → ${code.length} bytes`);
}

const { version, files, bytes } = precache(dir);
console.log(`post-build: sw.js version ${version}, ${files} files, ${bytes} bytes`);
