// End-to-end tests of the built app (dist/) in headless Chromium with SwiftShader WebGPU.
// Every wait is on a condition, never a fixed sleep.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { PNG } from 'pngjs';
import {
  launch, watchErrors, openApp, waitFrames, readParticles, ensureArtifacts, PHONE, TIMEOUT, sharedBrowser, freshPage,
} from './harness.mjs';

const env = sharedBrowser();

// How many particles lie within `radius` of `centre`, and the fastest of them, m/s.
function under({ positions, velocities }, centre, radius) {
  let count = 0;
  let fastest = 0;
  for (let i = 0; i < positions.length; i += 3) {
    const r = Math.hypot(...[0, 1, 2].map((k) => positions[i + k] - centre[k]));
    if (r >= radius) continue;
    count++;
    fastest = Math.max(fastest, Math.hypot(velocities[i], velocities[i + 1], velocities[i + 2]));
  }
  return { count, fastest };
}

test('the page loads without errors and the simulation advances', TIMEOUT, async (t) => {
  const { context, page, errors } = await freshPage(t, env, { viewport: { width: 960, height: 640 } });
  assert.equal(await openApp(page, env.server.url, '?particles=1500'), 'running');
  const n = await page.evaluate(() => window.tidepool.particleCount());
  assert.ok(n > 1000 && n < 2000, `${n} particles`);
  const a = await readParticles(page);
  await waitFrames(page, 3);
  const b = await readParticles(page);
  assert.equal(a.positions.length, 3 * n);
  let moved = 0;
  for (let i = 0; i < a.positions.length; i++) moved = Math.max(moved, Math.abs(a.positions[i] - b.positions[i]));
  assert.ok(moved > 1e-4, `particles moved at most ${moved} m between reads`);
  assert.ok(b.positions.every(Number.isFinite));

  // The canvas shows the fluid: a screenshot that is far from one uniform colour, with
  // the water's blue in it.
  const shot = await page.locator('#tp-canvas').screenshot();
  fs.writeFileSync(path.join(ensureArtifacts(), 'browser-particle-view.png'), shot);
  const png = PNG.sync.read(shot);
  let blue = 0;
  const colours = new Set();
  for (let i = 0; i < png.data.length; i += 4) {
    const [r, g, bl] = [png.data[i], png.data[i + 1], png.data[i + 2]];
    if (bl > r + 40 && bl > 80) blue++;
    colours.add((r >> 3) << 10 | (g >> 3) << 5 | (bl >> 3));
  }
  const pixels = png.width * png.height;
  assert.ok(blue > pixels * 0.005, `only ${blue} of ${pixels} pixels show water`);
  assert.ok(colours.size > 50, `only ${colours.size} distinct colours`);

  const stats = await page.evaluate(() => window.tidepool.stats());
  assert.ok(stats.fps > 0 && stats.particles === n);
  console.log(`first frame ${stats.firstFrameMs.toFixed(0)} ms after navigation on ${stats.adapter}`);
  assert.deepEqual(errors, []);
});

test('a hidden page does no GPU work and resumes one frame on, not the time it was away', TIMEOUT, async (t) => {
  const { page, errors } = await freshPage(t, env, { viewport: { width: 640, height: 480 } });
  assert.equal(await openApp(page, env.server.url, '?particles=800'), 'running');
  await waitFrames(page, 3);
  // The page's visibility as the browser reports it to the page, and the event it fires;
  // Chromium still runs animation frames here, so only the app's own check stops its loop.
  const hidden = await page.evaluate(() => {
    Object.defineProperty(document, 'visibilityState', { configurable: true, get: () => 'hidden' });
    Object.defineProperty(document, 'hidden', { configurable: true, get: () => true });
    document.dispatchEvent(new Event('visibilitychange'));
    return window.tidepool.stats();
  });
  // A second of wall time and dozens of the page's animation frames.
  await page.evaluate(() => new Promise((resolve) => {
    const until = performance.now() + 1000;
    const tick = () => (performance.now() < until ? requestAnimationFrame(tick) : resolve());
    requestAnimationFrame(tick);
  }));
  const away = await page.evaluate(() => window.tidepool.stats());
  assert.equal(away.frames, hidden.frames, 'frames ran while hidden');
  assert.equal(away.simTime, hidden.simTime);
  // The app's frame was asked for when the page showed, so it runs before this one.
  const { shown, next } = await page.evaluate(async () => {
    Object.defineProperty(document, 'visibilityState', { configurable: true, get: () => 'visible' });
    Object.defineProperty(document, 'hidden', { configurable: true, get: () => false });
    document.dispatchEvent(new Event('visibilitychange'));
    const s = window.tidepool.stats();
    await new Promise((r) => requestAnimationFrame(r));
    return { shown: s, next: window.tidepool.stats() };
  });
  assert.equal(next.frames, shown.frames + 1);
  // One of this device's frames at most (its mean frame time, never more than the 1/30 s a
  // frame may catch up on), however long the page was away.
  const frame = Math.min(shown.frameMs / 1000, 1 / 30);
  const jump = next.simTime - hidden.simTime;
  assert.ok(jump > 0 && jump <= frame + 1e-6, `sim time jumped ${jump} s after 1 s hidden; a frame is ${frame} s`);
  await waitFrames(page, 2);
  console.log(`hidden 1 s: no frames; on showing, sim time +${(jump * 1000).toFixed(1)} ms (a frame: ${(frame * 1000).toFixed(1)} ms)`);
  assert.deepEqual(errors, []);
});

