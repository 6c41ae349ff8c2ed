// `npm start`: the Vite dev server on localhost (--dev), or dist/ from a plain static server
// (--dist). Opens the course index in a browser when there is a display.
import { spawn } from 'node:child_process';
import { REPO_ROOT } from './find-chromium.mjs';

const dist = process.argv.includes('--dist');
const port = process.env.PORT ?? (dist ? '4173' : '5173');
const canOpen = process.platform !== 'linux' || Boolean(process.env.DISPLAY || process.env.WAYLAND_DISPLAY);
const [cmd, args] = dist
  ? ['python3', ['-m', 'http.server', port, '--bind', '127.0.0.1', '--directory', 'dist']]
  : ['npx', ['vite', '--config', 'web/vite.config.ts', '--port', port, ...(canOpen ? ['--open'] : [])]];
console.log(`Pantin: serving on http://127.0.0.1:${port}/ (Ctrl-C to stop)${canOpen ? '' : ' — no display found: open that address in a WebGPU browser'}`);
const child = spawn(cmd, args, { cwd: REPO_ROOT, stdio: 'inherit' });
child.on('exit', (code) => process.exit(code ?? 0));
for (const s of ['SIGINT', 'SIGTERM']) process.on(s, () => child.kill(s));
