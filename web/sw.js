// The service worker: the app runs with no network after the first visit. scripts/build-web.sh
// prepends `BUILD` (this build's version, a hash of the app shell's files, and their paths) and
// writes the result to the site's root as sw.js, so its scope is the whole app and every new build
// is a new worker. It precaches the shell into a cache named after the version, answers the
// shell's requests from that cache (the page and its modules then start from memory, online or
// not), and on activation deletes the caches of older builds. Anything else goes to the network.
/* global BUILD */
const CACHE = `monster-mash-${BUILD.version}`;
const scope = new URL(self.registration.scope);
const shell = new Set(BUILD.files.map((f) => new URL(f, scope).pathname));
shell.add(scope.pathname); // the page under its directory's URL

self.addEventListener('install', (event) => {
  event.waitUntil((async () => {
    const cache = await caches.open(CACHE);
    // `reload`: past the HTTP cache, so a new build never precaches an old file.
    await cache.addAll(BUILD.files.map((f) => new Request(new URL(f, scope), { cache: 'reload' })));
    // The page shows a message when the new version takes over (web/main.js); it reloads on
    // the user's word. Taking over at once keeps one version per tab's next load.
    await self.skipWaiting();
  })());
});

self.addEventListener('activate', (event) => {
  event.waitUntil((async () => {
    for (const name of await caches.keys()) {
      if (name.startsWith('monster-mash-') && name !== CACHE) await caches.delete(name);
    }
    await self.clients.claim();
  })());
});

self.addEventListener('fetch', (event) => {
  const req = event.request;
  if (req.method !== 'GET') return;
  const url = new URL(req.url);
  if (url.origin !== scope.origin) return;
  // The page is the same document whatever its query (`?test`, a share link's fragment).
  const path = req.mode === 'navigate' && url.pathname === scope.pathname ? `${scope.pathname}index.html` : url.pathname;
  if (!shell.has(path)) return;
  event.respondWith((async () => {
    const cache = await caches.open(CACHE);
    const hit = await cache.match(new URL(path, scope).href);
    return hit ?? fetch(req);
  })());
});
