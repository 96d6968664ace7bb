// trunk's post_build hook (Trunk.toml), on the staging directory trunk is about to publish:
// in a release build, minifies wasm-bindgen's JS glue with terser (trunk's own minifier
// cannot parse it) and gives index.html's preload of it the new integrity; then writes the
// service worker over the finished files (scripts/precache.mjs).

import crypto from 'node:crypto';
import fs from 'node:fs';
import path from 'node:path';
import { minify } from 'terser';
import { precache } from './precache.mjs';

const dir = process.env.TRUNK_STAGING_DIR;
if (!dir) {
  console.error('post-build: run by trunk (TRUNK_STAGING_DIR is not set); by hand, use scripts/precache.mjs');
  process.exit(2);
}

if (process.env.TRUNK_PROFILE === 'release') {
  const indexPath = path.join(dir, 'index.html');
  let html = fs.readFileSync(indexPath, 'utf8');
  const glue = html.match(/data-tidepool-js="(?:\.\/)?([^"]+)"/)?.[1];
  if (!glue) throw new Error('index.html names no wasm-bindgen JS (data-tidepool-js)');
  const file = path.join(dir, glue);
  const source = fs.readFileSync(file, 'utf8');
  const { code } = await minify(source, { module: true, compress: true, mangle: true });
  fs.writeFileSync(file, code);
  const sri = (text) => `sha384-${crypto.createHash('sha384').update(text).digest('base64')}`;
  const [before, after] = [sri(source), sri(code)];
  if (!html.includes(before)) throw new Error(`index.html has no integrity ${before} for ${glue} to replace`);
  html = html.replaceAll(before, after);
  fs.writeFileSync(indexPath, html);
  console.log(`post-build: ${glue} minified, ${source.length} → ${code.length} bytes`);
}

const { version, files, bytes } = precache(dir);
console.log(`post-build: sw.js version ${version}, ${files} files, ${bytes} bytes`);
