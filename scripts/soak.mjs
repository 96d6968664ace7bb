// A soak of the web app in headless Chromium (SwiftShader WebGPU): random touches on the
// canvas, parameter changes (in range and past it), preset switches and share round trips,
// for as long as asked. Build dist/ first (trunk build --release --offline), then:
//   node scripts/soak.mjs [--minutes 30] [--particles N] [--seed 1]
// Prints one Markdown row per minute: actions, fps, particle count, non-finite values read
// back, particles the solver recovered from a non-finite state (since the running scene
// started), JS heap, errors; then a summary. Exits non-zero on any page or console error,
// a value past its range accepted or one within it refused, or a non-finite position or
// velocity read back. Nothing here belongs in CI: it runs for minutes.

import { serve, launch, openApp, watchErrors } from '../tests/browser/harness.mjs';

const arg = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? Number(process.argv[i + 1]) : fallback;
};
const minutes = arg('minutes', 30);
const particles = arg('particles', undefined);
let seed = arg('seed', 1) >>> 0 || 1;
// xorshift32: the same seed drives the same actions.
const random = () => {
  seed ^= seed << 13; seed >>>= 0;
  seed ^= seed >>> 17;
  seed ^= seed << 5; seed >>>= 0;
  return seed / 2 ** 32;
};
const pick = (list) => list[Math.floor(random() * list.length)];

const server = await serve();
const browser = await launch();
const context = await browser.newContext({ viewport: { width: 900, height: 640 }, deviceScaleFactor: 1 });
const page = await context.newPage();
page.setDefaultTimeout(180_000);
const errors = watchErrors(page);
const query = particles ? `?particles=${particles}` : '';
if (await openApp(page, server.url, query) !== 'running') throw new Error('the app did not start');
const specs = await page.evaluate(() => window.tidepool.paramSpecs());
// The particle count and the tank stay as they are, so the count stays constant; the scene
// changes through preset switches.
const tunable = specs.filter((s) => !['particles', 'scene', 'container_x', 'container_y', 'container_z'].includes(s.name));
const presets = specs.find((s) => s.name === 'scene').options;
const canvas = await page.locator('#tp-canvas').boundingBox();

const actions = {
  async touch() {
    const x = canvas.x + canvas.width * (0.2 + 0.6 * random());
    const y = canvas.y + canvas.height * (0.3 + 0.6 * random());
    await page.mouse.move(x, y);
    await page.mouse.down({ button: random() < 0.3 ? 'right' : 'left' });
    for (let i = 1; i <= 5; i++) await page.mouse.move(x + i * 20 * (random() - 0.5), y + i * 12 * (random() - 0.5));
    await page.mouse.up({ button: 'left' }).catch(() => {});
    await page.mouse.up({ button: 'right' }).catch(() => {});
  },
  async param() {
    const s = pick(tunable);
    let value;
    let past = false;
    if (s.kind === 'number') {
      // One change in ten goes past the range, which must be refused in words.
      past = random() < 0.1;
      value = past ? s.max * 10 + 1 : s.sliderMin + (s.sliderMax - s.sliderMin) * random();
      if (s.integer) value = Math.round(value);
    } else if (s.kind === 'choice') {
      const off = new Set(s.unavailable.map((u) => u.option));
      value = pick(s.options.filter((o) => !off.has(o)));
    } else {
      value = `#${Math.floor(random() * 0xffffff).toString(16).padStart(6, '0')}`;
    }
    const refusal = await page.evaluate(([n, v]) => {
      try { window.tidepool.setParam(n, v); return null; } catch (e) {
        return e instanceof Error && e.message ? e.message : `threw without words: ${e}`;
      }
    }, [s.name, value]);
    if (past && refusal === null) errors.push(`soak: setParam('${s.name}', ${value}) past its range ${s.min}..${s.max} was accepted`);
    if (!past && refusal !== null && !/benchmark|builder/.test(refusal)) {
      errors.push(`soak: setParam('${s.name}', ${JSON.stringify(value)}) within its range was refused: ${refusal}`);
    }
    if (refusal?.startsWith('threw without words')) errors.push(`soak: setParam('${s.name}') ${refusal}`);
  },
  async preset() {
    await page.evaluate((p) => window.tidepool.setParam('scene', p), pick(presets));
  },
  async share() {
    const same = await page.evaluate(async () => {
      const before = await window.tidepool.shareString();
      await window.tidepool.loadShare(before);
      return (await window.tidepool.shareString()) === before;
    });
    if (!same) errors.push('soak: a share round trip changed the scene');
  },
};
const weights = [['touch', 4], ['param', 4], ['preset', 1], ['share', 1]];
const choose = () => {
  let r = random() * weights.reduce((a, [, w]) => a + w, 0);
  for (const [name, w] of weights) if ((r -= w) < 0) return name;
  return 'touch';
};

// The heap is measured after a full collection, through the DevTools protocol, so that
// garbage not yet collected does not read as growth.
const cdp = await context.newCDPSession(page);
const sample = async () => {
  const s = await page.evaluate(async () => {
    const stats = window.tidepool.stats();
    const p = await window.tidepool.readParticles();
    let bad = 0;
    for (const a of [p.positions, p.velocities]) for (const x of a) if (!Number.isFinite(x)) bad++;
    return { fps: stats.fps, particles: stats.particles, bad, recovered: p.recovered };
  });
  await cdp.send('HeapProfiler.collectGarbage');
  const { usedSize } = await cdp.send('Runtime.getHeapUsage');
  return { ...s, heap: usedSize };
};

console.log(`soak: ${minutes} min on ${await page.evaluate(() => window.tidepool.stats().adapter)}, seed ${arg('seed', 1)}`);
console.log('| minute | actions | fps | particles | non-finite | recovered | JS heap MB | errors |');
console.log('|---:|---:|---:|---:|---:|---:|---:|---:|');
const rows = [];
const start = Date.now();
let seen = 0;
for (let minute = 1; minute <= minutes; minute++) {
  let count = 0;
  while (Date.now() - start < minute * 60_000) {
    await actions[choose()]();
    count++;
    await page.waitForTimeout(200 + 800 * random());
  }
  const s = await sample();
  const newErrors = errors.length - seen;
  seen = errors.length;
  if (s.bad) errors.push(`soak: ${s.bad} non-finite positions or velocities read back in minute ${minute}`);
  rows.push({ ...s, count, errors: newErrors });
  console.log(`| ${minute} | ${count} | ${s.fps.toFixed(1)} | ${s.particles} | ${s.bad} | ${s.recovered} | ${(s.heap / 2 ** 20).toFixed(1)} | ${newErrors} |`);
}
const heaps = rows.slice(1).map((r) => r.heap);
const first = rows[Math.min(1, rows.length - 1)].heap;
const drift = heaps.length ? Math.max(...heaps.map((h) => Math.abs(h - first) / first)) : 0;
console.log(`\nsummary: ${rows.reduce((a, r) => a + r.count, 0)} actions, ${errors.length} errors, ` +
  `${rows.reduce((a, r) => a + r.bad, 0)} non-finite values sampled, particles ${Math.min(...rows.map((r) => r.particles))}–${Math.max(...rows.map((r) => r.particles))}, ` +
  `heap within ±${(drift * 100).toFixed(1)}% of minute 2's`);
for (const e of errors) console.log(`error: ${e}`);
await browser.close();
await server.close();
process.exit(errors.length ? 1 : 0);
