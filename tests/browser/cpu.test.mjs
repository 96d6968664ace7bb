// The page in a browser without WebGPU: the CPU twin runs in a Web Worker and WebGL2 draws
// it, with the panel, touch, share links and embeds as on the GPU path.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { PNG } from 'pngjs';
import {
  serve, launch, freshPage, failOnErrors, TIMEOUT, PHONE, watchErrors, openApp, waitFrames, readParticles, ensureArtifacts,
} from './harness.mjs';

const env = {};
before(async () => {
  env.server = await serve();
  env.isolated = await serve(undefined, undefined, { isolated: true });
  env.unthreaded = await serve(undefined, undefined, {
    isolated: true, missing: /\/threads-[0-9a-f]+\/tidepool_bg\.wasm$/,
  });
  env.browser = await launch({ webgpu: false });
});
after(async () => {
  await env.browser?.close();
  await env.server?.close();
  await env.isolated?.close();
  await env.unthreaded?.close();
});

const page = (t, options = {}, expected = {}) => freshPage(t, env, options, expected);

function meanY(particles) {
  let sum = 0;
  for (let i = 1; i < particles.positions.length; i += 3) sum += particles.positions[i];
  return sum / (particles.positions.length / 3);
}

test('without WebGPU the water runs on the CPU in a worker and WebGL2 draws it', TIMEOUT, async (t) => {
  const { page: p, errors } = await page(t, { viewport: { width: 900, height: 600 } });
  assert.equal(await openApp(p, env.server.url, '?scene=dam-break', { path: 'cpu' }), 'running');
  const stats = await p.evaluate(() => window.tidepool.stats());
  assert.equal(stats.path, 'cpu');
  assert.match(stats.backend, /Worker/);
  assert.ok(stats.particles >= 500 && stats.particles <= 1500, `${stats.particles} particles`);
  assert.equal(await p.locator('#tp-path').isVisible(), true, 'the badge names the path');
  assert.match(await p.locator('#tp-path').innerText(), /CPU/);

  // The dam-break column falls from its start: water moves, and the page's thread stays
  // free for the panel.
  await p.evaluate(() => window.tidepool.reset());
  const a = await readParticles(p);
  await p.waitForFunction(() => window.tidepool.stats().simTime >= 0.3, null, { timeout: 120_000, polling: 50 });
  const b = await readParticles(p);
  assert.ok(b.positions.every(Number.isFinite));
  assert.ok(meanY(b) < meanY(a) - 0.01, `the column did not fall: ${meanY(a)} → ${meanY(b)}`);
  const s = await p.evaluate(() => window.tidepool.stats());
  assert.ok(s.cpuStepMs > 0, `the worker reports its step time: ${s.cpuStepMs}`);
  // Not cross-origin isolated: no shared memory, so the single-thread build.
  assert.equal(await p.evaluate(() => crossOriginIsolated), false);
  assert.match(s.backend, /Web Worker \(1 thread\)/);

  // Drawn: the water's blue against the background.
  const shot = await p.locator('#tp-canvas').screenshot();
  fs.writeFileSync(path.join(ensureArtifacts(), 'browser-cpu-webgl2.png'), shot);
  const png = PNG.sync.read(shot);
  let blue = 0;
  for (let i = 0; i < png.data.length; i += 4) {
    const [r, g, bl] = [png.data[i], png.data[i + 1], png.data[i + 2]];
    if (bl > r + 40 && bl > 80 && g > 40) blue++;
  }
  assert.ok(blue > png.width * png.height * 0.01, `only ${blue} water pixels`);

  // The panel's settings: what the CPU path runs is taken, what it cannot draw is refused.
  await p.evaluate(() => window.tidepool.setParam('solver', 'wcsph'));
  assert.equal(await p.evaluate(() => window.tidepool.params().solver), 'wcsph');
  const refused = await p.evaluate(() => {
    try { window.tidepool.setParam('render_mode', 'screen-space'); return null; } catch (e) { return e.message; }
  });
  assert.match(refused, /without WebGPU/);
  const option = p.locator('#tp-controls select[name="render_mode"] option[value="screen-space"]');
  assert.equal(await option.isDisabled(), true, 'greyed out in the panel');
  assert.match(await option.getAttribute('title'), /without WebGPU/);

  // A share link round-trips through the CPU path.
  const link = await p.evaluate(() => window.tidepool.shareString());
  await p.evaluate(async () => window.tidepool.loadShare(await window.tidepool.shareString()));
  await waitFrames(p, 2);
  assert.equal(await p.evaluate(() => window.tidepool.params().solver), 'wcsph');
  assert.ok(link.length > 10);
  assert.deepEqual(errors, []);
});

