// A small static server for the app: serves the repository root (index.html, sw.js, web/,
// dist/) on localhost. PORT overrides 8080. Used by `npm start` and the browser tests.
// Compressed where the browser accepts it: the .br or .gz copy that scripts/build-web.sh wrote
// beside a file, else (small files) compressed here once per version of the file. Every page of
// the app is sent with the Content-Security-Policy that index.html also carries as a meta tag
// (a header can say frame-ancestors, a meta tag cannot); the test pages under tests/ are not.
import { createServer } from 'node:http';
import { readFile, stat } from 'node:fs/promises';
import { extname, join, normalize, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { brotliCompressSync, constants, gzipSync } from 'node:zlib';

const root = resolve(fileURLToPath(new URL('..', import.meta.url)));
const types = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8', '.wasm': 'application/wasm', '.json': 'application/json', '.png': 'image/png',
  '.svg': 'image/svg+xml', '.wgsl': 'text/plain; charset=utf-8', '.webmanifest': 'application/manifest+json',
};
const compressible = new Set(['.html', '.js', '.mjs', '.css', '.wasm', '.json', '.svg', '.wgsl', '.webmanifest']);

/** The app's policy: its own scripts and wasm only (no inline script or style, no eval); images
 *  also from data: and blob: URLs (a tracing image, the tests' screenshots). */
export const CSP = [
  "default-src 'self'", "script-src 'self' 'wasm-unsafe-eval'", "style-src 'self'", "img-src 'self' data: blob:",
  "worker-src 'self'", "connect-src 'self'", "object-src 'none'", "base-uri 'none'", "form-action 'none'",
  "frame-ancestors 'none'",
].join('; ');

/** The encoding to send: brotli before gzip, none when the request accepts neither. */
function encodingFor(req) {
  const accepted = String(req.headers['accept-encoding'] ?? '').split(',').map((e) => e.trim().split(';'));
  const ok = (name) => accepted.some(([e, q]) => e === name && !/^q=0(\.0*)?$/.test(q?.trim() ?? ''));
  return ok('br') ? 'br' : ok('gzip') ? 'gzip' : null;
}

const onTheFly = new Map(); // file → { mtimeMs, br, gzip }
async function body(file, s, encoding) {
  if (!encoding || !compressible.has(extname(file))) return { data: await readFile(file), encoding: null };
  const copy = `${file}.${encoding === 'br' ? 'br' : 'gz'}`;
  try {
    const c = await stat(copy);
    if (c.isFile() && c.mtimeMs >= s.mtimeMs) return { data: await readFile(copy), encoding };
  } catch (_) { /* no precompressed copy */ }
  let cached = onTheFly.get(file);
  if (!cached || cached.mtimeMs !== s.mtimeMs) {
    const raw = await readFile(file);
    cached = { mtimeMs: s.mtimeMs, raw, br: null, gzip: null };
    if (raw.length < 1024) cached.br = cached.gzip = raw; // not worth it: sent as is
    onTheFly.set(file, cached);
  }
  if (cached[encoding] === cached.raw) return { data: cached.raw, encoding: null };
  // Brotli's best quality takes seconds on megabytes: a lighter one for big files left uncompressed.
  const quality = cached.raw.length > 256 * 1024 ? 5 : 11;
  cached[encoding] ??= encoding === 'br'
    ? brotliCompressSync(cached.raw, { params: { [constants.BROTLI_PARAM_QUALITY]: quality } })
    : gzipSync(cached.raw, { level: 9 });
  return { data: cached[encoding], encoding };
}

/** `replace`: path → text sent instead of the file (tests: a new build's service worker). */
export function serve(port = Number(process.env.PORT) || 8080, host = '127.0.0.1', replace = {}) {
  const server = createServer(async (req, res) => {
    try {
      const url = new URL(req.url, 'http://localhost');
      if (Object.hasOwn(replace, url.pathname)) {
        res.writeHead(200, { 'content-type': types[extname(url.pathname)] ?? 'text/plain', 'cache-control': 'no-cache', 'content-security-policy': CSP });
        res.end(replace[url.pathname]);
        return;
      }
      let path = normalize(decodeURIComponent(url.pathname)).replace(/^(\.\.[/\\])+/, '');
      if (path.endsWith('/')) path += 'index.html';
      const file = join(root, path);
      if (!file.startsWith(root)) { res.writeHead(403).end(); return; }
      const s = await stat(file);
      if (!s.isFile()) { res.writeHead(404).end(); return; }
      // Revalidation (`no-cache`): the second worker's module, a reload, are answered 304.
      const etag = `W/"${s.size.toString(36)}-${Math.round(s.mtimeMs).toString(36)}"`;
      if (req.headers['if-none-match'] === etag) { res.writeHead(304, { etag, 'cache-control': 'no-cache' }).end(); return; }
      const { data, encoding } = await body(file, s, encodingFor(req));
      const headers = {
        'content-type': types[extname(file)] ?? 'application/octet-stream', 'cache-control': 'no-cache',
        'content-length': data.length, 'x-content-type-options': 'nosniff', etag,
      };
      if (compressible.has(extname(file))) headers.vary = 'accept-encoding';
      if (encoding) headers['content-encoding'] = encoding;
      if (!path.startsWith('/tests/')) headers['content-security-policy'] = CSP;
      res.writeHead(200, headers);
      res.end(req.method === 'HEAD' ? undefined : data);
    } catch (_) {
      res.writeHead(404, { 'content-type': 'text/plain' }).end('not found');
    }
  });
  return new Promise((ok) => server.listen(port, host, () => ok(server)));
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const server = await serve();
  const { port } = server.address();
  console.log(`Monster Mash is running at http://localhost:${port}/`);
}
