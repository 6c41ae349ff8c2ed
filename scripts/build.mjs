// The static site: WASM (scripts/build-wasm.mjs), a strict type-check, then Vite into dist/.
import { spawnSync } from 'node:child_process';
import { REPO_ROOT } from './find-chromium.mjs';

function run(cmd, args) {
  console.log(`$ ${cmd} ${args.join(' ')}`);
  const r = spawnSync(cmd, args, { cwd: REPO_ROOT, stdio: 'inherit' });
  if (r.status !== 0) process.exit(r.status ?? 1);
}
run('node', ['scripts/build-wasm.mjs']);
run('npx', ['tsc', '-p', 'web/tsconfig.json']);
run('npx', ['vite', 'build', '--config', 'web/vite.config.ts', '--logLevel', 'warn']);
console.log('dist/ is ready: serve it from any static host, e.g. python3 -m http.server --directory dist');
