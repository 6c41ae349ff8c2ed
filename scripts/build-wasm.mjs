#!/usr/bin/env node
// Builds the WASM core for the web app:
//
//   cargo build -p pantin-core --lib --target wasm32-unknown-unknown --release --features wasm
//   wasm-bindgen --target web --out-dir web/src/pkg target/wasm32-unknown-unknown/release/pantin_core.wasm
//
//   node scripts/build-wasm.mjs           build unless web/src/pkg is newer than its inputs
//   node scripts/build-wasm.mjs --force   build even when up to date
//   node scripts/build-wasm.mjs --check   exit 0 when up to date, 1 when a build is needed
//
// SIMD is enabled for the wasm target only (CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS), so
// native builds keep their cache. The wasm-bindgen CLI is the one setup.mjs found, and must match
// the wasm-bindgen crate of Cargo.lock.
import { readdirSync, readFileSync, statSync, utimesSync } from 'node:fs';
import { join, relative, resolve, sep } from 'node:path';
import { pathToFileURL } from 'node:url';
import { REPO_ROOT, readEnvFile } from './find-chromium.mjs';
import { capture, formatDuration, isExecutableFile, stream } from './lib/proc.mjs';
import { findWasmBindgen, parseWasmBindgenVersion, readLockedWasmBindgen } from './lib/wasm-bindgen.mjs';

export const WASM_TARGET = 'wasm32-unknown-unknown';
export const CRATE = 'pantin-core';
export const LIB = 'pantin_core';
export const OUT_DIR = 'web/src/pkg';
/** What wasm-bindgen --target web writes; all must exist and be newer than every input. */
export const OUTPUTS = [`${LIB}.js`, `${LIB}_bg.wasm`, `${LIB}.d.ts`].map((f) => `${OUT_DIR}/${f}`);
/** Inputs named explicitly (missing ones are ignored); every file under INPUT_DIRS counts too. */
export const INPUT_FILES = ['Cargo.toml', 'Cargo.lock', 'core-rs/Cargo.toml', 'core-rs/build.rs', 'scripts/build-wasm.mjs'];
export const INPUT_DIRS = ['core-rs/src'];
export const SIMD_FLAGS = '-C target-feature=+simd128';

/** Cargo's target folder ($CARGO_TARGET_DIR or <root>/target). */
export function targetDir(root, env = process.env) {
  return env.CARGO_TARGET_DIR ? resolve(root, env.CARGO_TARGET_DIR) : join(root, 'target');
}

/** The .wasm that cargo writes. */
export function wasmArtifact(root, env = process.env) {
  return join(targetDir(root, env), WASM_TARGET, 'release', `${LIB}.wasm`);
}

function filesUnder(dir) {
  let entries;
  try {
    entries = readdirSync(dir, { withFileTypes: true });
  } catch {
    return [];
  }
  const out = [];
  for (const e of entries) {
    const p = join(dir, e.name);
    if (e.isDirectory()) out.push(...filesUnder(p));
    else if (e.isFile()) out.push(p);
  }
  return out;
}

/**
 * Paths listed in a Makefile-style dep-info file (cargo's `<lib>.d`): "out: dep1 dep2\ with\ space".
 * @returns {string[]} the dependencies (the text after the first ": ")
 */
export function parseDepInfo(text) {
  const deps = [];
  for (const line of text.split('\n')) {
    const i = line.indexOf(': ');
    if (i < 0) continue;
    const rest = line.slice(i + 2);
    for (const m of rest.matchAll(/(?:\\ |[^ ])+/g)) deps.push(m[0].replace(/\\ /g, ' '));
    break; // the first rule is the artifact's; later lines repeat deps as empty rules
  }
  return deps;
}

/**
 * Every input of the wasm build: INPUT_FILES, files under INPUT_DIRS, and (from the last build's
 * dep-info) files inside the repository that the crate reads, such as include_str!'d shaders.
 * @returns {string[]} absolute paths of existing files
 */
export function wasmInputs(root, env = process.env) {
  const files = new Set();
  for (const f of INPUT_FILES) files.add(join(root, f));
  for (const d of INPUT_DIRS) for (const f of filesUnder(join(root, d))) files.add(f);
  try {
    const dep = readFileSync(join(targetDir(root, env), WASM_TARGET, 'release', `${LIB}.d`), 'utf8');
    const tdir = targetDir(root, env) + sep;
    for (const p of parseDepInfo(dep)) {
      const abs = resolve(root, p);
      if (abs.startsWith(root + sep) && !abs.startsWith(tdir)) files.add(abs);
    }
  } catch {
    // No build yet: the explicit list is all we know.
  }
  return [...files].filter((f) => {
    try {
      return statSync(f).isFile();
    } catch {
      return false;
    }
  });
}

/**
 * Whether web/src/pkg is up to date.
 * @returns {{ fresh: boolean, reason: string }} reason names the missing output or the newest input
 */
