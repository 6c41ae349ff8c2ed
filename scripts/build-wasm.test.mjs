// Tests of build-wasm's up-to-date logic: `node --test scripts/`.
import assert from 'node:assert/strict';
import { mkdirSync, mkdtempSync, rmSync, utimesSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { after, test } from 'node:test';
import { OUTPUTS, buildWasm, parseDepInfo, wasmBuildEnv, wasmFreshness, wasmInputs } from './build-wasm.mjs';

const scratch = mkdtempSync(join(tmpdir(), 'pantin-wasm-test-'));
after(() => rmSync(scratch, { recursive: true, force: true }));
let n = 0;

/** A fake repository: inputs dated t=100 s, outputs (if any) dated `outAt` seconds. */
function fakeRepo({ outAt = null } = {}) {
  const root = join(scratch, String(n++));
  const put = (rel, at, text = 'x') => {
    const p = join(root, rel);
    mkdirSync(join(p, '..'), { recursive: true });
    writeFileSync(p, text);
    utimesSync(p, at, at);
  };
  put('Cargo.toml', 100);
  put('Cargo.lock', 100);
  put('core-rs/Cargo.toml', 100);
  put('core-rs/src/lib.rs', 100);
  put('core-rs/src/cloth/solver.rs', 100);
  put('scripts/build-wasm.mjs', 100);
  if (outAt !== null) for (const o of OUTPUTS) put(o, outAt);
  return { root, put };
}

test('missing outputs need a build', () => {
  const { root } = fakeRepo();
  assert.deepEqual(wasmFreshness(root, {}), { fresh: false, reason: 'web/src/pkg/pantin_core.js is missing' });
});

test('outputs newer than every input are up to date', () => {
  const { root } = fakeRepo({ outAt: 200 });
  assert.equal(wasmFreshness(root, {}).fresh, true);
  const lines = [];
  assert.equal(buildWasm({ root, env: {}, log: (l) => lines.push(l) }), 0);
  assert.deepEqual(lines, ['wasm up to date']);
});

test('a source file in a sub-folder newer than the outputs needs a build', () => {
  const { root, put } = fakeRepo({ outAt: 200 });
  put('core-rs/src/cloth/solver.rs', 300);
  assert.deepEqual(wasmFreshness(root, {}), { fresh: false, reason: 'core-rs/src/cloth/solver.rs is newer than web/src/pkg' });
});

test('Cargo.lock newer than the outputs needs a build', () => {
  const { root, put } = fakeRepo({ outAt: 200 });
  put('Cargo.lock', 250);
  assert.equal(wasmFreshness(root, {}).fresh, false);
});

test('one output older than an input is enough to rebuild', () => {
  const { root, put } = fakeRepo({ outAt: 200 });
  put(OUTPUTS[1], 50);
  assert.equal(wasmFreshness(root, {}).fresh, false);
});

test('files named by the last build\'s dep-info (include_str! shaders) are inputs', () => {
  const { root, put } = fakeRepo({ outAt: 200 });
  put('web/src/demos/cloth/step.wgsl', 100);
  put(
    'target/wasm32-unknown-unknown/release/pantin_core.d',
    150,
    `${root}/target/wasm32-unknown-unknown/release/pantin_core.wasm: ${root}/core-rs/src/lib.rs ${root}/web/src/demos/cloth/step.wgsl /home/x/.cargo/registry/src/libm/lib.rs\n`,
  );
  assert.ok(wasmInputs(root, {}).includes(join(root, 'web/src/demos/cloth/step.wgsl')));
  assert.equal(wasmFreshness(root, {}).fresh, true);
  put('web/src/demos/cloth/step.wgsl', 300);
  assert.deepEqual(wasmFreshness(root, {}), { fresh: false, reason: 'web/src/demos/cloth/step.wgsl is newer than web/src/pkg' });
});

test('dep-info parser keeps escaped spaces and reads only the first rule', () => {
  assert.deepEqual(parseDepInfo('out.wasm: a.rs my\\ dir/b.rs\n\na.rs:\n'), ['a.rs', 'my dir/b.rs']);
});

test('--check reports without building', () => {
  const { root } = fakeRepo();
  const lines = [];
  assert.equal(buildWasm({ root, env: {}, check: true, log: (l) => lines.push(l) }), 1);
  assert.match(lines[0], /wasm needs a build: .*missing/);
});

test('SIMD flags go to the wasm32 target only, once', () => {
  const env = wasmBuildEnv({ PATH: '/bin' });
  assert.equal(env.CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS, '-C target-feature=+simd128');
  assert.equal(env.RUSTFLAGS, undefined);
  const kept = wasmBuildEnv({ CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS: '-C opt-level=s' });
  assert.equal(kept.CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS, '-C opt-level=s -C target-feature=+simd128');
  assert.equal(wasmBuildEnv(env).CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS, '-C target-feature=+simd128');
});