test('without WebGPU a phone pushes the water by touch, and an embed runs', TIMEOUT, async (t) => {
  const { context, page: p, errors } = await page(t, PHONE);
  assert.equal(await openApp(p, env.server.url, '?scene=pool&particles=1000', { path: 'cpu' }), 'running');
  await waitFrames(p, 3);
  const box = await p.evaluate(() => window.tidepool.container());
  const surface = [(box.min[0] + box.max[0]) / 2, 0.19, (box.min[2] + box.max[2]) / 2];
  const [x, y] = await p.evaluate((q) => window.tidepool.project(...q), surface);
  const cdp = await context.newCDPSession(p);
  const touch = (type, points) => cdp.send('Input.dispatchTouchEvent', {
    type, touchPoints: points.map(([px, py], id) => ({ x: px, y: py, id, radiusX: 4, radiusY: 4, force: 1 })),
  });
  await touch('touchStart', [[x, y]]);
  await p.waitForFunction(() => window.tidepool.stats().tool, null, { timeout: 60_000, polling: 50 });
  for (let i = 1; i <= 4; i++) {
    await touch('touchMove', [[x + 3 * i, y]]);
    await waitFrames(p, 1);
  }
  await touch('touchEnd', []);
  const v = (await readParticles(p)).velocities;
  let fastest = 0;
  for (let i = 0; i < v.length; i += 3) fastest = Math.max(fastest, Math.hypot(v[i], v[i + 1], v[i + 2]));
  assert.ok(fastest > 0.05, `the push moved nothing: ${fastest} m/s`);

  const embed = await context.newPage();
  const embedErrors = watchErrors(embed);
  failOnErrors(t, embedErrors);
  assert.equal(await openApp(embed, env.server.url, '?embed&scene=drop&particles=800', { path: 'cpu' }), 'running');
  await waitFrames(embed, 2);
  assert.equal(await embed.evaluate(() => window.tidepool.stats().path), 'cpu');
  assert.deepEqual(errors, []);
  assert.deepEqual(embedErrors, []);
});

test('cross-origin isolated, the CPU twin runs on a pool of threads in the worker', TIMEOUT, async (t) => {
  const { page: p, errors } = await page(t, { viewport: { width: 900, height: 600 } });
  assert.equal(await openApp(p, env.isolated.url, '?scene=dam-break', { path: 'cpu' }), 'running');
  assert.equal(await p.evaluate(() => crossOriginIsolated), true);
  const a = await readParticles(p);
  await waitFrames(p, 12);
  const b = await readParticles(p);
  assert.ok(b.positions.every(Number.isFinite));
  assert.ok(meanY(b) < meanY(a) - 0.005, `the column did not fall: ${meanY(a)} → ${meanY(b)}`);
  const s = await p.evaluate(() => window.tidepool.stats());
  assert.equal(s.path, 'cpu');
  const threads = Number(s.backend.match(/Web Worker \((\d+) threads\)/)?.[1]);
  const cores = await p.evaluate(() => navigator.hardwareConcurrency);
  assert.equal(threads, Math.min(8, Math.max(2, cores - 1)), s.backend);
  assert.deepEqual(await p.evaluate(() => window.tidepool.notices()), []);
  assert.deepEqual(errors, []);
});

test('cross-origin isolated, a threaded build that does not load leaves one thread and says so', TIMEOUT, async (t) => {
  // The missing file is the one error the browser logs.
  const missing = { allow: [/Failed to load resource/] };
  const { page: p, errors } = await page(t, { viewport: { width: 600, height: 400 } }, missing);
  assert.equal(await openApp(p, env.unthreaded.url, '?scene=drop&particles=800', { path: 'cpu' }), 'running');
  await waitFrames(p, 3);
  const s = await p.evaluate(() => window.tidepool.stats());
  assert.match(s.backend, /Web Worker \(1 thread\)/);
  const notices = await p.evaluate(() => window.tidepool.notices());
  assert.ok(notices.some((n) => /runs on one thread/.test(n)), JSON.stringify(notices));
  // The missing file is the one error the browser logs.
  assert.deepEqual(errors.filter((e) => !/Failed to load resource/.test(e)), []);
});
