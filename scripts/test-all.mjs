// `npm test` after set-up: every layer, in order, each one required. A missing layer or a
// failing one fails the run; the summary prints each layer's time.
//   node scripts/test-all.mjs [--only cargo,pytest,node,build,browser]
import { spawnSync } from 'node:child_process';
import { existsSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { REPO_ROOT } from './find-chromium.mjs';

const only = (() => {
  const i = process.argv.indexOf('--only');
  return i > 0 ? new Set(process.argv[i + 1].split(',')) : null;
})();

const py = join(REPO_ROOT, '.venv', 'bin', 'python');

// The BVH test corpus lives outside the repo (never committed): $PANTIN_SHARED, else ../shared
// beside the checkout, else /work/shared. Missing, the corpus tests fail and say so.
if (!process.env.PANTIN_SHARED) {
  const found = [join(REPO_ROOT, '..', 'shared'), '/work/shared'].find((d) => existsSync(join(d, 'data', 'mocap')));
  if (found) process.env.PANTIN_SHARED = found;
}
console.log(`[test] BVH corpus: ${process.env.PANTIN_SHARED ?? 'not found (set PANTIN_SHARED): the corpus tests will fail'}`);
const layers = [
  ['fmt', 'cargo fmt', ['cargo', ['fmt', '--all', '--check']]],
  ['clippy', 'cargo clippy (-D warnings)', ['cargo', ['clippy', '--workspace', '--all-targets', '--', '-D', 'warnings']]],
  ['cargo', 'cargo test (numerics, naga, native wgpu on the available adapter)', ['cargo', ['test', '--workspace']]],
  ['cli', 'native CLI for the browser comparisons', ['cargo', ['build', '--bin', 'pantin']]],
  ['node', 'node --test scripts/*.test.mjs (set-up helpers)', ['node', ['--test', ...readdirSync(join(REPO_ROOT, 'scripts')).filter((f) => f.endsWith('.test.mjs')).map((f) => `scripts/${f}`)]]],
  ['pytest', 'pytest validation (pyopencl on PoCL vs numpy)', [py, ['-m', 'pytest', 'validation', '-q']]],
  ['build', 'npm run build (wasm + typecheck + vite → dist/)', ['node', ['scripts/build.mjs']]],
  ['browser', 'Playwright in headless Chromium (SwiftShader WebGPU)', ['npx', ['playwright', 'test', '-c', 'tests/playwright.config.ts']]],
];

const results = [];
const t0 = Date.now();
for (const [key, title, [cmd, args]] of layers) {
  if (only && !only.has(key)) continue;
  const start = Date.now();
  console.log(`\n[test ${key}] ${title}\n$ ${cmd} ${args.join(' ')}`);
  if (cmd === py && !existsSync(py)) {
    console.error(`[test ${key}] missing ${py}: run \`node scripts/setup.mjs\``);
    results.push([key, false, 0]);
    break;
  }
  const r = spawnSync(cmd, args, { cwd: REPO_ROOT, stdio: 'inherit', env: process.env });
  const ok = r.status === 0;
  results.push([key, ok, (Date.now() - start) / 1000]);
  if (!ok) {
    console.error(`[test ${key}] FAILED (exit ${r.status ?? r.signal ?? r.error})`);
    break;
  }
}
console.log('\n[test] summary');
for (const [key, ok, s] of results) console.log(`  ${ok ? 'ok  ' : 'FAIL'} ${key.padEnd(8)} ${s.toFixed(1)} s`);
const failed = results.some(([, ok]) => !ok) || (!only && results.length !== layers.length);
console.log(`[test] ${failed ? 'FAILED' : 'all green'} in ${((Date.now() - t0) / 1000).toFixed(0)} s`);
process.exit(failed ? 1 : 0);
