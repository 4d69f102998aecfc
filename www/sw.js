// The offline copy: a service worker that keeps every file of the page in a cache, so that
// the calculator opens and runs without a network once it has been loaded. Network first:
// whenever the server answers, its file is used, so a new build is never hidden behind an old
// copy; the copy is served only when the network fails.
// One copy per build: pkg/build.js (written by pkg-scripts/build.sh) names the build by a
// hash of its files. A new build changes that import, so the browser installs this worker
// anew, which fetches every file of the new build into a cache of its own in one step
// (addAll: all or nothing) and then drops the old one. The copy is never patched file by
// file, so offline the page always gets the JS, the wasm and the study of one build.
try {
  importScripts('pkg/build.js');
} catch {
  // Served without a build (no www/pkg): no stamp; the page cannot run anyway.
}
const CACHE = `railvib-${self.RAILVIB_BUILD ?? 'unbuilt'}`;
// Every file the page loads. tests/e2e/offline.test.mjs checks that this list covers www/.
const FILES = [
  './',
  'index.html',
  'style.css',
  'main.js',
  'worker.js',
  'protocol.js',
  'form.js',
  'ui.js',
  'results.js',
  'card.js',
  'runs.js',
  'interact.js',
  'spectrum.js',
  'charts.js',
  'share.js',
  'sweep.js',
  'map.js',
  'pool.js',
  'validation.js',
  'validation/study.json',
  'pkg/railvib.js',
  'pkg/railvib_bg.wasm',
];

self.addEventListener('install', (event) => {
  // `reload`: from the server, not from the HTTP cache, which may still hold the old build.
  const requests = FILES.map((f) => new Request(f, { cache: 'reload' }));
  event.waitUntil(caches.open(CACHE).then((c) => c.addAll(requests)).then(() => self.skipWaiting()));
});

self.addEventListener('activate', (event) => {
  event.waitUntil((async () => {
    for (const key of await caches.keys()) {
      if (key.startsWith('railvib-') && key !== CACHE) await caches.delete(key);
    }
    await self.clients.claim();
  })());
});

self.addEventListener('fetch', (event) => {
  const { request } = event;
  if (request.method !== 'GET' || new URL(request.url).origin !== self.location.origin) return;
  event.respondWith((async () => {
    try {
      return await fetch(request);
    } catch (err) {
      const copy = await caches.open(CACHE).then((c) => c.match(request, { ignoreSearch: true }));
      if (copy) return copy;
      throw err;
    }
  })());
});