test('a panel slider sets the parameter; bad API values throw and the app runs on', TIMEOUT, async (t) => {
  const { context, page, errors } = await freshPage(t, env, { viewport: { width: 1200, height: 800 } });
  assert.equal(await openApp(page, env.server.url, '?particles=1000'), 'running');
  await page.locator('#tp-p-viscosity').fill('7.5');
  assert.equal(await page.evaluate(() => window.tidepool.params().viscosity), 7.5);
  await page.getByLabel('Viscosity value', { exact: true }).fill('3.25');
  await page.getByLabel('Viscosity value', { exact: true }).press('Enter');
  assert.equal(await page.evaluate(() => window.tidepool.params().viscosity), 3.25);
  await page.locator('#tp-p-colormap').selectOption('turbo');
  assert.equal(await page.evaluate(() => window.tidepool.params().colormap), 'turbo');

  const refused = await page.evaluate(() => {
    const out = [];
    for (const [name, value] of [['damping', 5], ['stiffness', NaN], ['nonsense', 1], ['sort', 'quick'], ['particles', 1e9], ['solver', 'sph'], ['iterations', 0], ['scorr', -1],
      ['density_tolerance', -1], ['surface_tension', NaN], ['adhesion', 1e9], ['wall_friction', -2], ['iterations', 1e6]]) {
      try {
        window.tidepool.setParam(name, value);
        out.push(`${name}: accepted`);
      } catch (e) {
        out.push(`${e instanceof Error ? 'Error' : typeof e}: ${e.message}`);
      }
    }
    return out;
  });
  assert.match(refused[0], /^Error: damping: 5 is outside the valid range 0\.\.=1/);
  assert.match(refused[1], /^Error: stiffness must be a finite number/);
  assert.match(refused[2], /^Error: unknown parameter "nonsense"/);
  assert.match(refused[3], /^Error: unknown sort method "quick"/);
  assert.match(refused[4], /^Error: particles: 1000000000 is outside the valid range/);
  assert.match(refused[5], /^Error: unknown solver "sph"/);
  assert.match(refused[6], /^Error: iterations: 0 is outside the valid range 1\.\.=100/);
  assert.match(refused[7], /^Error: scorr: -1 is outside the valid range/);
  assert.match(refused[8], /^Error: density_tolerance: -1 % is outside the valid range 0\.\.=100 %/);
  assert.match(refused[9], /^Error: surface_tension must be a finite number/);
  assert.match(refused[10], /^Error: adhesion: 1000000000 m\/s² is outside the valid range 0\.\.=100 m\/s²/);
  assert.match(refused[11], /^Error: wall_friction: -2 1\/s is outside the valid range 0\.\.=1000 1\/s/);
  assert.match(refused[12], /^Error: iterations: 1000000 is outside the valid range 1\.\.=100/);
  // The solver switches live, in the panel and the API, and the stats say which one runs.
  // (A frame runs once the GPU has accepted what the last change allocated.)
  // PBF's iterations come back from the GPU a frame or two after they ran.
  await page.waitForFunction(() => window.tidepool.stats().iterations != null, null, { timeout: 60_000 });
  let s = await page.evaluate(() => window.tidepool.stats());
  assert.equal(s.solver, 'pbf');
  assert.equal(s.iterationCap, 50);
  assert.ok(s.iterations >= 0 && s.iterations <= 50, `${s.iterations} iterations`);
  assert.ok(s.densityError.length === 2 && s.densityError.every((e) => e >= 0 && e < 1), `${s.densityError}`);
  assert.ok(s.realtime > 0 && Number.isFinite(s.realtime));
  const pbfDt = s.dt;
  await page.locator('#tp-p-solver').selectOption('wcsph');
  assert.equal(await page.evaluate(() => window.tidepool.params().solver), 'wcsph');
  await waitFrames(page, 3);
  s = await page.evaluate(() => window.tidepool.stats());
  assert.equal(s.solver, 'wcsph');
  assert.ok(s.iterations == null, `WCSPH has no iterations, got ${s.iterations}`);
  // Its step follows the speed of sound, not the flow.
  assert.ok(s.dt < pbfDt / 5, `WCSPH's step ${s.dt} s against PBF's ${pbfDt} s`);
  await page.evaluate(() => window.tidepool.setParam('solver', 'pbf'));
  await page.evaluate(() => window.tidepool.setParam('iterations', 3));
  // The cap is the setting at once; the count used comes back from the GPU frames later.
  await page.waitForFunction(() => window.tidepool.stats().iterationCap === 3, null, { timeout: 60_000 });
  await page.waitForFunction(() => { const n = window.tidepool.stats().iterations; return n != null && n <= 3; }, null, { timeout: 60_000 });
  s = await page.evaluate(() => window.tidepool.stats());
  assert.equal(s.solver, 'pbf');
  assert.ok(s.iterations > 0, `${s.iterations} iterations under a cap of 3`);
  // The panel's stats refresh on an interval, not every frame.
  await page.waitForFunction(() => /pbf, [\d.]+ of 3 iterations/.test(document.querySelector('#tp-stats').textContent), null, { timeout: 30_000 });
  const p = await page.evaluate(() => window.tidepool.params());
  assert.equal(p.damping, 0.3);
  assert.equal(p.viscosity, 3.25);
  await waitFrames(page, 2);
  // A bad value typed into the panel is shown in words, not thrown at the user.
  await page.getByLabel('Wall damping value', { exact: true }).fill('9');
  await page.getByLabel('Wall damping value', { exact: true }).press('Enter');
  await page.waitForFunction(() => document.getElementById('tp-message').textContent.includes('valid range'));
  assert.deepEqual(errors, []);
});

