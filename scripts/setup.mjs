#!/usr/bin/env node
// The idempotent set-up behind `npm start` and `npm test`.
//
//   node scripts/setup.mjs            check every tool and install what is missing
//   node scripts/setup.mjs --quiet    print only problems, installs and the summary
//   node scripts/setup.mjs --check    report only: install nothing, exit 1 if anything is missing
//
// Each step checks first and installs only when needed, so a warm run takes about a second;
// a cold one (npm packages, wasm-bindgen-cli, the Python venv, Debian packages) takes minutes
// and streams the installers' output. A failed step names what is missing and how to get it,
// and the script exits 1. What it finds is written to .cache/pantin-env.json for the other
// scripts (build-wasm.mjs, find-chromium.mjs).
//
// Environment: PANTIN_SKIP_NPM=1 skips `npm ci` (set it when already inside `npm ci`);
// PANTIN_CHROMIUM=/path/to/chrome picks the browser.
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, readdirSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import { homedir } from 'node:os';
import { delimiter, join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { ENV_FILE, REPO_ROOT, chromiumVersion, searchChromium } from './find-chromium.mjs';
import {
  capture,
  formatDuration,
  isExecutableFile,
  parseVersion,
  stream,
  versionAtLeast,
  which,
} from './lib/proc.mjs';
import { cargoBinDir, findWasmBindgen, listWasmBindgens, readLockedWasmBindgen } from './lib/wasm-bindgen.mjs';
import { ensureMotionLibrary } from './motion-library.mjs';

/** Oldest Node.js that Vite 7 and Playwright accept. */
export const MIN_NODE = [20, 19, 0];
/** Oldest Python that the pinned pyopencl / numpy wheels support. */
export const MIN_PYTHON = [3, 10, 0];
/** Debian packages: Chromium (ships SwiftShader for headless WebGPU) and Mesa's lavapipe for native wgpu. */
export const DEBIAN_PACKAGES = ['chromium', 'mesa-vulkan-drivers'];
export const WASM_TARGET = 'wasm32-unknown-unknown';
export const REQUIREMENTS = 'validation/requirements.txt';
export const VENV = '.venv';
/** File in the venv holding the sha256 of the requirements it was installed from. */
export const VENV_HASH_FILE = '.pantin-req-hash';

// ---------------------------------------------------------------------------------------------
// Step results. Every step returns one of these; `problem` says what is missing, `fix` how to
// get it (one command where there is one).

/** In place already; `word` replaces "cached" in the report (null: no word). */
const ok = (note = '', word = 'cached') => ({ status: 'ok', note, word });
/** Installed (or written) by this run; `word` replaces "installed" in the report. */
const done = (note = '', word = 'installed') => ({ status: 'done', note, word });
const skip = (note) => ({ status: 'skip', note });
const warn = (note) => ({ status: 'warn', note });
/** Check mode: something would be installed. */
const todo = (note) => ({ status: 'todo', note });
const fail = (problem, fix, { fatal = false } = {}) => ({ status: 'fail', problem, fix, fatal });

/** `sudo apt-get install -y ...`, without sudo when already root. */
export function aptCommand(pkgs, isRoot = process.getuid?.() === 0) {
  return `${isRoot ? '' : 'sudo '}apt-get install -y ${pkgs.join(' ')}`;
}

function canApt(ctx) {
  return ctx.isRoot && which('apt-get', ctx.env) !== null;
}

/** `apt-get update` (once per run) then `apt-get install -y pkgs`; returns the exit status. */
function aptInstall(ctx, pkgs) {
  const env = { ...ctx.env, DEBIAN_FRONTEND: 'noninteractive' };
  if (!ctx.aptUpdated) {
    ctx.aptUpdated = true;
    const u = stream('apt-get', ['update'], { env });
    if (u !== 0) ctx.log(`  apt-get update exited ${u}; trying the install with the package lists already here`);
  }
  return stream('apt-get', ['install', '-y', ...pkgs], { env });
}

function mtimeMs(path) {
  try {
    return statSync(path).mtimeMs;
  } catch {
    return null;
  }
}

// ---------------------------------------------------------------------------------------------
// 1. Tools that the set-up cannot install itself.

/** Step 1: Node >= 20.19, npm, cargo, rustup, python3 >= 3.10. The first one missing is fatal. */
export function checkTools(ctx, ui) {
  ui.title('tools');
  const found = [];
  const node = process.versions.node;
  if (!versionAtLeast(parseVersion(node), MIN_NODE)) {
    return fail(
      `Node.js ${MIN_NODE.join('.')} or newer (this is ${node})`,
      'install Node.js 20 LTS (>= 20.19) from https://nodejs.org/en/download, or `nvm install 20`',
      { fatal: true },
    );
  }
  found.push(`node ${node}`);

  const npm = capture('npm', ['--version'], { env: ctx.env });
  if (!npm.ok) {
    return fail('npm', 'npm ships with Node.js: reinstall Node.js from https://nodejs.org/en/download (Debian: `apt-get install -y npm`)', {
      fatal: true,
    });
  }
  found.push(`npm ${npm.stdout.trim()}`);

  // rustup's installer puts cargo in ~/.cargo/bin and edits the shell profile; a non-login shell
  // (CI, IDE) may lack it on PATH. Add it for this run and its children.
  const bin = cargoBinDir(ctx.env, ctx.home);
  if (!which('cargo', ctx.env) && isExecutableFile(join(bin, 'cargo'))) {
    ctx.env.PATH = `${bin}${delimiter}${ctx.env.PATH ?? ''}`;
    ctx.notes.push(`${bin} was not on PATH: added it for this run (add it to your shell profile)`);
  }
  const rustupFix =
    "install Rust with rustup: `curl --proto '=https' --tlsv1.2 -sSf https://sh.rustup.rs | sh -s -- -y`, then `. ~/.cargo/env`";
  const cargo = capture('cargo', ['--version'], { env: ctx.env });
  if (!cargo.ok) return fail('cargo (the Rust toolchain)', rustupFix, { fatal: true });
  found.push(`cargo ${parseVersion(cargo.stdout)?.join('.') ?? '?'}`);
  const rustup = capture('rustup', ['--version'], { env: ctx.env });
  if (!rustup.ok) {
    return fail('rustup (needed to add the wasm32 target; a distro cargo has no rustup)', rustupFix, { fatal: true });
  }
  found.push(`rustup ${parseVersion(rustup.stdout)?.join('.') ?? '?'}`);

  const py = capture('python3', ['-c', 'import sys; print("%d.%d.%d" % sys.version_info[:3])'], { env: ctx.env });
  const pyV = py.ok ? parseVersion(py.stdout) : null;
  if (!pyV || !versionAtLeast(pyV, MIN_PYTHON)) {
    return fail(
      pyV ? `Python ${MIN_PYTHON.slice(0, 2).join('.')} or newer (python3 is ${pyV.join('.')})` : 'python3',
      `install Python >= 3.10 with venv: \`${aptCommand(['python3', 'python3-venv'], ctx.isRoot)}\``,
      { fatal: true },
    );
  }
  ctx.facts.pythonVersion = pyV;
  found.push(`python3 ${pyV.join('.')}`);
  ui.title(`tools: ${found.join(', ')}`);
  return ok('', null);
}

// ---------------------------------------------------------------------------------------------
// 2. npm packages.

/**
 * Why `npm ci` must run, or null when node_modules matches package-lock.json.
 * npm writes node_modules/.package-lock.json after each install; a newer package-lock.json means
 * the dependencies changed since.
 */
export function npmInstallReason(root) {
  const nm = join(root, 'node_modules');
  if (!existsSync(nm)) {
    // A lock with no packages but the root one: npm ci would create no node_modules.
    try {
      const lock = JSON.parse(readFileSync(join(root, 'package-lock.json'), 'utf8'));
      if (Object.keys(lock.packages ?? {}).every((k) => k === '')) return null;
    } catch {
      // Unreadable lock: let npm ci report it.
    }
    return 'node_modules is missing';
  }
  const hidden = mtimeMs(join(nm, '.package-lock.json'));
  if (hidden === null) return 'node_modules/.package-lock.json is missing (incomplete install)';
  const lock = mtimeMs(join(root, 'package-lock.json'));
  if (lock !== null && lock > hidden) return 'package-lock.json is newer than node_modules';
  return null;
}

/** Step 2: `npm ci` when node_modules is missing or older than package-lock.json. */
export function ensureNpmPackages(ctx, ui) {
  ui.title('npm packages');
  if (ctx.env.PANTIN_SKIP_NPM === '1') return skip('PANTIN_SKIP_NPM=1');
  if (!existsSync(join(ctx.root, 'package.json'))) {
    return fail('package.json at the repository root', 'check out the whole repository (package.json is committed)');
  }
  if (!existsSync(join(ctx.root, 'package-lock.json'))) {
    return fail(
      'package-lock.json at the repository root (`npm ci` installs exactly what it pins)',
      'run `npm install` once to create it, and commit it',
    );
  }
  const reason = npmInstallReason(ctx.root);
  if (!reason) return ok();
  if (ctx.check) return todo(`npm ci (${reason})`);
  ui.working(`npm ci (${reason})`);
  const code = stream('npm', ['ci', '--no-audit', '--no-fund'], { cwd: ctx.root, env: ctx.env });
  if (code !== 0) {
    return fail(
      `npm packages (\`npm ci\` exited ${code})`,
      'read npm\'s error above: `npm ci` needs the npm registry and a package-lock.json in sync with package.json (`npm install` resyncs it)',
    );
  }
  return done('npm ci');
}

// ---------------------------------------------------------------------------------------------
// 3. Rust's wasm32 target.

/** Step 3: `rustup target add wasm32-unknown-unknown` unless it is installed. */
export function ensureWasmTarget(ctx, ui) {
  ui.title(`rust target ${WASM_TARGET}`);
  const fix = `run \`rustup target add ${WASM_TARGET}\` (it downloads from static.rust-lang.org)`;
  const list = capture('rustup', ['target', 'list', '--installed'], { cwd: ctx.root, env: ctx.env });
  if (!list.ok) return fail(`the list of Rust targets (\`rustup target list --installed\` failed: ${list.stderr.trim()})`, fix);
  if (list.stdout.split(/\s+/).includes(WASM_TARGET)) return ok();
  if (ctx.check) return todo(`rustup target add ${WASM_TARGET}`);
  ui.working(`rustup target add ${WASM_TARGET}`);
  const code = stream('rustup', ['target', 'add', WASM_TARGET], { cwd: ctx.root, env: ctx.env });
  if (code !== 0) return fail(`the Rust target ${WASM_TARGET} (rustup exited ${code})`, fix);
  return done();
}

// ---------------------------------------------------------------------------------------------
// 4. wasm-bindgen-cli, the exact version of the wasm-bindgen crate in Cargo.lock.

/** Step 4: install wasm-bindgen-cli =<Cargo.lock's wasm-bindgen> unless a matching CLI is found. */
export function ensureWasmBindgen(ctx, ui) {
  ui.title('wasm-bindgen-cli');
  if (!existsSync(join(ctx.root, 'Cargo.lock')) && !ctx.check) {
    ui.working('cargo generate-lockfile (Cargo.lock is missing)');
    stream('cargo', ['generate-lockfile'], { cwd: ctx.root, env: ctx.env });
  }
  let version;
  try {
    version = readLockedWasmBindgen(ctx.root);
  } catch (e) {
    return fail(`the wasm-bindgen version: ${e.message}`, 'run `cargo generate-lockfile` (or any cargo build) at the repository root');
  }
  ui.title(`wasm-bindgen-cli ${version}`);
  const found = findWasmBindgen(version, ctx.env, ctx.home);
  if (found) {
    ctx.facts.wasmBindgen = found;
    return ok(ctx.verbose ? found.path : '');
  }
  const others = listWasmBindgens(ctx.env, ctx.home)
    .map((c) => `${c.version ?? 'unknown version'} at ${c.path}`)
    .join(', ');
  const why = others ? `found ${others}` : 'not found on PATH or in cargo\'s bin folder';
  if (ctx.check) return todo(`cargo install wasm-bindgen-cli --version =${version} (${why})`);

  ui.working(`cargo install wasm-bindgen-cli --version =${version} --locked (${why}; this takes minutes)`);
  const base = ['install', 'wasm-bindgen-cli', '--version', `=${version}`];
  let code = stream('cargo', [...base, '--locked'], { cwd: ctx.home, env: ctx.env });
  if (code !== 0) {
    ctx.log(
      `  cargo install --locked exited ${code}: the registry may lack a version that wasm-bindgen-cli's own ` +
        'Cargo.lock pins (seen: webpki-roots 1.0.11). Retrying without --locked, which lets cargo pick the ' +
        'newest compatible versions.',
    );
    code = stream('cargo', base, { cwd: ctx.home, env: ctx.env });
  }
  const fix = `run \`cargo install wasm-bindgen-cli --version =${version}\` and read cargo's error (it needs the crates.io registry or a mirror)`;
  if (code !== 0) return fail(`wasm-bindgen-cli ${version} (cargo install exited ${code})`, fix);
  const after = findWasmBindgen(version, ctx.env, ctx.home);
  if (!after) {
    return fail(`wasm-bindgen-cli ${version}: installed, but no wasm-bindgen on PATH or in ${cargoBinDir(ctx.env, ctx.home)} prints that version`, fix);
  }
  ctx.facts.wasmBindgen = after;
  return done(after.path);
}

// ---------------------------------------------------------------------------------------------
// 5. Python venv for the oracle (pyopencl on PoCL, numpy, pytest).

/** sha256 (hex) of the requirements file's bytes: the venv is reinstalled when it changes. */
export function requirementsHash(text) {
  return createHash('sha256').update(text).digest('hex');
}

/** Debian's name for the venv package of Python `[3, 11, ...]`: "python3.11-venv". */
export function venvPackage(pyV) {
  return pyV ? `python3.${pyV[1]}-venv` : 'python3-venv';
}

/** Step 5: `.venv` with validation/requirements.txt installed; reinstalls when the file changes. */
export function ensurePythonVenv(ctx, ui) {
  ui.title(`python venv ${VENV} (${REQUIREMENTS})`);
  const reqPath = join(ctx.root, REQUIREMENTS);
  let reqText;
  try {
    reqText = readFileSync(reqPath);
  } catch {
    return fail(`${REQUIREMENTS}`, 'check out the whole repository (the pinned requirements are committed)');
  }
  const want = requirementsHash(reqText);
  const venv = join(ctx.root, VENV);
  const py = join(venv, 'bin', 'python');
  const hashFile = join(venv, VENV_HASH_FILE);
  const pyRuns = isExecutableFile(py) && capture(py, ['-c', 'pass']).ok;
  let have = null;
  try {
    have = readFileSync(hashFile, 'utf8').trim();
  } catch {
    have = null;
  }
  if (pyRuns && have === want) {
    ctx.facts.python = py;
    return ok();
  }
  const needCreate = !pyRuns || !capture(py, ['-m', 'pip', '--version']).ok;
  const reason = needCreate ? `${VENV} is missing or broken` : `${REQUIREMENTS} changed since the last install`;
  if (ctx.check) return todo(`${needCreate ? 'create the venv and ' : ''}pip install -r ${REQUIREMENTS} (${reason})`);

  if (needCreate) {
    ui.working(`python3 -m venv ${VENV}`);
    let r = capture('python3', ['-m', 'venv', '--clear', venv], { env: ctx.env });
    const noEnsurepip = (res) => !res.ok && /ensurepip|python3(\.\d+)?-venv/.test(res.stdout + res.stderr);
    const pkg = venvPackage(ctx.facts.pythonVersion);
    if (noEnsurepip(r) && canApt(ctx)) {
      ctx.log(`  python3 has no venv module (ensurepip): installing ${pkg}`);
      let code = aptInstall(ctx, [pkg]);
      if (code !== 0) code = aptInstall(ctx, ['python3-venv']);
      r = capture('python3', ['-m', 'venv', '--clear', venv], { env: ctx.env });
    }
    if (noEnsurepip(r)) {
      return fail(`Python's venv module (ensurepip) for python3`, `\`${aptCommand([pkg], ctx.isRoot)}\``);
    }
    if (!r.ok) {
      return fail(`the venv ${VENV} (\`python3 -m venv\` failed: ${(r.stderr || r.stdout).trim()})`, `\`${aptCommand(['python3-venv'], ctx.isRoot)}\`, or fix python3`);
    }
  }
  ui.working(`pip install -r ${REQUIREMENTS}${needCreate ? '' : ` (${reason})`}`);
  const code = stream(
    py,
    ['-m', 'pip', 'install', '--disable-pip-version-check', '--no-input', '-r', reqPath],
    { cwd: ctx.root, env: ctx.env },
  );
  if (code !== 0) {
    return fail(
      `the Python packages of ${REQUIREMENTS} (pip exited ${code})`,
      'read pip\'s error above: the pinned versions need a package index that has them (PIP_INDEX_URL)',
    );
  }
  const imports = capture(py, ['-c', 'import numpy, pyopencl, pytest']);
  if (!imports.ok) {
    return fail(`numpy / pyopencl / pytest in ${VENV}: installed but \`import\` fails: ${imports.stderr.trim().split('\n').pop()}`, `delete ${VENV} and run \`node scripts/setup.mjs\` again`);
  }
  writeFileSync(hashFile, `${want}\n`);
  ctx.facts.python = py;
  // pyopencl without an OpenCL device is useless to the oracle: say so now, not in pytest.
  const dev = capture(py, ['-c', 'import pyopencl as cl; print(sum(len(p.get_devices()) for p in cl.get_platforms()))']);
  if (!dev.ok || Number(dev.stdout.trim()) < 1) {
    return warn(`installed, but pyopencl sees no OpenCL device (pocl-binary-distribution should provide a CPU one): ${dev.stderr.trim().split('\n').pop() ?? ''}`);
  }
  return done(`${dev.stdout.trim()} OpenCL device(s)`);
}

// ---------------------------------------------------------------------------------------------
// 6. Debian packages: chromium (headless WebGPU through SwiftShader) and mesa-vulkan-drivers (lavapipe).

/**
 * Vulkan ICD manifests (JSON files naming a driver) that the Vulkan loader would read.
 * @returns {string[]} absolute paths
 */
export function vulkanIcds(env = process.env) {
  const explicit = env.VK_DRIVER_FILES || env.VK_ICD_FILENAMES;
  if (explicit) return explicit.split(delimiter).filter((p) => p && existsSync(p));
  const configDirs = (env.XDG_CONFIG_DIRS || '/etc/xdg').split(delimiter);
  const dataDirs = (env.XDG_DATA_DIRS || '/usr/local/share:/usr/share').split(delimiter);
  const dirs = [...configDirs.map((d) => join(d, 'vulkan/icd.d')), '/etc/vulkan/icd.d', ...dataDirs.map((d) => join(d, 'vulkan/icd.d'))];
  const found = [];
  for (const d of [...new Set(dirs)]) {
    let names;
    try {
      names = readdirSync(d);
    } catch {
      continue;
    }
    for (const n of names.sort()) if (n.endsWith('.json')) found.push(join(d, n));
  }
  return [...new Set(found)];
}

/**
 * Which of `pkgs` dpkg reports as installed.
 * @returns {Map<string,string>|null} package -> version; null when dpkg-query is not available
 */
export function dpkgInstalled(pkgs, env = process.env) {
  const r = capture('dpkg-query', ['-W', '-f=${Package} ${Status} ${Version}\n', ...pkgs], { env });
  if (r.missing) return null;
  const installed = new Map();
  for (const line of r.stdout.split('\n')) {
    const m = /^(\S+) install ok installed (\S+)/.exec(line);
    if (m) installed.set(m[1], m[2]);
  }
  return installed;
}

/** Step 6: the Debian packages chromium and mesa-vulkan-drivers (apt-get install as root). */
export function ensureDebianPackages(ctx, ui) {
  ui.title(`debian packages ${DEBIAN_PACKAGES.join(', ')}`);
  const fix = `\`${aptCommand(DEBIAN_PACKAGES, ctx.isRoot)}\``;
  // Another Chromium (Playwright's cache, PANTIN_CHROMIUM) plus any Vulkan driver will do.
  const alternative = () => {
    let c = null;
    try {
      c = searchChromium({ env: ctx.env, home: ctx.home });
    } catch {
      c = null;
    }
    const icds = vulkanIcds(ctx.env);
    return c && icds.length > 0 ? `using Chromium at ${c.path} and Vulkan ICD ${icds.map((p) => p.split('/').pop()).join(', ')}` : null;
  };
  const installed = dpkgInstalled(DEBIAN_PACKAGES, ctx.env);
  if (installed === null) {
    const alt = alternative();
    if (alt) return warn(`not a Debian system (no dpkg-query): ${alt}`);
    return fail('Chromium and a Vulkan driver (not a Debian system: no dpkg-query)', 'install Chromium and Mesa\'s Vulkan drivers (lavapipe) with your package manager, or set PANTIN_CHROMIUM');
  }
  let missing = DEBIAN_PACKAGES.filter((p) => !installed.has(p));
  if (missing.length > 0 && canApt(ctx) && !ctx.check) {
    ui.working(`apt-get install -y ${missing.join(' ')}`);
    const code = aptInstall(ctx, missing);
    const again = dpkgInstalled(DEBIAN_PACKAGES, ctx.env) ?? new Map();
    missing = DEBIAN_PACKAGES.filter((p) => !again.has(p));
    if (missing.length > 0) return fail(`the Debian packages ${missing.join(', ')} (apt-get exited ${code})`, `read apt-get's error above, then ${fix}`);
    for (const [k, v] of again) installed.set(k, v);
    ctx.facts.installedDebian = true;
  }
  if (missing.length > 0) {
    const alt = alternative();
    if (alt) return warn(`${missing.join(', ')} not installed; ${alt}`);
    if (ctx.check && ctx.isRoot) return todo(`apt-get install -y ${missing.join(' ')}`);
    return fail(`the Debian packages ${missing.join(', ')}`, fix);
  }
  const icds = vulkanIcds(ctx.env);
  ctx.facts.vulkanIcd = icds;
  const versions = DEBIAN_PACKAGES.map((p) => `${p} ${installed.get(p)}`).join(', ');
  if (!icds.some((p) => /lvp_icd/.test(p))) {
    return warn(`${versions}; but no lavapipe ICD (lvp_icd*.json) found: native wgpu tests will find no adapter`);
  }
  return ctx.facts.installedDebian ? done(ctx.verbose ? versions : '') : ok(ctx.verbose ? versions : '');
}

// ---------------------------------------------------------------------------------------------
// 7. Chromium.

/** Step 7: find Chromium ($PANTIN_CHROMIUM, /usr/bin/chromium, Playwright's cache) and its version. */
export function locateChromium(ctx, ui) {
  ui.title('chromium');
  let found;
  try {
    found = searchChromium({ env: ctx.env, home: ctx.home });
  } catch (e) {
    return fail(e.message, 'point PANTIN_CHROMIUM at a Chromium executable, or unset it');
  }
  if (!found) {
    return fail('Chromium (looked at $PANTIN_CHROMIUM, /usr/bin/chromium, Playwright\'s cache)', `\`${aptCommand(['chromium'], ctx.isRoot)}\``);
  }
  const version = chromiumVersion(found.path);
  if (!version) {
    return fail(`a working Chromium: \`${found.path} --version\` failed`, `reinstall it: \`${aptCommand(['chromium'], ctx.isRoot)}\`, or set PANTIN_CHROMIUM`);
  }
  ctx.facts.chromium = { path: found.path, version };
  ui.title(`chromium ${version}`);
  return ok(found.source === 'system' ? found.path : `${found.path}, from ${found.source}`, null);
}

// ---------------------------------------------------------------------------------------------
// 8. .cache/pantin-env.json for the other scripts.

/** The JSON text that step 8 writes from the facts the earlier steps found. */
export function envFileText(facts) {
  const env = {
    chromium: facts.chromium.path,
    chromiumVersion: facts.chromium.version,
    wasmBindgen: facts.wasmBindgen.path,
    wasmBindgenVersion: facts.wasmBindgen.version,
    python: `${VENV}/bin/python`,
    vulkanIcd: facts.vulkanIcd ?? [],
  };
  return `${JSON.stringify(env, null, 2)}\n`;
}

/** Step 8: write .cache/pantin-env.json (only when its content changes). */
export function writeEnvFile(ctx, ui) {
  ui.title(ENV_FILE);
  const lacking = [
    !ctx.facts.chromium && 'chromium',
    !ctx.facts.wasmBindgen && 'wasm-bindgen',
    !ctx.facts.python && 'python venv',
  ].filter(Boolean);
  if (lacking.length > 0) return skip(`not written: ${lacking.join(', ')} not ready`);
  if (!ctx.facts.vulkanIcd) ctx.facts.vulkanIcd = vulkanIcds(ctx.env);
  const text = envFileText(ctx.facts);
  const file = join(ctx.root, ENV_FILE);
  let old = null;
  try {
    old = readFileSync(file, 'utf8');
  } catch {
    old = null;
  }
  if (old === text) return ok('', 'unchanged');
  if (ctx.check) return todo(`write ${ENV_FILE}`);
  mkdirSync(join(ctx.root, '.cache'), { recursive: true });
  writeFileSync(file, text);
  return done('', 'written');
}

// ---------------------------------------------------------------------------------------------

/** The steps in order, as run by runSetup(). */
export const STEPS = [
  checkTools,
  ensureNpmPackages,
  ensureWasmTarget,
  ensureWasmBindgen,
  ensurePythonVenv,
  ensureMotionLibrary,
  ensureDebianPackages,
  locateChromium,
  writeEnvFile,
];

export function parseArgs(argv) {
  const opts = { quiet: false, check: false, verbose: false, help: false };
  for (const a of argv) {
    if (a === '--quiet' || a === '-q') opts.quiet = true;
    else if (a === '--check') opts.check = true;
    else if (a === '--verbose' || a === '-v') opts.verbose = true;
    else if (a === '--help' || a === '-h') opts.help = true;
    else throw new Error(`unknown option ${a} (try --help)`);
  }
  return opts;
}

const HELP = `usage: node scripts/setup.mjs [--quiet] [--check] [--verbose]
  Checks Node, npm, cargo, rustup, python3; installs npm packages, the wasm32 target,
  wasm-bindgen-cli (Cargo.lock's version), the .venv of ${REQUIREMENTS}, and the Debian packages
  ${DEBIAN_PACKAGES.join(' and ')} (as root); finds Chromium; writes ${ENV_FILE}.
  --quiet    print only problems, installs and the summary
  --check    report only, install nothing; exit 1 when something is missing
  --verbose  print paths and versions of what is already in place
  env: PANTIN_SKIP_NPM=1 skips npm ci; PANTIN_CHROMIUM=/path picks the browser`;

/**
 * Runs every step and prints one line per step and a summary.
 * @returns {number} the exit status: 0 when everything is in place (or, with check, nothing to install)
 */
export function runSetup({ quiet = false, check = false, verbose = false, root = REPO_ROOT, env = { ...process.env }, home = homedir(), out = process.stdout, steps = STEPS } = {}) {
  const t0 = performance.now();
  const log = (line) => out.write(`${line}\n`);
  const ctx = {
    root,
    env,
    home,
    check,
    quiet,
    verbose,
    isRoot: process.getuid?.() === 0,
    facts: {},
    notes: [],
    log,
    aptUpdated: false,
  };
  const problems = [];
  const todos = [];
  const n = steps.length;
  for (let i = 0; i < n; i++) {
    const tag = `[setup ${i + 1}/${n}]`;
    let title = steps[i].name;
    let announced = false;
    const ui = {
      title: (t) => {
        title = t;
      },
      working: (action) => {
        announced = true;
        log(`${tag} ${title} ... ${action}`);
      },
    };
    const ts = performance.now();
    let r;
    try {
      r = steps[i](ctx, ui);
    } catch (e) {
      r = fail(`${title}: unexpected error: ${e.stack ?? e}`, 'report this as a bug in scripts/setup.mjs');
    }
    const dt = performance.now() - ts;
    const took = announced || dt > 2000 ? formatDuration(dt) : '';
    const note = (extra) => [extra, took].filter(Boolean).join(', ');
    for (const line of ctx.notes.splice(0)) log(`  note: ${line}`);
    if (r.status === 'ok') {
      const word = r.word === undefined ? 'cached' : r.word;
      const detail = note([word, r.note].filter(Boolean).join(', '));
      if (!quiet) log(`${tag} ${title} ... ok${detail ? ` (${detail})` : ''}`);
    } else if (r.status === 'done') {
      if (!quiet || announced) log(`${tag} ${title} ... ok (${note([r.word, r.note].filter(Boolean).join(', '))})`);
    } else if (r.status === 'skip') {
      if (!quiet) log(`${tag} ${title} ... skipped (${r.note})`);
    } else if (r.status === 'warn') {
      log(`${tag} ${title} ... warning: ${r.note}`);
    } else if (r.status === 'todo') {
      todos.push(title);
      log(`${tag} ${title} ... needed: ${r.note}`);
    } else {
      problems.push(title);
      log(`${tag} ${title} ... FAILED`);
      log(`  missing: ${r.problem}`);
      log(`  fix:     ${r.fix}`);
      if (r.fatal) break;
    }
  }
  const total = formatDuration(performance.now() - t0);
  if (problems.length > 0) {
    log(`[setup] ${problems.length} problem(s) in ${total}: ${problems.join('; ')}. Fix them as shown above and run \`node scripts/setup.mjs\` again.`);
    return 1;
  }
  if (todos.length > 0) {
    log(`[setup] check: ${todos.length} thing(s) to install (${todos.join('; ')}) in ${total}; run \`node scripts/setup.mjs\` to install them.`);
    return 1;
  }
  log(`[setup] ${check ? 'check passed' : 'ready'} in ${total}`);
  return 0;
}

if (process.argv[1] && import.meta.url === pathToFileURL(resolve(process.argv[1])).href) {
  let opts;
  try {
    opts = parseArgs(process.argv.slice(2));
  } catch (e) {
    console.error(`setup: ${e.message}`);
    process.exit(2);
  }
  if (opts.help) {
    console.log(HELP);
  } else {
    process.exitCode = runSetup(opts);
  }
}
