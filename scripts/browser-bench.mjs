// Measures the web app in headless Chromium for each solver and particle count: fps,
// realtime (simulated seconds per wall second, from the app's simulated time over the
// measured window), substeps per frame and the solver's GPU ms per frame by pass, from the
// app's own stats. Build dist/ first (trunk build --release --offline), then:
//   node scripts/browser-bench.mjs [particles,...] [seconds] [solvers] [render mode]
// Defaults: 8000,32000, 20 s after a 10 s warm-up, pbf,wcsph, the app's default render mode.
// Prints a Markdown table row per run; nothing is asserted.

import { serve, launch, openApp } from '../tests/browser/harness.mjs';

const counts = (process.argv[2] ?? '8000,32000').split(',').map(Number);
const seconds = Number(process.argv[3] ?? 20);
const solvers = (process.argv[4] ?? 'pbf,wcsph').split(',');
const mode = process.argv[5];
const warmup = 10;
const server = await serve();
const browser = await launch();
const after = (page, s) => page.evaluate((ms) => new Promise((done) => setTimeout(done, ms)), s * 1000);
console.log('| particles | solver | render | canvas | fps | ms/frame | substeps/frame | realtime | GPU solver ms/frame | per pass, ms/frame | first frame ms |');
console.log('|---:|---|---|---|---:|---:|---:|---:|---:|---|---:|');
for (const n of counts) {
  for (const solver of solvers) {
    const context = await browser.newContext({ viewport: { width: 960, height: 640 }, deviceScaleFactor: 1 });
    const page = await context.newPage();
    page.setDefaultTimeout((warmup + seconds + 300) * 1000);
    if (await openApp(page, server.url, `?particles=${n}`) !== 'running') throw new Error('the app did not start');
    await page.evaluate((s) => window.tidepool.setParam('solver', s), solver);
    if (mode) await page.evaluate((m) => window.tidepool.setParam('render_mode', m), mode);
    const t0 = Date.now();
    await after(page, warmup);
    const start = await page.evaluate(() => ({ sim: window.tidepool.stats().simTime, wall: performance.now() }));
    await after(page, seconds);
    const end = await page.evaluate(() => ({ sim: window.tidepool.stats().simTime, wall: performance.now() }));
    const s = await page.evaluate(() => window.tidepool.stats());
    const realtime = (end.sim - start.sim) / ((end.wall - start.wall) / 1000);
    const passes = s.gpuMs ?? [];
    const total = passes.reduce((a, [, ms]) => a + ms, 0);
    const label = s.iterations ? `${s.solver} (${s.iterations} it.)` : s.solver;
    const render = await page.evaluate(() => window.tidepool.params().render_mode);
    console.log(`| ${s.particles} | ${label} | ${render} | ${s.canvas.join('×')} | ${s.fps.toFixed(2)} | ${s.frameMs.toFixed(0)} | ${s.substeps} | ${realtime.toFixed(4)} | ${passes.length ? total.toFixed(1) : '–'} | ${passes.map(([k, ms]) => `${k} ${ms.toFixed(1)}`).join(', ')} | ${s.firstFrameMs.toFixed(0)} |`);
    console.error(`${n} ${solver}: ${((Date.now() - t0) / 1000).toFixed(0)} s on ${s.adapter}`);
    await context.close();
  }
}
await browser.close();
await server.close();
