// Download size and time to first frame of one or more builds, compared in one run:
//   node scripts/download-bench.mjs [--loads N] DIR...      (default: dist, 7 loads)
// For each build directory: the wasm module and its wasm-bindgen JS, raw and gzipped (level
// 9, as a server would send them), then the app's firstFrameMs (stats(): ms from navigation
// to the first frame) over N loads in fresh browser contexts, the builds taking turns, and
// the median. Loads are local, so the time is start-up work (compiling the module, the
// device, the pipelines), not the network. Nothing is asserted.

import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { serve, launch, openApp } from '../tests/browser/harness.mjs';
import { pageFiles } from './page-files.mjs';

const args = process.argv.slice(2);
let loads = 7;
const dirs = [];
for (let i = 0; i < args.length; i++) {
  if (args[i] === '--loads') loads = Number(args[++i]);
  else dirs.push(path.resolve(args[i]));
}
if (!dirs.length) dirs.push(path.resolve('dist'));
if (!(loads >= 1)) throw new Error('--loads takes a number of loads, at least 1');

const kb = (n) => `${(n / 1000).toFixed(1)} KB`;
function sizes(dir) {
  const files = pageFiles(dir);
  const out = {};
  for (const kind of ['wasm', 'js']) {
    const bytes = fs.readFileSync(path.join(dir, files[kind]));
    out[kind] = { raw: bytes.length, gz: zlib.gzipSync(bytes, { level: 9 }).length };
  }
  return out;
}

const builds = [];
for (const dir of dirs) builds.push({ dir, size: sizes(dir), server: await serve(dir), times: [] });
const browser = await launch();
try {
  for (let i = 0; i < loads; i++) {
    for (const b of builds) {
      const context = await browser.newContext({ viewport: { width: 960, height: 640 }, deviceScaleFactor: 1 });
      const page = await context.newPage();
      if (await openApp(page, b.server.url) !== 'running') throw new Error(`${b.dir}: the app did not start`);
      await page.waitForFunction(() => window.tidepool.stats().firstFrameMs !== null, null, { timeout: 120_000 });
      b.times.push(await page.evaluate(() => window.tidepool.stats().firstFrameMs));
      await context.close();
    }
  }
} finally {
  await browser.close();
  for (const b of builds) await b.server.close();
}
const median = (xs) => { const s = [...xs].sort((a, b) => a - b); const m = s.length >> 1; return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2; };
console.log('| build | wasm | wasm gz | JS | JS gz | wasm + JS gz | first frame, median ms (loads) |');
console.log('|---|---:|---:|---:|---:|---:|---:|');
for (const b of builds) {
  const { wasm, js } = b.size;
  console.log(`| ${path.relative(process.cwd(), b.dir) || '.'} | ${kb(wasm.raw)} | ${kb(wasm.gz)} | ${kb(js.raw)} | ${kb(js.gz)} | ${kb(wasm.gz + js.gz)} | ${median(b.times).toFixed(0)} (${b.times.map((t) => t.toFixed(0)).join(', ')}) |`);
}
