// The app's offline copy. The build (scripts/precache.mjs, from trunk's post_build hook)
// writes this file into dist/ with BUILD filled in: every file trunk emitted, the content hash of
// each and a version made from them all, so any change to the build is a new worker whose
// cache replaces the old one. The worker's scope is the app's own directory: pages of a docs
// site around an embed are never touched.

const BUILD = null; // written by scripts/precache.mjs

const SCOPE = self.registration.scope;
// Several builds can share an origin at different paths; each keeps to its own caches.
const PREFIX = `tidepool ${SCOPE} `;
const CACHE = PREFIX + BUILD.version;
const at = (name) => new URL(name, SCOPE).href;
const INDEX = at('index.html');
// Files named by their content hash never change; the others (index.html, loader.js, the
// manifest and icons) are asked of the network first, so an online page is always current.
const IMMUTABLE = new Set(BUILD.files.filter((f) => f.immutable).map((f) => at(f.name)));
const KNOWN = new Set(BUILD.files.map((f) => at(f.name)));

self.addEventListener('install', (event) => {
  event.waitUntil((async () => {
    const cache = await caches.open(CACHE);
    // Revalidated with the server, and checked against the build's hashes: a stale or
    // half-deployed file fails the install instead of being kept, and the page goes on
    // with the worker it had, or online.
    try {
      await cache.addAll(BUILD.files.map((f) => new Request(at(f.name), { cache: 'no-cache', integrity: f.integrity ?? '' })));
    } catch (e) {
      await caches.delete(CACHE);
      throw e;
    }
    await self.skipWaiting();
  })());
});

self.addEventListener('activate', (event) => {
  event.waitUntil((async () => {
    for (const key of await caches.keys()) {
      if (key.startsWith(PREFIX) && key !== CACHE) await caches.delete(key);
    }
    await self.clients.claim();
  })());
});

async function fromCache(key) {
  return (await caches.open(CACHE)).match(key);
}

async function networkFirst(request, key) {
  try {
    return await fetch(request);
  } catch (e) {
    const cached = await fromCache(key);
    if (cached) return cached;
    throw e;
  }
}

async function cacheFirst(request, key) {
  return (await fromCache(key)) ?? fetch(request);
}

self.addEventListener('fetch', (event) => {
  const request = event.request;
  if (request.method !== 'GET') return;
  const url = new URL(request.url);
  url.search = '';
  url.hash = '';
  const key = url.href;
  if (request.mode === 'navigate') {
    // The app page with any query (?embed, ?s=…); other pages under the scope are not ours.
    if (key === SCOPE || key === INDEX) event.respondWith(networkFirst(request, INDEX));
  } else if (IMMUTABLE.has(key)) {
    event.respondWith(cacheFirst(request, key));
  } else if (KNOWN.has(key)) {
    event.respondWith(networkFirst(request, key));
  }
});