test('on a phone, a touch drag pushes the water and a pinch zooms', TIMEOUT, async (t) => {
  const { context, page, errors } = await freshPage(t, env, PHONE);
  assert.equal(await openApp(page, env.server.url, '?scene=pool&particles=1500'), 'running');
  await waitFrames(page, 4);
  const cdp = await context.newCDPSession(page);
  const touch = (type, points) => cdp.send('Input.dispatchTouchEvent', {
    type, touchPoints: points.map(([x, y], id) => ({ x, y, id, radiusX: 4, radiusY: 4, force: 1 })),
  });

  // The middle of the pool's surface, where a finger lands on the water.
  const box = await page.evaluate(() => window.tidepool.container());
  const surface = [(box.min[0] + box.max[0]) / 2, 0.19, (box.min[2] + box.max[2]) / 2];
  const [x, y] = await page.evaluate((p) => window.tidepool.project(...p), surface);
  // The tool at full strength, as a user turns it up to make a splash.
  await page.evaluate(() => window.tidepool.setParam('interaction_strength', 300));
  const radius = await page.evaluate(() => window.tidepool.params().interaction_radius);
  const untouched = await readParticles(page);

  await touch('touchStart', [[x, y]]);
  await page.waitForFunction(() => window.tidepool.stats().tool, null, { timeout: 60_000, polling: 50 });
  const centre = await page.evaluate(() => window.tidepool.stats().tool);
  const before = under(untouched, centre, radius);
  let fastest = 0;
  let after;
  for (let i = 1; i <= 5; i++) {
    await touch('touchMove', [[x + 2 * i, y]]);
    await waitFrames(page, 1);
    after = under(await readParticles(page), centre, radius);
    fastest = Math.max(fastest, after.fastest);
  }
  await touch('touchEnd', []);
  await page.waitForFunction(() => !window.tidepool.stats().interacting && !window.tidepool.stats().tool);
  console.log(`under the finger: ${before.count} particles, fastest ${before.fastest} m/s before; ` +
    `${after.count} particles after, fastest ${fastest} m/s during the drag`);
  // Incompressible water cannot pile up under the finger: the push drives it out from there
  // (PBF spreads the push over the pool rather than speeding up the few particles left).
  // (About half are left after five frames; 0.6 leaves room for the frame timing.)
  assert.ok(after.count < 0.6 * before.count,
    `${before.count} particles under the finger before, ${after.count} after the push`);

  // Pinch out, away from the water: the camera moves closer.
  const d0 = await page.evaluate(() => window.tidepool.camera().distance);
  await touch('touchStart', [[150, 120], [240, 120]]);
  for (let i = 1; i <= 5; i++) await touch('touchMove', [[150 - 10 * i, 120], [240 + 10 * i, 120]]);
  await touch('touchEnd', []);
  const d1 = await page.evaluate(() => window.tidepool.camera().distance);
  assert.ok(d1 < d0 * 0.8, `camera distance ${d0} → ${d1}`);
  // And back in: it moves away again.
  await touch('touchStart', [[100, 120], [290, 120]]);
  for (let i = 1; i <= 5; i++) await touch('touchMove', [[100 + 15 * i, 120], [290 - 15 * i, 120]]);
  await touch('touchEnd', []);
  const d2 = await page.evaluate(() => window.tidepool.camera().distance);
  assert.ok(d2 > d1 * 1.5, `camera distance ${d1} → ${d2}`);

  // The page itself never zoomed or scrolled.
  const view = await page.evaluate(() => [visualViewport.scale, scrollX, scrollY]);
  assert.deepEqual(view, [1, 0, 0]);
  assert.deepEqual(errors, []);
});

