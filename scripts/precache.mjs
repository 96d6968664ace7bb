// Writes sw.js into a build from web/sw.js, with the list of every file in the build
// directory (what trunk emitted, never a hand-kept list), their content hashes, and a
// version made from all of them. Run by scripts/post-build.mjs (trunk's post_build hook)
// after the build's last change; by hand: node scripts/precache.mjs DIR

import crypto from 'node:crypto';
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const root = path.resolve(import.meta.dirname, '..');
const WORKER = 'sw.js';
// trunk's content hash in a file name: tidepool-8592796c60392be1_bg.wasm, style-55a5….css.
const HASHED = /-[0-9a-f]{16}(_bg)?\.[a-z]+$/;
const MARKER = 'const BUILD = null; // written by scripts/precache.mjs';

function walk(dir, at = '') {
  return fs.readdirSync(path.join(dir, at), { withFileTypes: true }).flatMap((e) => {
    const rel = at ? `${at}/${e.name}` : e.name;
    if (e.name.startsWith('.')) return [];
    return e.isDirectory() ? walk(dir, rel) : [rel];
  });
}

// Writes `dir`/sw.js; returns its version and what it caches.
export function precache(dir) {
  const files = walk(dir).filter((f) => f !== WORKER).sort().map((name) => {
    const digest = crypto.createHash('sha256').update(fs.readFileSync(path.join(dir, name))).digest();
    const file = { name, sha256: digest.toString('hex') };
    // Servers and dev servers may rewrite HTML (trunk serve adds its reload script), so HTML
    // is cached as served; every other file must be the build's byte for byte.
    if (!name.endsWith('.html')) file.integrity = `sha256-${digest.toString('base64')}`;
    if (HASHED.test(name)) file.immutable = true;
    return file;
  });
  if (!files.some((f) => f.name === 'index.html')) {
    throw new Error(`${dir} has no index.html; is this trunk's build directory?`);
  }
  const version = crypto.createHash('sha256')
    .update(files.map((f) => `${f.name} ${f.sha256}`).join('\n'))
    .digest('hex')
    .slice(0, 16);
  const template = fs.readFileSync(path.join(root, 'web', WORKER), 'utf8');
  if (!template.includes(MARKER)) throw new Error(`web/${WORKER} lost its line "${MARKER}"`);
  const build = { version, files: files.map(({ sha256, ...f }) => f) };
  fs.writeFileSync(path.join(dir, WORKER), template.replace(MARKER, `const BUILD = ${JSON.stringify(build)};`));
  const bytes = files.reduce((sum, f) => sum + fs.statSync(path.join(dir, f.name)).size, 0);
  return { version, files: files.length, bytes };
}

if (import.meta.url === pathToFileURL(process.argv[1]).href) {
  if (!process.argv[2]) {
    console.error('usage: node scripts/precache.mjs DIR');
    process.exit(2);
  }
  const { version, files, bytes } = precache(process.argv[2]);
  console.log(`precache: ${WORKER} version ${version}, ${files} files, ${bytes} bytes`);
}
