// Measures every render method in headless Chromium (SwiftShader WebGPU) at canvas sizes of
// your choice: GPU ms per render pass (the app's timestamp stats, averaged over samples) and
// fps, with the simulation running. Build dist/ first (trunk build --release --offline), then:
//   node scripts/browser-render-bench.mjs [particles] [WxH,...] [seconds] [modes] [settings]
// Defaults: 16000 particles, 1280x720,585x1266, 12 s per method after a 6 s warm-up. The page
// runs as an embed (no panel) at device pixel ratio 1 and render scale 1, so the canvas is
// the given size. `modes` (comma-separated) limits the methods, `settings` (name=value,
// comma-separated, as `setParam` takes them) sets more before each run; TIDEPOOL_DIST=DIR measures
// another build (say, the previous commit's, beside this one's). Prints a Markdown table row
// per run; nothing is asserted.

import { serve, launch, openApp } from '../tests/browser/harness.mjs';

const particles = Number(process.argv[2] ?? 16000);
const sizes = (process.argv[3] ?? '1280x720,585x1266').split(',').map((s) => s.split('x').map(Number));
const seconds = Number(process.argv[4] ?? 12);
const only = process.argv[5]?.split(',');
const settings = (process.argv[6] ?? '').split(',').filter(Boolean).map((kv) => kv.split('='));
const warmup = 6;
const server = await serve(process.env.TIDEPOOL_DIST);
const browser = await launch();
const after = (page, s) => page.evaluate((ms) => new Promise((done) => setTimeout(done, ms)), s * 1000);
console.log('| canvas | particles | method | fps | GPU render ms/frame | per pass, ms/frame |');
console.log('|---|---:|---|---:|---:|---|');
for (const [width, height] of sizes) {
  const context = await browser.newContext({ viewport: { width, height }, deviceScaleFactor: 1 });
  const page = await context.newPage();
  page.setDefaultTimeout((warmup + seconds + 300) * 1000);
  if (await openApp(page, server.url, `?embed&particles=${particles}`) !== 'running') throw new Error('the app did not start');
  await page.evaluate(() => window.tidepool.setParam('render_scale', 1));
  for (const [name, value] of settings) await page.evaluate(([n, v]) => window.tidepool.setParam(n, v), [name, value]);
  const spec = await page.evaluate(() => window.tidepool.paramSpecs().find((s) => s.name === 'render_mode'));
  const skip = new Set(spec.unavailable.map((u) => u.option));
  for (const mode of spec.options.filter((m) => !skip.has(m) && (!only || only.includes(m)))) {
    await page.evaluate((m) => window.tidepool.setParam('render_mode', m), mode);
    await after(page, warmup);
    const sums = new Map();
    let samples = 0;
    const steps = Math.max(1, Math.round(seconds * 2));
    for (let i = 0; i < steps; i++) {
      await after(page, seconds / steps);
      const s = await page.evaluate(() => window.tidepool.stats());
      if (!s.renderGpuMs) continue;
      samples++;
      for (const [pass, ms] of s.renderGpuMs) sums.set(pass, (sums.get(pass) ?? 0) + ms);
    }
    const s = await page.evaluate(() => window.tidepool.stats());
    const passes = [...sums].map(([pass, ms]) => [pass, ms / Math.max(samples, 1)]);
    const total = passes.reduce((a, [, ms]) => a + ms, 0);
    console.log(`| ${s.canvas.join('×')} | ${s.particles} | ${mode} | ${s.fps.toFixed(2)} | ${samples ? total.toFixed(1) : '–'} | ${passes.map(([k, ms]) => `${k} ${ms.toFixed(1)}`).join(', ')} |`);
  }
  await context.close();
}
await browser.close();
await server.close();
