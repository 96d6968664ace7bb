// Tilt gravity on an emulated phone, and adaptive quality on SwiftShader (which runs a few
// frames per second, so the controller has to lower everything it may).

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, waitFrames, readParticles, PHONE, TIMEOUT, sharedBrowser, freshPage } from './harness.mjs';

const env = sharedBrowser();

// The mean of the particles' positions on the canvas, CSS px.
async function meanOnScreen(page) {
  const { positions } = await readParticles(page);
  return page.evaluate((p) => {
    let x = 0;
    let n = 0;
    for (let i = 0; i < p.length; i += 3) {
      const at = window.tidepool.project(p[i], p[i + 1], p[i + 2]);
      if (!at) continue;
      x += at[0];
      n++;
    }
    return x / n;
  }, positions);
}

// An orientation reading as the sensor sends it; a value the event's constructor refuses
// (NaN) is set on a plain event, as a broken sensor or a page script could send it.
const orient = (page, beta, gamma) => page.evaluate(([b, g]) => {
  let e;
  try {
    e = new DeviceOrientationEvent('deviceorientation', { alpha: 0, beta: b, gamma: g });
  } catch {
    e = new Event('deviceorientation');
    Object.defineProperty(e, 'beta', { value: b });
    Object.defineProperty(e, 'gamma', { value: g });
  }
  window.dispatchEvent(e);
}, [beta, gamma]);

test('on a phone tilt gravity is on, and tilting pours the water toward the lowered side', TIMEOUT, async (t) => {
  const { page, errors } = await freshPage(t, env, PHONE);
  assert.equal(await openApp(page, env.server.url, '?scene=pool&particles=800'), 'running');
  await page.evaluate(() => {
    // Fewer pixels, so SwiftShader runs the water faster; not what is tested here.
    window.tidepool.setParam('render_scale', 0.25);
    window.tidepool.setParam('adaptive_quality', 'off');
  });
  // A touch device whose browser asks no permission starts with tilt on, waiting for the
  // sensor, and the scene's gravity meanwhile.
  // (Chromium has DeviceOrientationEvent.requestPermission and grants it without a tap.)
  await page.waitForFunction(() => window.tidepool.params().tilt_gravity === 'on', null, { timeout: 30_000 });
  assert.equal(await page.evaluate(() => window.tidepool.stats().tilt), 'waiting');
  // The button shows only while a tap is needed; the page hides it once the silent ask is
  // granted.
  await page.locator('#tp-tilt').waitFor({ state: 'hidden', timeout: 30_000 });
  assert.deepEqual(await page.evaluate(() => window.tidepool.params().gravity), [0, -9.81, 0].map(Math.fround));

  // Held level with the view (64° up: the camera looks 0.45 rad down), left edge down.
  const level = 90 - (0.45 * 180) / Math.PI;
  const start = await meanOnScreen(page);
  await orient(page, level, -45);
  await page.waitForFunction(() => window.tidepool.stats().tilt === 'on', null, { timeout: 30_000 });
  await waitFrames(page, 40);
  const left = await meanOnScreen(page);
  const g = await page.evaluate(() => window.tidepool.params().gravity);
  assert.ok(Math.abs(Math.hypot(...g) - 9.81) < 1e-3, `|g| ${Math.hypot(...g)}`);
  // Nonsense from the sensor is ignored: the gravity stays what it was.
  for (const [b, gm] of [[NaN, 10], [null, 10], [1e9, 0], [10, 500]]) await orient(page, b, gm);
  await waitFrames(page, 2);
  const g2 = await page.evaluate(() => window.tidepool.params().gravity);
  assert.ok(g2.every(Number.isFinite) && Math.abs(Math.hypot(...g2) - 9.81) < 1e-3, `${g2}`);
  // Right edge down: back the other way.
  await orient(page, level, 45);
  await waitFrames(page, 60);
  const right = await meanOnScreen(page);
  console.log(`mean particle x on screen: ${start.toFixed(1)} level, ${left.toFixed(1)} tilted left, ${right.toFixed(1)} tilted right (px)`);
  assert.ok(left < start - 3, `tilted left, the water's mean went from ${start} to ${left} px`);
  assert.ok(right > left + 6, `tilted right, the water's mean went from ${left} to ${right} px`);
  // Off: the scene's gravity again.
  await page.evaluate(() => window.tidepool.setParam('tilt_gravity', 'off'));
  await waitFrames(page, 1);
  assert.deepEqual(await page.evaluate(() => window.tidepool.params().gravity), [0, -9.81, 0].map(Math.fround));
  assert.deepEqual(errors, []);
});