test('on a phone the panel is a collapsible sheet and the canvas stays visible', TIMEOUT, async (t) => {
  const { page } = await freshPage(t, env, PHONE);
  assert.equal(await openApp(page, env.server.url, '?particles=800'), 'running');
  // The drawing-buffer sizes below are the default render scale's, which adaptive quality
  // would lower on SwiftShader.
  await page.evaluate(() => window.tidepool.setParam('adaptive_quality', 'off'));
  const toggle = page.locator('#tp-panel-toggle');
  const body = page.locator('#tp-panel-body');
  await toggle.waitFor();
  assert.equal(await toggle.getAttribute('aria-expanded'), 'false');
  assert.equal(await body.isVisible(), false);
  const canvas = await page.locator('#tp-canvas').boundingBox();
  assert.deepEqual([canvas.width, canvas.height], [390, 844]);
  // The render scale keeps a DPR-3 phone at 1.5 device pixels per CSS pixel.
  const stats = await page.evaluate(() => window.tidepool.stats());
  assert.deepEqual(stats.canvas, [585, 1266]);

  await toggle.click();
  assert.equal(await toggle.getAttribute('aria-expanded'), 'true');
  assert.equal(await body.isVisible(), true);
  const panel = await page.locator('#tp-panel').boundingBox();
  await page.screenshot({ path: path.join(ensureArtifacts(), 'browser-phone-panel.png') });
  assert.ok(panel.height <= 844 * 0.5 + 1, `open sheet is ${panel.height}px of 844`);
  assert.ok(panel.y >= 844 * 0.5 - 1, 'the top half of the screen stays clear');
  // The canvas shrinks to the clear half and keeps the water framed there.
  await page.waitForFunction(() => window.tidepool.stats().canvas[1] < 700);
  const half = await page.locator('#tp-canvas').boundingBox();
  assert.ok(half.y + half.height <= panel.y + 1, `canvas ${JSON.stringify(half)} under the sheet at ${panel.y}`);
  // Every control has a label, and the controls are reachable by keyboard.
  const unlabelled = await page.evaluate(() => [...document.querySelectorAll('#tp-controls input, #tp-controls select')]
    .filter((el) => !(el.labels?.length || el.getAttribute('aria-label'))).length);
  assert.equal(unlabelled, 0);
  await page.locator('#tp-p-stiffness').focus();
  await page.keyboard.press('ArrowRight');
  assert.ok(await page.evaluate(() => window.tidepool.params().stiffness) > 400);

  await toggle.click();
  assert.equal(await body.isVisible(), false);
  await page.waitForFunction(() => window.tidepool.stats().canvas[1] === 1266);
});

test('the keyboard pauses, steps and hides the panel', TIMEOUT, async (t) => {
  const { page } = await freshPage(t, env, { viewport: { width: 1000, height: 700 } });
  assert.equal(await openApp(page, env.server.url, '?particles=600'), 'running');
  await page.locator('#tp-canvas').click({ position: { x: 20, y: 20 } });
  await page.keyboard.press('Space');
  assert.equal(await page.evaluate(() => window.tidepool.isPaused()), true);
  const t0 = await page.evaluate(() => window.tidepool.stats().simTime);
  await page.keyboard.press('s');
  await page.waitForFunction((t) => window.tidepool.stats().simTime > t, t0);
  await page.keyboard.press('h');
  assert.equal(await page.locator('#tp-panel').isVisible(), false);
  await page.keyboard.press('h');
  await page.keyboard.press('Space');
  assert.equal(await page.evaluate(() => window.tidepool.isPaused()), false);
});

