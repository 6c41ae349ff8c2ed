// Where the wasm-bindgen CLI lives and which version the Rust crate needs.
// The CLI must match the `wasm-bindgen` crate in Cargo.lock exactly, or the generated JS
// glue and the .wasm disagree ("it looks like the Rust project used to create this wasm
// file was linked against version X of wasm-bindgen").
import { readFileSync } from 'node:fs';
import { homedir } from 'node:os';
import { join } from 'node:path';
import { capture, isExecutableFile, which } from './proc.mjs';

/**
 * Versions of the package called `name` in the text of a Cargo.lock file.
 * @param {string} lockText the whole Cargo.lock
 * @param {string} name a crate name, compared exactly ("wasm-bindgen" is not "wasm-bindgen-macro")
 * @returns {string[]} every version listed for that name, in file order (usually one)
 */
export function lockedVersions(lockText, name) {
  const versions = [];
  for (const block of lockText.replace(/\r\n/g, '\n').split(/^\[\[package\]\]\s*$/m).slice(1)) {
    // A block ends at the next table header ([metadata], [[patch.unused]], ...).
    const body = block.split(/^\[/m)[0];
    const n = /^name\s*=\s*"([^"]*)"\s*$/m.exec(body);
    const v = /^version\s*=\s*"([^"]*)"\s*$/m.exec(body);
    if (n && v && n[1] === name) versions.push(v[1]);
  }
  return versions;
}

/**
 * The one version of `wasm-bindgen` that a Cargo.lock pins.
 * @throws Error naming the problem when the lock lists none or several.
 */
export function wasmBindgenVersionFromLock(lockText) {
  const versions = [...new Set(lockedVersions(lockText, 'wasm-bindgen'))];
  if (versions.length === 0) {
    throw new Error('Cargo.lock has no [[package]] named "wasm-bindgen" (core-rs should depend on it)');
  }
  if (versions.length > 1) {
    throw new Error(
      `Cargo.lock lists several wasm-bindgen versions (${versions.join(', ')}); ` +
        'pin one with wasm-bindgen = "=x.y.z" in Cargo.toml [workspace.dependencies]',
    );
  }
  return versions[0];
}

/** Reads `<root>/Cargo.lock` and returns the pinned wasm-bindgen version (throws when unreadable). */
export function readLockedWasmBindgen(root) {
  const file = join(root, 'Cargo.lock');
  let text;
  try {
    text = readFileSync(file, 'utf8');
  } catch {
    throw new Error(`${file} is missing (cargo writes it on the first build; it is committed)`);
  }
  return wasmBindgenVersionFromLock(text);
}

/** The bin folder of cargo installs: $CARGO_HOME/bin or ~/.cargo/bin. */
export function cargoBinDir(env = process.env, home = homedir()) {
  return join(env.CARGO_HOME || join(home, '.cargo'), 'bin');
}

/** "wasm-bindgen 0.2.130" -> "0.2.130"; null when the text is not that. */
export function parseWasmBindgenVersion(text) {
  const m = /wasm-bindgen\s+(\d+\.\d+\.\d+\S*)/.exec(text ?? '');
  return m ? m[1] : null;
}

/**
 * Every wasm-bindgen CLI found (PATH first, then cargo's bin folder), with its version.
 * @returns {{ path: string, version: string|null }[]}
 */
export function listWasmBindgens(env = process.env, home = homedir()) {
  const paths = [which('wasm-bindgen', env), join(cargoBinDir(env, home), 'wasm-bindgen')];
  const seen = new Set();
  const found = [];
  for (const p of paths) {
    if (!p || seen.has(p) || !isExecutableFile(p)) continue;
    seen.add(p);
    const r = capture(p, ['--version']);
    found.push({ path: p, version: r.ok ? parseWasmBindgenVersion(r.stdout) : null });
  }
  return found;
}

/** The first wasm-bindgen CLI whose version is exactly `version`, or null. */
export function findWasmBindgen(version, env = process.env, home = homedir()) {
  return listWasmBindgens(env, home).find((c) => c.version === version) ?? null;
}
