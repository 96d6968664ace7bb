// The GPU's failures and memory in the browser: a lost device is replaced and the same scene
// runs again; three losses in a minute stop the app in words; rebuilds, resizes and
// create/destroy cycles leave the JS heap and the live GPU buffer and texture counts flat.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openApp, waitFrames, readParticles, TIMEOUT, sharedBrowser, freshPage } from './harness.mjs';

const env = sharedBrowser();

// Counts the animation frames requested and not yet run or cancelled.
function countFrames() {
  const pending = new Set();
  const request = window.requestAnimationFrame.bind(window);
  const cancel = window.cancelAnimationFrame.bind(window);
  window.requestAnimationFrame = (f) => {
    const id = request((now) => { pending.delete(id); f(now); });
    pending.add(id);
    return id;
  };
  window.cancelAnimationFrame = (id) => { pending.delete(id); cancel(id); };
  window.pendingFrames = () => pending.size;
}

// The JS heap in bytes after a full garbage collection.
async function heap(page) {
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('HeapProfiler.collectGarbage');
  const { usedSize } = await cdp.send('Runtime.getHeapUsage');
  await cdp.detach();
  return usedSize;
}

const live = (page) => page.evaluate(() => {
  const s = window.tidepool.stats();
  return { buffers: s.gpuBuffers, textures: s.gpuTextures };
});

// Waits for a `tidepool:notice` whose text contains `words`; resolves to when it came (ms).
const noticeAfter = (page, words) => page.evaluate((w) => new Promise((resolve) => {
  addEventListener('tidepool:notice', (e) => { if (e.detail.includes(w)) resolve(performance.now()); });
}), words);

test('a lost GPU device is replaced and the same scene moves again', TIMEOUT, async (t) => {
  const { page, errors } = await freshPage(t, env, { viewport: { width: 800, height: 600 } });
  assert.equal(await openApp(page, env.server.url, '?particles=1500'), 'running');
  await page.evaluate(() => {
    const sim = window.tidepool;
    // Adaptive quality would keep stepping on SwiftShader between the two reads.
    sim.setParam('adaptive_quality', 'off');
    sim.setParam('viscosity', 7);
    sim.setParam('render_mode', 'particles');
    sim.setParam('render_scale', 0.5);
  });
  await page.mouse.move(400, 300);
  await page.mouse.wheel(0, 240);
  await waitFrames(page, 2);
  const before = await page.evaluate(() => ({
    count: window.tidepool.particleCount(),
    params: window.tidepool.params(),
    camera: window.tidepool.camera(),
  }));
  const back = noticeAfter(page, 'running again');
  const lostAt = await page.evaluate(() => { window.tidepool.testLoseDevice(); return performance.now(); });
  const ms = (await back) - lostAt;
  console.log(`recovered from a lost device in ${ms.toFixed(0)} ms`);
  const after = await page.evaluate(() => ({
    count: window.tidepool.particleCount(),
    params: window.tidepool.params(),
    camera: window.tidepool.camera(),
  }));
  assert.equal(after.count, before.count);
  assert.deepEqual(after.params, before.params);
  for (const k of ['distance', 'yaw', 'pitch']) {
    assert.ok(Math.abs(after.camera[k] - before.camera[k]) < 1e-5, `camera ${k}: ${after.camera[k]} vs ${before.camera[k]}`);
  }
  const a = await readParticles(page);
  await waitFrames(page, 3);
  const b = await readParticles(page);
  let moved = 0;
  for (let i = 0; i < a.positions.length; i++) moved = Math.max(moved, Math.abs(a.positions[i] - b.positions[i]));
  assert.ok(moved > 1e-4, `particles moved at most ${moved} m after recovery`);
  assert.equal(await page.locator('#tp-fatal').isHidden(), true);
  assert.deepEqual(errors, []);
});

test('three lost devices within a minute stop the app and say so', TIMEOUT, async (t) => {
  // The app reports its stop as an error, on purpose.
  const stopped = { allow: [/lost 3 times within a minute/] };
  const { page } = await freshPage(t, env, { viewport: { width: 640, height: 480 } }, stopped);
  assert.equal(await openApp(page, env.server.url, '?particles=1000'), 'running');
  for (let i = 0; i < 2; i++) {
    const back = noticeAfter(page, 'running again');
    await page.evaluate(() => window.tidepool.testLoseDevice());
    await back;
  }
  await page.evaluate(() => window.tidepool.testLoseDevice());
  await page.locator('#tp-fatal').waitFor({ state: 'visible', timeout: 60_000 });
  assert.match(await page.locator('#tp-fatal').textContent(), /lost 3 times within a minute/);
});

