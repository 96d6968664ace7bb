// Shared by the browser tests: a static server for dist/ under a sub-path, headless
// Chromium from the system (never a downloaded browser), and waits on page conditions.

import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import assert from 'node:assert/strict';
import { before, after } from 'node:test';
import { chromium } from 'playwright-core';

export const ROOT = path.resolve(import.meta.dirname, '../..');
export const DIST = path.join(ROOT, 'dist');
export const ARTIFACTS = path.join(ROOT, 'artifacts');
// Served below a sub-path, as a docs site would host it: relative asset URLs must hold.
export const BASE = '/docs/tidepool/';

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.wasm': 'application/wasm',
  '.json': 'application/json',
  '.webmanifest': 'application/manifest+json',
  '.png': 'image/png',
  '.svg': 'image/svg+xml',
};

// The page's Content-Security-Policy as a server sends it: the policy of index.html's meta
// tag, plus `frame-ancestors *`, which only a header can carry, so any site may embed it.
export function contentSecurityPolicy(dir = DIST) {
  const html = fs.readFileSync(path.join(dir, 'index.html'), 'utf8');
  const meta = html.match(/<meta http-equiv="Content-Security-Policy" content="([^"]+)">/);
  if (!meta) throw new Error(`${dir}/index.html has no Content-Security-Policy meta tag`);
  return `${meta[1]}; frame-ancestors *`;
}

// `isolated` adds COOP `same-origin` and COEP `require-corp`, which make the page cross-origin
// isolated (SharedArrayBuffer, so the sim worker's wasm threads); the default server sends
// neither, as most static hosts do. Paths matching `missing` answer 404, as on a host that
// lacks a file.
export async function serve(dir = DIST, base = BASE, { isolated = false, missing = null } = {}) {
  if (!fs.existsSync(path.join(dir, 'index.html'))) {
    throw new Error(`${dir}/index.html is missing: build the app first (trunk build --release --offline)`);
  }
  const policy = contentSecurityPolicy(dir);
  // Room for a 20 KB link in the URL (Node's default stops request heads at 16 KiB).
  const server = http.createServer({ maxHeaderSize: 64 * 1024 }, (req, res) => {
    const url = new URL(req.url, 'http://localhost');
    if (!url.pathname.startsWith(base) || missing?.test(url.pathname)) {
      res.writeHead(404).end('not found');
      return;
    }
    let rel = decodeURIComponent(url.pathname.slice(base.length)) || 'index.html';
    const file = path.join(dir, path.normalize(rel));
    if (!file.startsWith(dir) || !fs.existsSync(file) || fs.statSync(file).isDirectory()) {
      res.writeHead(404).end('not found');
      return;
    }
    res.writeHead(200, {
      'content-type': TYPES[path.extname(file)] ?? 'application/octet-stream',
      'content-security-policy': policy,
      ...(isolated ? {
        'cross-origin-opener-policy': 'same-origin',
        'cross-origin-embedder-policy': 'require-corp',
      } : {}),
    });
    fs.createReadStream(file).pipe(res);
  });
  await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
  const { port } = server.address();
  return { url: `http://127.0.0.1:${port}${base}`, close: () => new Promise((r) => server.close(r)) };
}

const COMMON_FLAGS = [
  '--no-sandbox',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--no-first-run',
  '--disable-quic',
];
// SwiftShader WebGPU, with a canvas that really presents (for screenshots).
const WEBGPU_FLAGS = [
  '--enable-unsafe-webgpu',
  '--enable-features=Vulkan',
  '--use-vulkan=swiftshader',
  '--use-angle=vulkan',
  '--enable-unsafe-swiftshader',
];

// Without WebGPU, WebGL2 on SwiftShader still works; these flags take it away as well.
const NO_WEBGL_FLAGS = ['--disable-webgl', '--disable-3d-apis'];

// A headless Chromium; playwright gives each launch a fresh, empty user-data dir. Without
// `webgpu` the page takes its CPU path (WebGL2); without `webgl` too it has neither.
export async function launch({ webgpu = true, webgl = true } = {}) {
  return chromium.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    args: [...COMMON_FLAGS, ...(webgpu ? WEBGPU_FLAGS : []), ...(webgl ? [] : NO_WEBGL_FLAGS)],
  });
}