export function wasmFreshness(root, env = process.env) {
  let oldestOut = Infinity;
  for (const o of OUTPUTS) {
    let m;
    try {
      m = statSync(join(root, o)).mtimeMs;
    } catch {
      return { fresh: false, reason: `${o} is missing` };
    }
    oldestOut = Math.min(oldestOut, m);
  }
  let newest = null;
  for (const f of wasmInputs(root, env)) {
    const m = statSync(f).mtimeMs;
    if (!newest || m > newest.m) newest = { f, m };
  }
  if (newest && newest.m >= oldestOut) {
    return { fresh: false, reason: `${relative(root, newest.f)} is newer than ${OUT_DIR}` };
  }
  return { fresh: true, reason: 'outputs are newer than every input' };
}

/**
 * The wasm-bindgen CLI of exactly `version`: the one saved by setup, else a search.
 * @returns {string|null} its path
 */
export function resolveWasmBindgen(root, version, env = process.env) {
  const saved = readEnvFile(root)?.wasmBindgen;
  if (typeof saved === 'string' && isExecutableFile(saved)) {
    const r = capture(saved, ['--version']);
    if (r.ok && parseWasmBindgenVersion(r.stdout) === version) return saved;
  }
  return findWasmBindgen(version, env)?.path ?? null;
}

/** Env for the wasm cargo build: SIMD for the wasm32 target only. */
export function wasmBuildEnv(env = process.env) {
  const key = 'CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS';
  const prev = env[key] ?? '';
  const flags = prev.includes('+simd128') ? prev : [prev, SIMD_FLAGS].filter(Boolean).join(' ');
  return { ...env, [key]: flags };
}

/**
 * Builds web/src/pkg unless it is up to date.
 * @returns {number} the exit status
 */
export function buildWasm({ root = REPO_ROOT, env = process.env, force = false, check = false, log = console.log } = {}) {
  const t0 = performance.now();
  const state = wasmFreshness(root, env);
  if (check) {
    log(state.fresh ? 'wasm up to date' : `wasm needs a build: ${state.reason}`);
    return state.fresh ? 0 : 1;
  }
  if (state.fresh && !force) {
    log('wasm up to date');
    return 0;
  }
  let version;
  try {
    version = readLockedWasmBindgen(root);
  } catch (e) {
    log(`[build-wasm] ${e.message}: run \`node scripts/setup.mjs\``);
    return 1;
  }
  const bindgen = resolveWasmBindgen(root, version, env);
  if (!bindgen) {
    log(`[build-wasm] wasm-bindgen-cli ${version} (Cargo.lock's wasm-bindgen) not found: run \`node scripts/setup.mjs\``);
    return 1;
  }
  if (env.RUSTFLAGS || env.CARGO_ENCODED_RUSTFLAGS) {
    log('[build-wasm] warning: RUSTFLAGS is set and overrides the target flags; SIMD (+simd128) may be off');
  }
  log(`[build-wasm] ${force && state.fresh ? 'forced' : state.reason}: building ${CRATE} for ${WASM_TARGET}`);
  const started = Date.now();
  const cargoArgs = ['build', '-p', CRATE, '--lib', '--target', WASM_TARGET, '--release', '--features', 'wasm'];
  const c = stream('cargo', cargoArgs, { cwd: root, env: wasmBuildEnv(env) });
  if (c !== 0) {
    log(`[build-wasm] cargo ${cargoArgs.join(' ')} exited ${c}; see the compiler errors above`);
    return 1;
  }
  const wasm = wasmArtifact(root, env);
  const b = stream(bindgen, ['--target', 'web', '--out-dir', join(root, OUT_DIR), wasm], { cwd: root, env });
  if (b !== 0) {
    log(`[build-wasm] wasm-bindgen exited ${b} on ${relative(root, wasm)}`);
    return 1;
  }
  // An input edited while we built: date the outputs back to the start so the next run rebuilds.
  const edited = wasmInputs(root, env).some((f) => statSync(f).mtimeMs > started);
  if (edited) {
    const t = new Date(started);
    for (const o of OUTPUTS) utimesSync(join(root, o), t, t);
  }
  const kib = (statSync(join(root, OUT_DIR, `${LIB}_bg.wasm`)).size / 1024).toFixed(1);
  log(`[build-wasm] ${OUT_DIR} built in ${formatDuration(performance.now() - t0)} (${LIB}_bg.wasm ${kib} KiB)`);
  return 0;
}

if (process.argv[1] && import.meta.url === pathToFileURL(resolve(process.argv[1])).href) {
  const args = process.argv.slice(2);
  const unknown = args.filter((a) => !['--force', '--check'].includes(a));
  if (unknown.length > 0) {
    console.error(`build-wasm: unknown option ${unknown[0]} (options: --force, --check)`);
    process.exit(2);
  }
  process.exitCode = buildWasm({ force: args.includes('--force'), check: args.includes('--check') });
}