test('200 rebuilds and 200 resizes leave the JS heap and the live GPU buffers flat', TIMEOUT, async (t) => {
  const { page, errors } = await freshPage(t, env, { viewport: { width: 800, height: 600 } });
  assert.equal(await openApp(page, env.server.url, '?particles=1000&embed'), 'running');
  // Paused, a frame only draws; and a small canvas draws fast on SwiftShader. The render
  // targets are re-made at every size all the same.
  await page.evaluate(() => window.tidepool.pause());
  const cycle = (n) => page.evaluate(async (rounds) => {
    const sim = window.tidepool;
    const canvas = document.getElementById('tp-canvas');
    const frame = () => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
    for (let i = 0; i < rounds; i++) {
      // Alternating counts re-make the simulation's buffers rather than reuse them.
      sim.setParam('particles', i % 2 ? 1000 : 2500);
    }
    sim.setParam('particles', 1000);
    canvas.style.height = '90px';
    for (let i = 0; i < rounds; i++) {
      canvas.style.width = `${120 + (i % 9) * 20}px`;
      await frame();
    }
    canvas.style.width = '';
    canvas.style.height = '';
    await frame();
  }, n);
  await cycle(5);
  const gpu0 = await live(page);
  const heap0 = await heap(page);
  await cycle(200);
  const gpu1 = await live(page);
  const heap1 = await heap(page);
  console.log(`after 200 rebuilds and 200 resizes: heap ${heap0} → ${heap1} B, GPU ${JSON.stringify(gpu0)} → ${JSON.stringify(gpu1)}`);
  assert.deepEqual(gpu1, gpu0);
  assert.ok(heap1 <= heap0 * 1.1, `the heap grew from ${heap0} to ${heap1} B, more than 10%`);
  assert.deepEqual(errors, []);
});

// Each create compiles every pipeline afresh on SwiftShader (5–15 s): twice the others' limit.
test('creating and destroying 20 simulations in one page leaves nothing behind', { timeout: 2 * TIMEOUT.timeout }, async (t) => {
  const { page, errors } = await freshPage(t, env, { viewport: { width: 800, height: 600 } });
  await page.addInitScript(countFrames);
  assert.equal(await openApp(page, env.server.url, '?particles=1000&embed'), 'running');
  // The page's own water paused on a small canvas, its frames leave the CPU to the 20.
  await page.evaluate(() => {
    window.tidepool.pause();
    document.getElementById('tp-canvas').style.cssText = 'width:160px;height:90px';
  });
  const cycle = (n) => page.evaluate(async (rounds) => {
    const { Tidepool } = window.wasmBindings;
    const refusals = [];
    for (let i = 0; i < rounds; i++) {
      const canvas = document.createElement('canvas');
      canvas.style.cssText = 'width:200px;height:150px';
      document.body.append(canvas);
      const sim = await Tidepool.create(canvas, { particles: 1000 });
      while (sim.stats().simTime === 0) await new Promise((r) => requestAnimationFrame(r));
      sim.destroy();
      for (const call of [() => sim.stats(), () => sim.setParam('viscosity', 1), () => sim.destroy()]) {
        try { call(); refusals.push('no error'); } catch (e) { refusals.push(e instanceof Error ? e.message : String(e)); }
      }
      canvas.remove();
    }
    await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
    return refusals;
  }, n);
  await cycle(1);
  const gpu0 = await live(page);
  const heap0 = await heap(page);
  const frames0 = await page.evaluate(() => window.pendingFrames());
  const refusals = await cycle(20);
  assert.ok(refusals.every((m) => m === 'this Tidepool was destroyed'), refusals.find((m) => m !== 'this Tidepool was destroyed'));
  const gpu1 = await live(page);
  const heap1 = await heap(page);
  console.log(`after 20 create/destroy cycles: heap ${heap0} → ${heap1} B, GPU ${JSON.stringify(gpu0)} → ${JSON.stringify(gpu1)}`);
  assert.deepEqual(gpu1, gpu0);
  assert.equal(await page.evaluate(() => window.pendingFrames()), frames0);
  assert.ok(heap1 <= heap0 * 1.1, `the heap grew from ${heap0} to ${heap1} B, more than 10%`);
  assert.deepEqual(errors, []);
});