test('without WebGPU or WebGL2 the page says so and names browsers that have WebGPU', TIMEOUT, async (t) => {
  const plain = await launch({ webgpu: false, webgl: false });
  t.after(() => plain.close());
  const page = await plain.newPage();
  const errors = watchErrors(page);
  assert.equal(await openApp(page, env.server.url), 'no-webgpu');
  const notice = page.locator('#tp-no-webgpu');
  assert.equal(await notice.isVisible(), true);
  const text = await notice.innerText();
  for (const words of ['needs WebGPU or WebGL2', 'no WebGL2', 'Chrome', 'Safari', 'Firefox', 'enable-unsafe-webgpu']) {
    assert.ok(text.includes(words), `the notice lacks "${words}": ${text}`);
  }
  assert.deepEqual(errors.filter((e) => e.startsWith('page:')), []);
});

test('the page runs under a strict Content-Security-Policy that refuses inline scripts', TIMEOUT, async (t) => {
  const res = await fetch(env.server.url);
  const policy = res.headers.get('content-security-policy');
  assert.match(policy, /default-src 'self'/);
  assert.match(policy, /script-src 'self' 'wasm-unsafe-eval'/);
  assert.match(policy, /frame-ancestors \*/);
  assert.doesNotMatch(policy, /unsafe-inline/);
  const html = await res.text();
  assert.doesNotMatch(html, /<script(?![^>]*\bsrc=)[^>]*>/, 'every script has a src');
  const injected = { allow: [/CSP violation: script-src/, /Executing inline script violates the following Content Security Policy/] };
  const { page, errors } = await freshPage(t, env, { viewport: { width: 900, height: 600 } }, injected);
  assert.equal(await openApp(page, env.server.url, '?particles=1000'), 'running');
  await waitFrames(page, 2);
  assert.deepEqual(errors, [], 'the app itself breaks no rule');
  // The policy is in force: an inline script does not run, and the violation is reported.
  const ran = await page.evaluate(() => {
    const s = document.createElement('script');
    s.textContent = 'window.inlineRan = true;';
    document.head.append(s);
    return window.inlineRan === true;
  });
  assert.equal(ran, false);
  await page.waitForFunction(() => true);
  assert.ok(errors.some((e) => /CSP violation: script-src/.test(e)), `no violation reported: ${errors}`);
});

test('ray-marched and marching-cubes water render with their timings, settings and links', TIMEOUT, async (t) => {
  const { page, errors } = await freshPage(t, env, { viewport: { width: 900, height: 600 } });
  assert.equal(await openApp(page, env.server.url, '?particles=1500'), 'running');
  const specs = await page.evaluate(() => window.tidepool.paramSpecs());
  const mode = specs.find((s) => s.name === 'render_mode');
  assert.deepEqual(mode.options, ['screen-space', 'particles', 'ray-march', 'marching-cubes']);
  assert.deepEqual(mode.unavailable, [], 'SwiftShader runs every method');
  const dir = ensureArtifacts();
  for (const [name, passes] of [['ray-march', 3], ['marching-cubes', 5]]) {
    await page.locator('#tp-p-render_mode').selectOption(name);
    await waitFrames(page, 3);
    const shot = await page.locator('#tp-canvas').screenshot();
    fs.writeFileSync(path.join(dir, `browser-${name}.png`), shot);
    const png = PNG.sync.read(shot);
    let blue = 0;
    for (let i = 0; i < png.data.length; i += 4) blue += png.data[i + 2] > png.data[i] + 30 ? 1 : 0;
    assert.ok(blue > png.data.length / 4 / 100, `${name}: only ${blue} water-blue pixels`);
    assert.equal(await page.evaluate(() => window.tidepool.stats().timestamps), true, 'SwiftShader WebGPU offers timestamp queries');
    await page.waitForFunction((n) => {
      const s = window.tidepool.stats();
      return s.renderGpuMs && s.renderGpuMs.length === n;
    }, passes, { timeout: 60_000 });
    await page.locator('#tp-p-debug_view').selectOption('normals');
    await waitFrames(page, 2);
    const normals = await page.locator('#tp-canvas').screenshot();
    assert.notEqual(normals.toString('base64'), shot.toString('base64'), `${name}: the normals view differs`);
    await page.locator('#tp-p-debug_view').selectOption('none');
  }
  // Volume settings are settings like any other: ranges, refusals in words, share links.
  const refused = await page.evaluate(() => {
    try {
      window.tidepool.setParam('volume_resolution', 100000);
      return 'accepted';
    } catch (e) {
      return String(e.message ?? e);
    }
  });
  assert.match(refused, /volume_resolution.*outside the valid range/);
  await page.evaluate(() => {
    window.tidepool.setParam('volume_resolution', 64);
    window.tidepool.setParam('iso_level', 0.4);
  });
  await waitFrames(page, 2);
  // The stats say which resolution the volume runs at.
  const volume = await page.evaluate(() => window.tidepool.stats().volume);
  assert.equal(volume.length, 3);
  assert.ok(volume.every((n) => Number.isInteger(n) && n > 1) && Math.max(...volume) <= 64, `volume ${volume}`);
  const link = await page.evaluate(() => window.tidepool.shareString());
  await page.evaluate(() => {
    window.tidepool.setParam('render_mode', 'particles');
    window.tidepool.setParam('volume_resolution', 128);
  });
  await page.evaluate((l) => window.tidepool.loadShare(l), link);
  await waitFrames(page, 2);
  const p = await page.evaluate(() => window.tidepool.params());
  assert.equal(p.render_mode, 'marching-cubes');
  assert.equal(p.volume_resolution, 64);
  assert.equal(p.iso_level, 0.4);
  assert.deepEqual(errors, []);
});

