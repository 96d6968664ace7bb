// The installable, offline app: its manifest, and the service worker the build writes
// (scripts/precache.mjs) caching every file trunk emitted, replacing an older build's cache,
// and an embed that runs the same where the worker is missing or broken.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import http from 'node:http';
import os from 'node:os';
import path from 'node:path';
import { PNG } from 'pngjs';
import { DIST, ROOT, serve, openApp, waitFrames, TIMEOUT, sharedBrowser, freshPage } from './harness.mjs';

const env = sharedBrowser();

// Every file of a build but the worker itself: what its cache must hold.
function builtFiles(dir) {
  return fs.readdirSync(dir, { recursive: true })
    .filter((f) => fs.statSync(path.join(dir, f)).isFile() && f !== 'sw.js')
    .sort();
}

// dist/ copied to a fresh directory, served on its own origin, for tests that change it.
async function servedCopy(t) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'tidepool-dist-'));
  fs.cpSync(DIST, dir, { recursive: true });
  const server = await serve(dir);
  t.after(async () => {
    await server.close();
    fs.rmSync(dir, { recursive: true, force: true });
  });
  return { dir, url: server.url };
}

const untilControlled = (page) => page.waitForFunction(
  () => navigator.serviceWorker.controller !== null && document.documentElement.dataset.offline === 'ready',
  null,
  { timeout: 120_000 },
);

// The cache names of this origin and the URLs each holds, relative to `base`.
const cached = (page, base) => page.evaluate(async (b) => {
  const out = {};
  for (const key of await caches.keys()) {
    const requests = await (await caches.open(key)).keys();
    out[key] = requests.map((r) => r.url.slice(b.length)).sort();
  }
  return out;
}, base);

// The linked manifest as fetched by the page, and each of its icons' type and pixel size.
const manifest = (page) => page.evaluate(async () => {
  const link = document.querySelector('link[rel="manifest"]');
  const response = await fetch(link.href);
  const text = await response.text();
  const icons = [];
  for (const icon of JSON.parse(text).icons) {
    const r = await fetch(new URL(icon.src, link.href));
    const type = r.headers.get('content-type');
    // An SVG icon scales to any size; a bitmap must have the size it declares.
    const image = type === 'image/png' ? await createImageBitmap(await r.blob()) : null;
    icons.push({ src: icon.src, status: r.status, type, size: image ? `${image.width}x${image.height}` : 'any' });
  }
  return { href: link.href, type: response.headers.get('content-type'), text, icons };
});

function checkManifest(m, appUrl) {
  assert.equal(m.type, 'application/manifest+json');
  const json = JSON.parse(m.text);
  assert.equal(json.display, 'standalone');
  assert.ok(json.name && json.short_name && json.theme_color && json.background_color);
  // Relative, so the app installs from whatever sub-path it is served under.
  assert.equal(new URL(json.start_url, m.href).href, appUrl);
  assert.equal(new URL(json.scope, m.href).href, appUrl);
  for (const [icon, declared] of m.icons.map((i, k) => [i, json.icons[k]])) {
    assert.equal(icon.status, 200, icon.src);
    assert.equal(icon.type.split(';')[0], declared.type);
    assert.equal(icon.size, declared.sizes, icon.src);
  }
  assert.ok(json.icons.some((i) => i.type === 'image/png' && i.sizes === '512x512'), 'no 512 px home-screen icon');
}

test('the worker caches the whole build and the app reopens and runs with no network', TIMEOUT, async (t) => {
  const offline = { allow: [/ERR_INTERNET_DISCONNECTED/] };
  const { context, page, errors } = await freshPage(t, env, { viewport: { width: 640, height: 480 } }, offline);
  assert.equal(await openApp(page, env.server.url, '?particles=800'), 'running');
  await untilControlled(page);
  checkManifest(await manifest(page), env.server.url);
  const caches = await cached(page, env.server.url);
  const keys = Object.keys(caches);
  assert.equal(keys.length, 1, `caches: ${keys}`);
  assert.ok(keys[0].startsWith(`tidepool ${env.server.url} `), keys[0]);
  assert.deepEqual(caches[keys[0]], builtFiles(DIST));

  await context.setOffline(true);
  await page.reload();
  await page.waitForFunction(() => document.documentElement.dataset.state, null, { timeout: 120_000 });
  assert.equal(await page.evaluate(() => document.documentElement.dataset.state), 'running');
  assert.equal(await page.evaluate(() => navigator.onLine), false);
  // Really offline: what the build does not hold cannot be fetched.
  assert.equal(await page.evaluate(() => fetch('not-in-the-build.txt').then(() => 'fetched', () => 'failed')), 'failed');
  const before = await page.evaluate(() => window.tidepool.stats());
  await waitFrames(page, 3);
  const after = await page.evaluate(() => window.tidepool.stats());
  assert.ok(after.frames > before.frames && after.simTime > before.simTime, `${before.frames} → ${after.frames} frames`);
  const png = PNG.sync.read(await page.locator('#tp-canvas').screenshot());
  const colours = new Set();
  for (let i = 0; i < png.data.length; i += 4) colours.add((png.data[i] >> 3) << 10 | (png.data[i + 1] >> 3) << 5 | (png.data[i + 2] >> 3));
  assert.ok(colours.size > 50, `the offline canvas shows only ${colours.size} colours`);
  checkManifest(await manifest(page), env.server.url);
  console.log(`offline: ${after.frames} frames, sim time ${after.simTime.toFixed(2)} s, ${caches[keys[0]].length} files cached`);
  // The one failed load is the fetch above that proved the network gone.
  assert.deepEqual(errors, ['console: Failed to load resource: net::ERR_INTERNET_DISCONNECTED']);
});

