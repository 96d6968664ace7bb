// Times scene switches in the web app in headless Chromium: setParam('scene', …) through
// every preset, and importScene of the running scene (what the builder did on every drag
// frame before it updated in place), each as the JS call and until the next frame has run;
// and a builder drag update (dragItem), where the build has one.
// Build dist/ first (trunk build --release --offline), then:
//   node scripts/browser-switch-bench.mjs [particles] [rounds] [dist folder]
// Prints one Markdown table row; nothing is asserted.

import { serve, launch, openApp } from '../tests/browser/harness.mjs';
import path from 'node:path';

const particles = Number(process.argv[2] ?? 2000);
const rounds = Number(process.argv[3] ?? 2);
const dist = path.resolve(process.argv[4] ?? 'dist');
const server = await serve(dist);
const browser = await launch();
const context = await browser.newContext({ viewport: { width: 800, height: 600 }, deviceScaleFactor: 1 });
const page = await context.newPage();
if (await openApp(page, server.url, `?particles=${particles}`) !== 'running') throw new Error('the app did not start');
const result = await page.evaluate(async ([rounds]) => {
  const sim = window.tidepool;
  const scenes = sim.paramSpecs().find((s) => s.name === 'scene').options;
  const frame = () => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
  // ms of the call, and until the simulation has stepped on the new scene.
  const time = async (f) => {
    const t0 = performance.now();
    f();
    const call = performance.now() - t0;
    while (sim.stats().simTime === 0) await frame();
    return [call, performance.now() - t0];
  };
  const mean = (xs) => xs.reduce((a, b) => a + b, 0) / xs.length;
  const switches = [];
  const reloads = [];
  for (let r = 0; r < rounds; r++) {
    for (const s of scenes) {
      switches.push(await time(() => sim.setParam('scene', s)));
      const json = sim.exportScene();
      reloads.push(await time(() => sim.importScene(json)));
    }
  }
  // A builder drag: one update per pointer move, in place where the API has dragItem.
  let drag = null;
  if (sim.beginEdit) {
    sim.beginEdit();
    sim.addItem('sphere');
    const calls = [];
    for (let i = 1; i <= 20; i++) {
      const t0 = performance.now();
      sim.dragItem('obstacles', 0, 'move', 2 * i, 0);
      calls.push(performance.now() - t0);
      await frame();
    }
    sim.endDrag();
    sim.endEdit(true);
    drag = mean(calls);
  }
  return {
    drag,
    adapter: sim.stats().adapter,
    particles: sim.particleCount(),
    n: switches.length,
    switchCall: mean(switches.map((x) => x[0])),
    switchFrame: mean(switches.map((x) => x[1])),
    reloadCall: mean(reloads.map((x) => x[0])),
    reloadFrame: mean(reloads.map((x) => x[1])),
  };
}, [rounds]);
const f = (x) => x.toFixed(1);
console.log(`| ${dist} | ${result.particles} | ${result.n} | ${f(result.switchCall)} | ${f(result.switchFrame)} | ${f(result.reloadCall)} | ${f(result.reloadFrame)} | ${result.drag === null ? '–' : f(result.drag)} |`);
console.error(`on ${result.adapter}`);
await browser.close();
await server.close();