test('screen-space water and every debug view render without errors', TIMEOUT, async (t) => {
  const { context, page, errors } = await freshPage(t, env, { viewport: { width: 900, height: 600 } });
  assert.equal(await openApp(page, env.server.url, '?particles=1500'), 'running');
  assert.equal(await page.evaluate(() => window.tidepool.params().render_mode), 'screen-space');
  const dir = ensureArtifacts();
  const shots = new Map();
  for (const view of ['none', 'depth', 'smoothed-depth', 'normals', 'thickness']) {
    await page.locator('#tp-p-debug_view').selectOption(view);
    await waitFrames(page, 2);
    const shot = await page.locator('#tp-canvas').screenshot();
    fs.writeFileSync(path.join(dir, `browser-screen-space-${view}.png`), shot);
    shots.set(view, shot);
  }
  const distinct = new Set([...shots.values()].map((b) => b.toString('base64')));
  assert.equal(distinct.size, shots.size, 'every debug view shows a different image');
  // Both filters, and the water colour from the panel.
  await page.locator('#tp-p-debug_view').selectOption('none');
  await page.locator('#tp-p-filter').selectOption('narrow-range');
  await page.locator('#tp-p-water_colour').fill('#2a8f6a');
  await waitFrames(page, 2);
  const p = await page.evaluate(() => window.tidepool.params());
  assert.equal(p.filter, 'narrow-range');
  assert.equal(p.water_colour, '#2a8f6a');
  // Anisotropic splats from the panel, on the water as it stands (paused, so the frames
  // only draw and the simulation's frame count stands still): the solver's neighbour lists
  // become ellipsoids, and the picture changes.
  const drawn = () => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  await page.evaluate(() => window.tidepool.pause());
  await drawn();
  const spheres = await page.locator('#tp-canvas').screenshot();
  await page.locator('#tp-p-anisotropy').check();
  await drawn();
  const ellipsoids = await page.locator('#tp-canvas').screenshot();
  fs.writeFileSync(path.join(dir, 'browser-screen-space-anisotropic.png'), ellipsoids);
  assert.equal(await page.evaluate(() => window.tidepool.params().anisotropy), 'on');
  assert.notEqual(ellipsoids.toString('base64'), spheres.toString('base64'), 'ellipsoids look like spheres');
  await page.evaluate(() => window.tidepool.resume());
  // Per-pass render times: SwiftShader's WebGPU has timestamp queries.
  assert.equal(await page.evaluate(() => window.tidepool.stats().timestamps), true, 'SwiftShader WebGPU offers timestamp queries');
  await page.waitForFunction(() => {
    const s = window.tidepool.stats();
    return s.renderGpuMs && s.renderGpuMs.length === 7;
  }, null, { timeout: 60_000 });
  // Whitewater from the panel: its passes run, and are timed, while the water moves.
  await page.locator('#tp-p-whitewater').check();
  assert.equal(await page.evaluate(() => window.tidepool.params().whitewater), 'on');
  await page.waitForFunction(() => {
    const s = window.tidepool.stats();
    const pass = (s.renderGpuMs ?? []).find(([name]) => name === 'whitewater');
    return pass && pass[1] > 0;
  }, null, { timeout: 60_000 });
  await waitFrames(page, 2);
  fs.writeFileSync(path.join(dir, 'browser-screen-space-whitewater.png'), await page.locator('#tp-canvas').screenshot());
  const png = PNG.sync.read(shots.get('none'));
  const colours = new Set();
  for (let i = 0; i < png.data.length; i += 4) colours.add((png.data[i] >> 3) << 10 | (png.data[i + 1] >> 3) << 5 | (png.data[i + 2] >> 3));
  assert.ok(colours.size > 50, `only ${colours.size} distinct colours`);
  assert.deepEqual(errors, []);
});