test('a new build is a new worker whose cache replaces the old one', TIMEOUT, async (t) => {
  const { dir, url } = await servedCopy(t);
  const { page, errors } = await freshPage(t, env, { viewport: { width: 480, height: 360 } });
  assert.equal(await openApp(page, url, '?embed&particles=600'), 'running');
  await untilControlled(page);
  const [old] = Object.keys(await cached(page, url));
  // A changed file, and the worker written again as the build's hook writes it.
  fs.appendFileSync(path.join(dir, 'manifest.webmanifest'), '\n');
  execFileSync('node', [path.join(ROOT, 'scripts/precache.mjs'), dir]);
  // Paused, the water leaves SwiftShader's share of the CPU to the worker's install.
  await page.evaluate(() => window.tidepool.pause());
  await page.evaluate(() => navigator.serviceWorker.getRegistration().then((r) => r.update()));
  // Until the new worker has filled its cache and deleted the old one.
  const deadline = Date.now() + 120_000;
  let caches = await cached(page, url);
  while (!(caches[old] === undefined && Object.values(caches).some((files) => files.length > 0))) {
    assert.ok(Date.now() < deadline, `caches after two minutes: ${JSON.stringify(caches)}`);
    await page.waitForTimeout(200);
    caches = await cached(page, url);
  }
  const [current, ...rest] = Object.entries(caches);
  assert.deepEqual(rest, []);
  assert.deepEqual(current[1], builtFiles(dir));
  const size = await page.evaluate(async (k) => (await (await (await caches.open(k)).match('manifest.webmanifest')).text()).length, current[0]);
  assert.equal(size, fs.statSync(path.join(dir, 'manifest.webmanifest')).size);
  assert.deepEqual(errors, []);
});

test('an embed on a docs page runs the same when the worker is missing or broken', TIMEOUT, async (t) => {
  for (const fault of ['missing', 'broken']) {
    const { dir, url } = await servedCopy(t);
    if (fault === 'missing') fs.rmSync(path.join(dir, 'sw.js'));
    else fs.writeFileSync(path.join(dir, 'sw.js'), "throw new Error('a broken worker');\n");
    const host = http.createServer((req, res) => {
      res.writeHead(200, { 'content-type': 'text/html; charset=utf-8' });
      res.end(`<!doctype html><title>docs</title><h1>Docs page</h1>
        <iframe id="sim" src="${url}?embed&particles=600" width="480" height="320" style="border:0"></iframe>`);
    });
    await new Promise((r) => host.listen(0, '127.0.0.1', r));
    t.after(() => new Promise((r) => host.close(r)));
    const refused = { allow: [/A bad HTTP response code \(404\) was received when fetching the script/] };
    const { page, errors } = await freshPage(t, env, { viewport: { width: 640, height: 480 } }, refused);
    await page.goto(`http://127.0.0.1:${host.address().port}/`);
    const frame = await (await page.locator('#sim').elementHandle()).contentFrame();
    await frame.waitForFunction(() => document.documentElement.dataset.offline, null, { timeout: 120_000 });
    await frame.waitForFunction(() => document.documentElement.dataset.state === 'running', null, { timeout: 120_000 });
    assert.equal(await frame.evaluate(() => document.documentElement.dataset.offline), 'unavailable', fault);
    await frame.waitForFunction(() => window.tidepool.stats().simTime > 0.01, null, { timeout: 120_000 });
    // Chromium's own report of the refused worker is the only message.
    assert.deepEqual(errors, fault === 'missing' ? ['console: A bad HTTP response code (404) was received when fetching the script.'] : [], fault);
  }
});
