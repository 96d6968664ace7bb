// trunk post_build hook (Trunk.toml): writes sw.js into the build from web/sw.js, with the
// list of every file trunk emitted, read from the staging directory (never a hand-kept
// list), their content hashes, and a version made from all of them.
// By hand: node scripts/precache.mjs DIR

import crypto from 'node:crypto';
import fs from 'node:fs';
import path from 'node:path';

const root = path.resolve(import.meta.dirname, '..');
const dir = process.env.TRUNK_STAGING_DIR ?? process.argv[2];
if (!dir) {
  console.error('usage: node scripts/precache.mjs DIR (trunk sets TRUNK_STAGING_DIR)');
  process.exit(2);
}
const WORKER = 'sw.js';
// trunk's content hash in a file name: tidepool-8592796c60392be1_bg.wasm, style-55a5….css.
const HASHED = /-[0-9a-f]{16}(_bg)?\.[a-z]+$/;

function walk(at) {
  return fs.readdirSync(path.join(dir, at), { withFileTypes: true }).flatMap((e) => {
    const rel = at ? `${at}/${e.name}` : e.name;
    if (e.name.startsWith('.')) return [];
    return e.isDirectory() ? walk(rel) : [rel];
  });
}

const files = walk('').filter((f) => f !== WORKER).sort().map((name) => {
  const digest = crypto.createHash('sha256').update(fs.readFileSync(path.join(dir, name))).digest();
  const file = { name, sha256: digest.toString('hex') };
  // Servers and dev servers may rewrite HTML (trunk serve adds its reload script), so HTML
  // is cached as served; every other file must be the build's byte for byte.
  if (!name.endsWith('.html')) file.integrity = `sha256-${digest.toString('base64')}`;
  if (HASHED.test(name)) file.immutable = true;
  return file;
});
if (!files.some((f) => f.name === 'index.html')) {
  console.error(`precache: ${dir} has no index.html; is this trunk's build directory?`);
  process.exit(1);
}
const version = crypto.createHash('sha256')
  .update(files.map((f) => `${f.name} ${f.sha256}`).join('\n'))
  .digest('hex')
  .slice(0, 16);

const template = fs.readFileSync(path.join(root, 'web', WORKER), 'utf8');
const marker = 'const BUILD = null; // written by scripts/precache.mjs';
if (!template.includes(marker)) {
  console.error(`precache: web/${WORKER} lost its line "${marker}"`);
  process.exit(1);
}
const build = { version, files: files.map(({ sha256, ...f }) => f) };
fs.writeFileSync(path.join(dir, WORKER), template.replace(marker, `const BUILD = ${JSON.stringify(build)};`));
const bytes = files.reduce((sum, f) => sum + fs.statSync(path.join(dir, f.name)).size, 0);
console.log(`precache: ${WORKER} version ${version}, ${files.length} files, ${bytes} bytes`);
