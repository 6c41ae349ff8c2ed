// `npm test` after set-up: every layer, in order, each one required. A missing layer or a
// failing one fails the run; the summary prints each layer's time.
//   node scripts/test-all.mjs [--only fmt,lint,ruff,doc,clippy,cargo,cli,node,pytest,build,browser]
import { spawnSync } from 'node:child_process';
import { existsSync, readdirSync } from 'node:fs';
import { join, relative } from 'node:path';
import { REPO_ROOT } from './find-chromium.mjs';

const only = (() => {
  const i = process.argv.indexOf('--only');
  return i > 0 ? new Set(process.argv[i + 1].split(',')) : null;
})();

const py = join(REPO_ROOT, '.venv', 'bin', 'python');
const ruff = join(REPO_ROOT, '.venv', 'bin', 'ruff');
const bin = (name) => join(REPO_ROOT, 'node_modules', '.bin', name);
// What ESLint and Prettier cover: the front end, its Vite config, the Playwright tests and benches.
const tsFiles = ['web/src/**/*.ts', 'web/vite.config.ts', 'tests/**/*.ts', 'tests/**/*.mjs'];

// The BVH test corpus lives outside the repo (never committed): $PANTIN_SHARED, else ../shared
// beside the checkout, else /work/shared. Missing, the corpus tests fail and say so.
if (!process.env.PANTIN_SHARED) {
  const found = [join(REPO_ROOT, '..', 'shared'), '/work/shared'].find((d) => existsSync(join(d, 'data', 'mocap')));
  if (found) process.env.PANTIN_SHARED = found;
}
console.log(
  `[test] BVH corpus: ${process.env.PANTIN_SHARED ?? 'not found (set PANTIN_SHARED): the corpus tests will fail'}`,
);
// Each layer: [key (for --only), title, steps]; a step is [cmd, args, extra env]. A layer fails at
// its first failing step.
const layers = [
  ['fmt', 'cargo fmt', [['cargo', ['fmt', '--all', '--check']]]],
  [
    'lint',
    'ESLint, Prettier, tsc on web/ and tests/ (web/ needs the wasm bindings: build-wasm, a no-op when up to date)',
    [
      [bin('eslint'), ['--config', 'web/eslint.config.js', '--max-warnings', '0', ...tsFiles]],
      [bin('prettier'), ['--check', ...tsFiles, 'web/eslint.config.js']],
      ['node', ['scripts/build-wasm.mjs']],
      [bin('tsc'), ['-p', 'web/tsconfig.json']],
      [bin('tsc'), ['-p', 'tests/tsconfig.json']],
    ],
  ],
  [
    'ruff',
    'ruff check and ruff format --check (validation, scripts)',
    [
      [ruff, ['check', 'validation', 'scripts']],
      [ruff, ['format', '--check', 'validation', 'scripts']],
    ],
  ],
  [
    'doc',
    'cargo doc (rustdoc -D warnings)',
    [['cargo', ['doc', '--workspace', '--no-deps'], { RUSTDOCFLAGS: '-D warnings' }]],
  ],
  [
    'clippy',
    'cargo clippy (-D warnings)',
    [['cargo', ['clippy', '--workspace', '--all-targets', '--', '-D', 'warnings']]],
  ],
  ['cargo', 'cargo test (numerics, naga, native wgpu on the available adapter)', [['cargo', ['test', '--workspace']]]],
  ['cli', 'native CLI for the browser comparisons', [['cargo', ['build', '--bin', 'pantin']]]],
  [
    'node',
    'node --test scripts/*.test.mjs (set-up helpers)',
    [
      [
        'node',
        [
          '--test',
          ...readdirSync(join(REPO_ROOT, 'scripts'))
            .filter((f) => f.endsWith('.test.mjs'))
            .map((f) => `scripts/${f}`),
        ],
      ],
    ],
  ],
  ['pytest', 'pytest validation (pyopencl on PoCL vs numpy)', [[py, ['-m', 'pytest', 'validation', '-q']]]],
  ['build', 'npm run build (wasm + typecheck + vite → dist/)', [['node', ['scripts/build.mjs']]]],
  [
    'browser',
    'Playwright in headless Chromium (SwiftShader WebGPU)',
    [['npx', ['playwright', 'test', '-c', 'tests/playwright.config.ts']]],
  ],
];

// Tools that setup.mjs installs: a missing one fails its layer with what to run.
const installedBySetup = new Set([py, ruff, bin('eslint'), bin('prettier'), bin('tsc')]);

/** Runs one layer's steps in order; true when every step exits 0. */
function runLayer(key, steps) {
  for (const [cmd, args, env] of steps) {
    const shown = cmd.startsWith(REPO_ROOT) ? relative(REPO_ROOT, cmd) : cmd;
    const envText = Object.entries(env ?? {})
      .map(([k, v]) => `${k}=${JSON.stringify(v)} `)
      .join('');
    console.log(`$ ${envText}${shown} ${args.join(' ')}`);
    if (installedBySetup.has(cmd) && !existsSync(cmd)) {
      console.error(`[test ${key}] missing ${shown}: run \`node scripts/setup.mjs\``);
      return false;
    }
    const r = spawnSync(cmd, args, { cwd: REPO_ROOT, stdio: 'inherit', env: { ...process.env, ...env } });
    if (r.status !== 0) {
      console.error(`[test ${key}] FAILED: ${shown} ${args.join(' ')} (exit ${r.status ?? r.signal ?? r.error})`);
      return false;
    }
  }
  return true;
}

const unknown = only && [...only].filter((k) => !layers.some(([key]) => key === k));
if (unknown?.length) {
  console.error(`[test] unknown --only key(s): ${unknown.join(', ')} (layers: ${layers.map(([k]) => k).join(', ')})`);
  process.exit(2);
}

const results = [];
const t0 = Date.now();
for (const [key, title, steps] of layers) {
  if (only && !only.has(key)) continue;
  const start = Date.now();
  console.log(`\n[test ${key}] ${title}`);
  const ok = runLayer(key, steps);
  results.push([key, ok, (Date.now() - start) / 1000]);
  if (!ok) break;
}
console.log('\n[test] summary');
for (const [key, ok, s] of results) console.log(`  ${ok ? 'ok  ' : 'FAIL'} ${key.padEnd(8)} ${s.toFixed(1)} s`);
const failed = results.some(([, ok]) => !ok) || (!only && results.length !== layers.length);
console.log(`[test] ${failed ? 'FAILED' : 'all green'} in ${((Date.now() - t0) / 1000).toFixed(0)} s`);
process.exit(failed ? 1 : 0);