// The benchmark's small plan for tests: two counts, one scale, every mode and solver.
// 8 measured frames: at 2 fps on a loaded machine, 4 let no render timing read back in time.
const SMALL_BENCH = { frames: 8, warmup: 2, particles: [600, 900], scales: [0.5] };

test('sim.benchmark times every render method and both solvers, then gives the settings back', TIMEOUT, async (t) => {
  const { page, errors } = await freshPage(t, env, { viewport: { width: 900, height: 600 } });
  assert.equal(await openApp(page, env.server.url, '?particles=800'), 'running');
  // Adaptive quality would step on SwiftShader around the benchmark, between the reads.
  await page.evaluate(() => window.tidepool.setParam('adaptive_quality', 'off'));
  await page.evaluate(() => window.tidepool.setParam('viscosity', 6));
  const before = await page.evaluate(() => window.tidepool.params());
  const specs = await page.evaluate(() => window.tidepool.paramSpecs());
  const modes = specs.find((s) => s.name === 'render_mode').options;
  const solvers = specs.find((s) => s.name === 'solver').options;

  const r = await page.evaluate((options) => window.tidepool.benchmark(options), SMALL_BENCH);
  console.log(r.share);
  assert.equal(r.runs.length, 2 * modes.length * solvers.length);
  for (const m of modes) assert.ok(r.runs.some((run) => run.mode === m), `${m} never ran`);
  for (const s of solvers) assert.ok(r.runs.some((run) => run.solver === s), `${s} never ran`);
  for (const run of r.runs) {
    for (const key of ['fps', 'frameMs', 'realtime', 'substeps', 'count']) {
      assert.ok(Number.isFinite(run[key]) && run[key] > 0, `${key} of ${JSON.stringify(run)}`);
    }
    for (const [, ms] of [...(run.renderGpuMs ?? []), ...(run.solverGpuMs ?? [])]) {
      assert.ok(Number.isFinite(ms) && ms >= 0, `${ms} ms in ${JSON.stringify(run)}`);
    }
  }
  // SwiftShader's WebGPU has timestamp queries: the runs must carry GPU times.
  assert.equal(r.timestamps, true, 'SwiftShader WebGPU offers timestamp queries');
  assert.ok(r.runs.some((run) => run.renderGpuMs && run.solverGpuMs), 'no GPU times read back');
  const lines = r.csv.trim().split('\n');
  assert.match(lines[0], /^adapter,mode,solver,particles,/);
  assert.equal(lines.length, r.runs.length + 1);
  assert.match(r.share, /^Tidepool benchmark on /);
  assert.match(r.svg, /^<svg [^>]*viewBox/);
  assert.deepEqual(await page.evaluate(() => window.tidepool.params()), before);

  // While one runs, settings are refused in words; a cancelled one rejects with AbortError.
  const outcome = await page.evaluate(async () => {
    const sim = window.tidepool;
    const pending = sim.benchmark({ frames: 100 });
    let refused = '';
    try { sim.setParam('viscosity', 1); } catch (e) { refused = e.message; }
    const second = await sim.benchmark({}).catch((e) => e.message);
    sim.cancelBenchmark();
    const cancelled = await pending.then(() => 'resolved', (e) => `${e.name}: ${e.message}`);
    return { refused, second, cancelled };
  });
  assert.match(outcome.refused, /a benchmark is running/);
  assert.match(outcome.second, /a benchmark is running/);
  assert.match(outcome.cancelled, /^AbortError: the benchmark was cancelled/);
  // Bad options are refused in words, and nothing starts.
  const bad = await page.evaluate(async () => Promise.all([
    { modes: ['ray-traced'] }, { frames: NaN }, { particles: [] }, { framez: 3 }, 'fast',
  ].map((o) => window.tidepool.benchmark(o).then(() => 'accepted', (e) => e.message))));
  assert.match(bad[0], /unknown render mode "ray-traced": use /);
  assert.match(bad[1], /frames must be a finite number, got NaN or null/);
  assert.match(bad[2], /particles is empty/);
  assert.match(bad[3], /unknown benchmark option "framez"/);
  assert.match(bad[4], /must be an object/);
  assert.equal(await page.evaluate(() => window.tidepool.benchmarkProgress()), null);
  assert.deepEqual(await page.evaluate(() => window.tidepool.params()), before);
  assert.deepEqual(errors, []);
});