test('on SwiftShader adaptive quality lowers step by step to its floor, keeping what the user set', TIMEOUT, async (t) => {
  const { page, errors } = await freshPage(t, env, { viewport: { width: 800, height: 600 } });
  assert.equal(await openApp(page, env.server.url, '?particles=3000'), 'running');
  const notices = page.evaluate(() => new Promise((resolve) => {
    addEventListener('tidepool:notice', (e) => { if (e.detail.startsWith('Lowered to')) resolve(e.detail); });
  }));
  const first = await page.evaluate(() => {
    const sim = window.tidepool;
    // The user's own smoothing: never touched.
    sim.setParam('filter_iterations', 3);
    // A short window (a setting), so a few-fps adapter gets through the ladder quickly.
    sim.setParam('quality_window', 0.5);
    // 60 fps, not auto: under load SwiftShader's frames can come slowly enough for auto to
    // read a 30 Hz display, and the ladder is what this test is about.
    sim.setParam('target_fps', '60');
    return { params: sim.params(), quality: sim.stats().quality, tilt: sim.stats().tilt, count: sim.particleCount() };
  });
  // A desktop starts with tilt off.
  assert.equal(first.params.tilt_gravity, 'off');
  assert.equal(first.tilt, 'off');
  assert.equal(first.params.adaptive_quality, 'on');
  assert.equal(first.quality.level, 0);
  assert.equal(first.quality.targetFps, 60);
  await page.waitForFunction(() => {
    const q = window.tidepool.stats().quality;
    return q.level === q.floor && q.floor > 0 && q.reason.startsWith('at the floor');
  }, null, { timeout: 240_000, polling: 200 }).catch(() => {});
  const { q, p } = await page.evaluate(() => ({ q: window.tidepool.stats().quality, p: window.tidepool.params() }));
  console.log(`quality level ${q.level} of ${q.floor}: ${q.reason}; render scale ${p.render_scale}, thickness ${p.thickness_resolution}, particles ${p.particles}`);
  assert.equal(q.level, q.floor, `stopped at level ${q.level} of ${q.floor}: ${q.reason}`);
  assert.match(q.reason, /^at the floor: [\d.]+ fps, below the 60 fps target, with everything lowered$/);
  // In order: the render scale first (to half), the thickness target, then the particles
  // the next reset builds; the user's smoothing passes are kept.
  assert.equal(p.render_scale, 0.5);
  assert.equal(p.thickness_resolution, 'quarter');
  assert.equal(p.filter_iterations, 3);
  assert.equal(p.particles, 1500);
  assert.match(await notices, /^Lowered to 2 100 particles to keep 60 fps/);
  // The running scene keeps its particles until the next reset.
  assert.equal(await page.evaluate(() => window.tidepool.particleCount()), first.count);
  await page.evaluate(() => window.tidepool.reset());
  const after = await page.evaluate(() => window.tidepool.particleCount());
  assert.ok(after < first.count * 0.6, `${after} particles after the reset, ${first.count} before`);
  // The panel shows the level.
  await page.waitForFunction(() => /level \d+ of \d+/.test(document.querySelector('#tp-stats').textContent), null, { timeout: 30_000 });
  // Off: everything back as the user and the scene had it.
  await page.evaluate(() => window.tidepool.setParam('adaptive_quality', 'off'));
  const back = await page.evaluate(() => window.tidepool.params());
  assert.equal(back.render_scale, 1);
  assert.equal(back.thickness_resolution, 'half');
  assert.equal(back.filter_iterations, 3);
  assert.equal(back.particles, 3000);
  assert.deepEqual(errors, []);
});
