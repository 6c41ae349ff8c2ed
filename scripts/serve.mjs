// `npm start`: the Vite dev server on localhost (--dev), or dist/ from a plain static server
// (--dist, `npm run preview`). Both send the site's Content-Security-Policy (scripts/csp.mjs).
// Opens the course index in a browser when there is a display.
import { spawn } from 'node:child_process';
import { createReadStream, statSync } from 'node:fs';
import { createServer } from 'node:http';
import { extname, join, normalize, sep } from 'node:path';
import { CSP_HEADER } from './csp.mjs';
import { REPO_ROOT } from './find-chromium.mjs';

const dist = process.argv.includes('--dist');
const port = process.env.PORT ?? (dist ? '4173' : '5173');
const canOpen = process.platform !== 'linux' || Boolean(process.env.DISPLAY || process.env.WAYLAND_DISPLAY);
console.log(
  `Pantin: serving on http://127.0.0.1:${port}/ (Ctrl-C to stop)${canOpen ? '' : ' — no display found: open that address in a WebGPU browser'}`,
);

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json',
  '.wasm': 'application/wasm',
  '.bvh': 'text/plain; charset=utf-8',
  '.txt': 'text/plain; charset=utf-8',
  '.svg': 'image/svg+xml',
  '.png': 'image/png',
  '.woff2': 'font/woff2',
  '.woff': 'font/woff',
  '.ttf': 'font/ttf',
};

/** dist/ as a static host would serve it, with the policy header. */
function serveDist() {
  const root = join(REPO_ROOT, 'dist');
  createServer((req, res) => {
    const path = decodeURIComponent(new URL(req.url ?? '/', 'http://localhost').pathname);
    let file = normalize(join(root, path));
    if (file !== root && !file.startsWith(root + sep)) {
      res.writeHead(403).end('forbidden');
      return;
    }
    try {
      if (statSync(file).isDirectory()) file = join(file, 'index.html');
      const size = statSync(file).size;
      res.writeHead(200, {
        'Content-Type': TYPES[extname(file)] ?? 'application/octet-stream',
        'Content-Length': size,
        'Content-Security-Policy': CSP_HEADER,
        'X-Content-Type-Options': 'nosniff',
      });
      createReadStream(file).pipe(res);
    } catch {
      res.writeHead(404, { 'Content-Type': 'text/plain' }).end(`not found: ${path}`);
    }
  }).listen(Number(port), '127.0.0.1');
}

if (dist) serveDist();
else {
  const args = ['vite', '--config', 'web/vite.config.ts', '--port', port, ...(canOpen ? ['--open'] : [])];
  const child = spawn('npx', args, { cwd: REPO_ROOT, stdio: 'inherit' });
  child.on('exit', (code) => process.exit(code ?? 0));
  for (const s of ['SIGINT', 'SIGTERM']) process.on(s, () => child.kill(s));
}
