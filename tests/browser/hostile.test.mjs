// Nine hostile start-up links, each opened in a fresh page: every one must give a running
// app that draws water, holds no more particles than the device's cap, says in a notice
// what it changed, and raises no page error. Six of them once panicked, hung the tab or
// built millions of particles on SwiftShader.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import zlib from 'node:zlib';
import { PNG } from 'pngjs';
import { openApp, waitFrames, TIMEOUT, sharedBrowser, freshPage } from './harness.mjs';

const env = sharedBrowser();

// SwiftShader is a software adapter: 3 000 particles by default, 12 000 at most.
const SOFTWARE_CAP = 12_000;

// A link to `scene` exactly as written, past every check the app's encoder makes (which
// writes only what is within limits): the payload format is raw deflate, then base64url.
function link(scene, version = 3) {
  const packed = zlib.deflateRawSync(Buffer.from(JSON.stringify(scene)));
  return `${version}.${packed.toString('base64url')}`;
}

// A small pool, so the hostile field is what stands out.
const POOL = {
  container: { min: [0, 0, 0], max: [0.6, 0.4, 0.3] },
  fluid: [{ min: [0, 0, 0], max: [0.6, 0.1, 0.3] }],
  spacing: 0.02,
  params: { smoothing_radius: 0.04 },
};
const NOZZLE = { position: [0.3, 0.3, 0.15], direction: [0, -1, 0], rate: 1e6, speed: 50, radius: 5 };
const FINE = { ...POOL, spacing: 0.001, params: { smoothing_radius: 0.002 } };
const whole = link(POOL);

const CASES = [
  ['a truncated link', `?s=${whole.slice(0, Math.floor(whole.length / 2))}`, true],
  ['an unknown version', `?s=${link(POOL, 99)}`, true],
  ['a 20 KB link', `?s=${link({ ...POOL, junk: Array.from({ length: 4000 }, (_, i) => `k${i}-${Math.sin(i)}`) }).slice(0, 20_000).padEnd(20_000, 'A')}`, true],
  ['max_speed 0', `?s=${link({ ...POOL, params: { ...POOL.params, max_speed: 0 } })}`, true],
  ['interaction_radius 0.005', `?s=${link({ ...POOL, params: { ...POOL.params, interaction_radius: 0.005 } })}`, false],
  ['a 5 m nozzle at 1 mm spacing', `?s=${link({ ...FINE, emitters: [NOZZLE] })}`, true],
  ['eight 5 m nozzles at 1 mm spacing', `?s=${link({ ...FINE, emitters: Array(8).fill(NOZZLE) })}`, true],
  ['?particles=1e9', '?particles=1e9', true],
  ['?particles=1e9&embed', '?particles=1e9&embed', true],
];

for (const [name, query, changed] of CASES) {
  test(`hostile start-up: ${name}`, TIMEOUT, async (t) => {
    const { page, errors } = await freshPage(t, env, { viewport: { width: 800, height: 500 } });
    assert.equal(await openApp(page, env.server.url, query), 'running', name);
    await waitFrames(page, 2);
    const { particles, notices, cap } = await page.evaluate(() => ({
      particles: window.tidepool.particleCount(),
      notices: window.tidepool.notices(),
      cap: window.tidepool.paramSpecs().find((s) => s.name === 'particles').max,
    }));
    assert.ok(cap <= SOFTWARE_CAP, `the panel offers up to ${cap} particles`);
    assert.ok(particles > 0 && particles <= cap, `${particles} particles, cap ${cap}`);
    if (changed) assert.ok(notices.length > 0, `${name}: no notice`);
    assert.ok(notices.length <= 8 && notices.join(' ').length < 4000, notices.join(' | '));
    // Paused, a frame at the cap only draws. A page screenshot of the canvas's box: an
    // element screenshot first waits for two alike animation frames, which at the cap on
    // SwiftShader can outlast the action's timeout.
    await page.evaluate(() => window.tidepool.pause());
    const box = await page.locator('#tp-canvas').boundingBox();
    const png = PNG.sync.read(await page.screenshot({ clip: box }));
    let blue = 0;
    for (let i = 0; i < png.data.length; i += 4) blue += png.data[i + 2] > png.data[i] + 30 ? 1 : 0;
    assert.ok(blue > png.data.length / 4 / 200, `${name}: only ${blue} water-blue pixels`);
    console.log(`${name}: ${particles} particles (cap ${cap}); ${notices.length} notices: ${notices.join(' | ').slice(0, 300)}`);
    assert.deepEqual(errors, []);
  });
}
