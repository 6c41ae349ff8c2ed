// Pantin's service worker: after the first visit the site keeps working offline. The build
// (web/vite.config.ts, plugin pantin-offline) writes dist/sw.js as two constants, VERSION (a
// hash of every file of the build) and ASSETS (their URLs, relative to this file), followed by
// this file. Install caches every asset of the build under the version's name; activate deletes
// the caches of other builds. Pages (navigations) go to the network first, so a new build is
// seen at once, and fall back to the cache offline; the other files (hashed names, or data that
// changes only with a build) come from the cache first.
/* global VERSION, ASSETS */
const CACHE = `pantin-${VERSION}`;

self.addEventListener('install', (event) => {
  event.waitUntil(
    caches
      .open(CACHE)
      .then((c) => c.addAll(ASSETS))
      .then(() => self.skipWaiting()),
  );
});

self.addEventListener('activate', (event) => {
  event.waitUntil(
    caches
      .keys()
      .then((keys) =>
        Promise.all(keys.filter((k) => k.startsWith('pantin-') && k !== CACHE).map((k) => caches.delete(k))),
      )
      .then(() => self.clients.claim()),
  );
});

self.addEventListener('fetch', (event) => {
  const req = event.request;
  if (req.method !== 'GET' || new URL(req.url).origin !== self.location.origin) return;
  if (req.mode === 'navigate') {
    // the page itself: the network's when there is one, else the cached index
    event.respondWith(
      fetch(req).catch(() => caches.match(req, { ignoreSearch: true }).then((r) => r ?? caches.match('./index.html'))),
    );
    return;
  }
  event.respondWith(caches.match(req).then((r) => r ?? fetch(req)));
});

// the page asks which build this worker caches (pantin.offline(): tests and the index)
self.addEventListener('message', (event) => {
  if (event.data === 'pantin-version')
    event.source?.postMessage({ version: VERSION, cache: CACHE, assets: ASSETS.length });
});
