// Measures the web app in headless Chromium: fps, ms per frame and per-pass GPU ms from the
// app's own stats, for each particle count given. Build dist/ first (trunk build --release
// --offline), then: node scripts/browser-bench.mjs [particles,...] [seconds]
// Prints a Markdown table row per count; nothing is asserted.

import { serve, launch, openApp } from '../tests/browser/harness.mjs';

const counts = (process.argv[2] ?? '2000,8000').split(',').map(Number);
const seconds = Number(process.argv[3] ?? 20);
const server = await serve();
const browser = await launch();
console.log('| particles | canvas | fps | ms/frame | substeps/frame | sim s per wall s | GPU solver ms/frame | predict | sort | reorder | density | pressure | integrate | first frame ms |');
console.log('|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|');
for (const n of counts) {
  const context = await browser.newContext({ viewport: { width: 960, height: 640 }, deviceScaleFactor: 1 });
  const page = await context.newPage();
  if (await openApp(page, server.url, `?particles=${n}`) !== 'running') throw new Error('the app did not start');
  const t0 = Date.now();
  await page.waitForFunction((ms) => performance.now() > ms, (await page.evaluate(() => performance.now())) + seconds * 1000, { timeout: (seconds + 120) * 1000, polling: 500 });
  const s = await page.evaluate(() => window.tidepool.stats());
  const gpu = Object.fromEntries(s.gpuMs ?? []);
  const total = Object.values(gpu).reduce((a, b) => a + b, 0);
  const f = (x) => (x === undefined ? '–' : x.toFixed(2));
  console.log(`| ${s.particles} | ${s.canvas.join('×')} | ${s.fps.toFixed(1)} | ${s.frameMs.toFixed(0)} | ${s.substeps} | ${s.realtime.toFixed(2)} | ${f(total)} | ${['predict', 'sort', 'reorder', 'density', 'pressure', 'integrate'].map((k) => f(gpu[k])).join(' | ')} | ${s.firstFrameMs.toFixed(0)} |`);
  console.error(`${n}: ${((Date.now() - t0) / 1000).toFixed(0)} s on ${s.adapter}`);
  await context.close();
}
await browser.close();
await server.close();
