// Measures the CPU path (no WebGPU: the CPU twin in a Web Worker, WebGL2 sprites) in
// headless Chromium: simulated seconds per wall second, fps and the worker's ms per frame at
// several particle counts. Build dist/ first (trunk build --release --offline), then:
//   node scripts/browser-cpu-bench.mjs [--isolated] [counts] [seconds] [scene]
// Defaults: 500,1000,1500,3000 particles, 12 s each after a 4 s warm-up, the dam break, a
// 390×844 phone viewport at device pixel ratio 2. With --isolated each count runs twice in
// the same browser: as served plainly (one thread) and cross-origin isolated (COOP/COEP:
// the threaded build's pool). Prints a Markdown table; nothing is asserted. Adaptive
// quality is off, so every run keeps its count and render scale.

import { serve, launch, openApp } from '../tests/browser/harness.mjs';

const args = process.argv.slice(2);
const isolated = args.includes('--isolated');
const [countsArg, secondsArg, sceneArg] = args.filter((a) => a !== '--isolated');
const counts = (countsArg ?? '500,1000,1500,3000').split(',').map(Number);
const seconds = Number(secondsArg ?? 12);
const scene = sceneArg ?? 'dam-break';
const warmup = 4;
const servers = [await serve()];
if (isolated) servers.push(await serve(undefined, undefined, { isolated: true }));
const browser = await launch({ webgpu: false });
const wait = (page, s) => page.evaluate((ms) => new Promise((done) => setTimeout(done, ms)), s * 1000);
console.log('| particles | backend | sim s per wall s | fps | worker ms per frame | substeps per frame |');
console.log('|---:|---|---:|---:|---:|---:|');
for (const particles of counts) for (const server of servers) {
  const context = await browser.newContext({ viewport: { width: 390, height: 844 }, deviceScaleFactor: 2 });
  const page = await context.newPage();
  page.setDefaultTimeout((warmup + seconds + 300) * 1000);
  if (await openApp(page, server.url, `?embed&scene=${scene}&particles=${particles}`) !== 'running') {
    throw new Error('the app did not start');
  }
  // Fixed particles and render scale: the controller would otherwise change what is timed.
  await page.evaluate(() => window.tidepool.setParam('adaptive_quality', 'off'));
  await wait(page, warmup);
  const first = await page.evaluate(() => ({ t: window.tidepool.stats().simTime, at: performance.now() }));
  let ms = 0;
  let fps = 0;
  let substeps = 0;
  const samples = Math.max(1, Math.round(seconds));
  for (let i = 0; i < samples; i++) {
    await wait(page, seconds / samples);
    const s = await page.evaluate(() => window.tidepool.stats());
    ms += s.cpuStepMs ?? 0;
    fps += s.fps;
    substeps += s.substeps;
  }
  const last = await page.evaluate(() => ({
    t: window.tidepool.stats().simTime, at: performance.now(), n: window.tidepool.particleCount(),
    backend: window.tidepool.stats().backend,
  }));
  const realtime = (last.t - first.t) / ((last.at - first.at) / 1000);
  console.log(`| ${last.n} | ${last.backend} | ${realtime.toFixed(2)} | ${(fps / samples).toFixed(1)} | ${(ms / samples).toFixed(1)} | ${(substeps / samples).toFixed(1)} |`);
  await context.close();
}
await browser.close();
for (const server of servers) await server.close();