test('?bench runs the benchmark alone and shows its chart, a CSV download and a share text', TIMEOUT, async (t) => {
  const { context, page, errors } = await freshPage(t, env, PHONE);
  const query = '?bench&frames=3&warmup=1&particles=500,800&scales=0.5&solvers=pbf,wcsph';
  assert.equal(await openApp(page, env.server.url, query), 'running');
  assert.equal(await page.locator('#tp-panel').isVisible(), false);
  await page.locator('#tp-bench-status').filter({ hasText: /Benchmark \d+ of \d+: / }).waitFor({ timeout: 60_000 });
  const chart = page.locator('#tp-bench-chart svg');
  await chart.waitFor({ timeout: 240_000 });
  const runs = await page.locator('#tp-bench-table tr').count() - 1;
  const modes = (await page.evaluate(() => window.tidepool.paramSpecs()))
    .find((s) => s.name === 'render_mode').options;
  assert.equal(runs, 2 * 2 * modes.length);
  assert.ok(await chart.locator('rect.bar').count() >= runs, 'the chart has a bar per run');
  const box = await chart.boundingBox();
  assert.ok(box.width <= 390 && box.height > 100, `chart ${JSON.stringify(box)} on a 390 px screen`);
  await page.screenshot({ path: path.join(ensureArtifacts(), 'browser-benchmark-phone.png'), fullPage: true });

  const [download] = await Promise.all([page.waitForEvent('download'), page.locator('#tp-bench-csv').click()]);
  assert.equal(download.suggestedFilename(), 'tidepool-benchmark.csv');
  const csv = fs.readFileSync(await download.path(), 'utf8').trim().split('\n');
  assert.match(csv[0], /^adapter,mode,solver,/);
  assert.equal(csv.length, runs + 1);

  // Share result copies the text; where the clipboard is refused it shows it in a box.
  await context.grantPermissions(['clipboard-read', 'clipboard-write']);
  await page.locator('#tp-bench-share').click();
  await page.locator('#tp-toast').filter({ hasText: 'copied' }).waitFor();
  const copied = await page.evaluate(() => navigator.clipboard.readText());
  assert.match(copied, /^Tidepool benchmark on /);
  await page.evaluate(() => { navigator.clipboard.writeText = () => Promise.reject(new DOMException('denied', 'NotAllowedError')); });
  await page.locator('#tp-bench-share').click();
  const box2 = page.locator('#tp-bench-share-text');
  await box2.waitFor();
  assert.equal(await box2.inputValue(), copied);
  await page.locator('#tp-bench-close').click();
  assert.equal(await page.locator('#tp-bench').isVisible(), false);
  assert.deepEqual(errors, []);
});

test('the panel\'s Benchmark button shows progress, locks the panel and Escape cancels it', TIMEOUT, async (t) => {
  const { page, errors } = await freshPage(t, env, { viewport: { width: 1100, height: 700 } });
  assert.equal(await openApp(page, env.server.url, '?particles=700'), 'running');
  // Adaptive quality would step on SwiftShader around the benchmark, between the reads.
  await page.evaluate(() => window.tidepool.setParam('adaptive_quality', 'off'));
  const before = await page.evaluate(() => window.tidepool.params());
  await page.locator('#tp-bench-start').click();
  assert.equal(await page.locator('#tp-bench').isVisible(), true);
  await page.waitForFunction(() => window.tidepool.benchmarkProgress()?.frame > 0, null, { timeout: 60_000 });
  await page.locator('#tp-bench-status').filter({ hasText: /^Benchmark 1 of \d+: .+ particles, scale .+ — / }).waitFor();
  // The rest of the page is inert while it runs: its controls cannot even take focus.
  const focused = await page.evaluate(() => {
    const el = document.getElementById('tp-p-viscosity');
    el.focus();
    return document.activeElement === el;
  });
  assert.equal(focused, false, 'a panel control took focus during the benchmark');
  await page.keyboard.press('Escape');
  await page.locator('#tp-bench-status').filter({ hasText: 'cancelled' }).waitFor();
  assert.equal(await page.locator('#tp-bench').isVisible(), true, 'the dialog stays to say so');
  assert.equal(await page.evaluate(() => window.tidepool.benchmarkProgress()), null);
  await page.locator('#tp-bench-close').click();
  assert.equal(await page.locator('#tp-bench').isVisible(), false);
  assert.deepEqual(await page.evaluate(() => window.tidepool.params()), before);
  await page.locator('#tp-p-viscosity').fill('2.5');
  assert.equal(await page.evaluate(() => window.tidepool.params().viscosity), 2.5);
  assert.deepEqual(errors, []);
});