// Per-test limit: SwiftShader is slow.
export const TIMEOUT = { timeout: 300_000 };

// One static server and one WebGPU browser for a test file, closed when it ends. The
// returned object's `server` and `browser` are set once the file's tests start.
export function sharedBrowser() {
  const env = {};
  before(async () => {
    env.server = await serve();
    env.browser = await launch();
  });
  after(async () => {
    await env.browser?.close();
    await env.server?.close();
  });
  return env;
}

export const PHONE = {
  viewport: { width: 390, height: 844 },
  deviceScaleFactor: 3,
  hasTouch: true,
  isMobile: true,
};

// Collects console errors and page errors, so a test can assert there were none.
export function watchErrors(page) {
  const errors = [];
  // Every test fails on a Content-Security-Policy violation, which a page only reports as
  // an event.
  page.addInitScript(() => {
    document.addEventListener('securitypolicyviolation', (e) => {
      console.error(`CSP violation: ${e.violatedDirective} blocked ${e.blockedURI || 'inline code'}`);
    });
  });
  page.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => errors.push(`page: ${e.message}`));
  return errors;
}

// Playwright's 30 s default for an action is too short here: a screenshot waits for two
// alike frames, one frame at the software adapter's particle cap takes seconds, and CI's
// machine may run at half this one's speed.
const ACTION_TIMEOUT_MS = 120_000;

// A browser context whose actions wait up to ACTION_TIMEOUT_MS.
export async function newContext(browser, options = {}) {
  const context = await browser.newContext(options);
  context.setDefaultTimeout(ACTION_TIMEOUT_MS);
  return context;
}

// A fresh context and page on a shared browser, closed when test `t` ends, with the page's
// console and page errors collected. The test fails when it ends if the page logged an
// error that none of `allow` (regular expressions) matches: a test that provokes an error
// names it, and no other gets through unseen.
export async function freshPage(t, env, options = {}, { allow = [] } = {}) {
  const context = await newContext(env.browser, options);
  t.after(() => context.close());
  const page = await context.newPage();
  const errors = watchErrors(page);
  failOnErrors(t, errors, allow);
  return { context, page, errors };
}

// Fails test `t` when it ends if `errors` (from watchErrors) holds one that no pattern of
// `allow` matches.
export function failOnErrors(t, errors, allow = []) {
  t.after(() => {
    const unexpected = errors.filter((e) => !allow.some((re) => re.test(e)));
    assert.deepEqual(unexpected, [], 'the page logged errors');
  });
}

// Opens the app and waits until it runs (or has shown why it cannot). A running app must be
// on `path`: 'webgpu' (the default, for a browser launched with WebGPU) or 'cpu', so a test
// meant for the GPU cannot pass on the CPU fallback.
export async function openApp(page, url, query = '', { path = 'webgpu' } = {}) {
  await page.goto(`${url}${query}`);
  await page.waitForFunction(() => document.documentElement.dataset.state, null, { timeout: 120_000 });
  const state = await page.evaluate(() => document.documentElement.dataset.state);
  if (state === 'running') {
    const on = await page.evaluate(() => window.tidepool.stats().path);
    assert.equal(on, path, `the app runs on the ${on} path, not ${path}`);
  }
  return state;
}

// Waits until the simulation has advanced by `frames` more solver frames.
export async function waitFrames(page, frames = 3) {
  const t0 = await page.evaluate(() => window.tidepool.stats().simTime);
  await page.waitForFunction(
    ([t, n]) => window.tidepool.stats().simTime > t + n * 0.5 / 60,
    [t0, frames],
    { timeout: 120_000, polling: 50 },
  );
}

export async function readParticles(page) {
  return page.evaluate(async () => {
    const p = await window.tidepool.readParticles();
    return { positions: Array.from(p.positions), velocities: Array.from(p.velocities) };
  });
}

export function ensureArtifacts() {
  fs.mkdirSync(ARTIFACTS, { recursive: true });
  return ARTIFACTS;
}
