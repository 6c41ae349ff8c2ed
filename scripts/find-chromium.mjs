// Finds the Chromium that Playwright and the benches launch (Playwright cannot download
// browsers here, so it gets an `executablePath`).
//
//   import { findChromium, webgpuChromiumArgs } from '../scripts/find-chromium.mjs';
//   launchOptions: { executablePath: findChromium(), args: webgpuChromiumArgs() }
//
// Order: $PANTIN_CHROMIUM, then the path that `node scripts/setup.mjs` saved in
// .cache/pantin-env.json, then a search (/usr/bin/chromium, then Playwright's browser cache).
// CLI: `node scripts/find-chromium.mjs` prints the path (exit 1 and a fix when none).
import { readdirSync, readFileSync } from 'node:fs';
import { homedir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { capture, isExecutableFile } from './lib/proc.mjs';

/** The repository root (the folder above scripts/). */
export const REPO_ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..');

/** Where setup records the tools it found, relative to the repository root. */
export const ENV_FILE = '.cache/pantin-env.json';

/** Debian's package puts its launcher here (a shell wrapper around /usr/lib/chromium/chromium). */
export const SYSTEM_CHROMIUM = ['/usr/bin/chromium'];

/** How to get a Chromium when none is found. */
export const CHROMIUM_FIX =
  'install Debian\'s Chromium: `sudo apt-get install -y chromium` ' +
  '(or set PANTIN_CHROMIUM=/path/to/chrome)';

/**
 * Flags that give headless Chromium a working WebGPU on a machine without a GPU
 * (SwiftShader's Vulkan); see docs in DESIGN.md. `--no-sandbox` is added when running as root,
 * where Chromium refuses to start otherwise.
 */
export function webgpuChromiumArgs({ isRoot = process.getuid?.() === 0 } = {}) {
  const args = [
    '--enable-unsafe-webgpu',
    '--enable-features=Vulkan',
    '--use-vulkan=swiftshader',
    '--use-angle=swiftshader',
    '--no-first-run',
    '--disable-background-networking',
    '--disable-component-update',
    '--disable-sync',
  ];
  if (isRoot) args.push('--no-sandbox');
  return args;
}

/** The parsed .cache/pantin-env.json, or null when it is missing or unreadable. */
export function readEnvFile(root = REPO_ROOT) {
  try {
    return JSON.parse(readFileSync(join(root, ENV_FILE), 'utf8'));
  } catch {
    return null;
  }
}

/** Playwright's browser cache folder ($PLAYWRIGHT_BROWSERS_PATH, else ~/.cache/ms-playwright). */
export function playwrightCacheDir(env = process.env, home = homedir()) {
  if (env.PLAYWRIGHT_BROWSERS_PATH && env.PLAYWRIGHT_BROWSERS_PATH !== '0') {
    return env.PLAYWRIGHT_BROWSERS_PATH;
  }
  return join(env.XDG_CACHE_HOME || join(home, '.cache'), 'ms-playwright');
}

/**
 * Chromium executables in Playwright's cache, newest revision first:
 * <cache>/chromium-<rev>/chrome-linux*\/chrome.
 */
export function playwrightChromiums(cacheDir) {
  let entries;
  try {
    entries = readdirSync(cacheDir, { withFileTypes: true });
  } catch {
    return [];
  }
  const found = [];
  for (const e of entries) {
    const m = /^chromium-(\d+)$/.exec(e.name);
    if (!m || !e.isDirectory()) continue;
    let sub;
    try {
      sub = readdirSync(join(cacheDir, e.name), { withFileTypes: true });
    } catch {
      continue;
    }
    for (const s of sub) {
      if (!s.isDirectory() || !s.name.startsWith('chrome-linux')) continue;
      const exe = join(cacheDir, e.name, s.name, 'chrome');
      if (isExecutableFile(exe)) found.push({ rev: Number(m[1]), path: exe });
    }
  }
  found.sort((a, b) => b.rev - a.rev || a.path.localeCompare(b.path));
  return found.map((f) => f.path);
}

/**
 * Searches for Chromium without the setup's saved answer: $PANTIN_CHROMIUM, the system path,
 * then Playwright's cache.
 * @returns {{ path: string, source: 'PANTIN_CHROMIUM'|'system'|'playwright' } | null}
 * @throws Error when PANTIN_CHROMIUM is set but is not an executable file.
 */
export function searchChromium({
  env = process.env,
  home = homedir(),
  systemPaths = SYSTEM_CHROMIUM,
} = {}) {
  if (env.PANTIN_CHROMIUM) {
    if (isExecutableFile(env.PANTIN_CHROMIUM)) return { path: env.PANTIN_CHROMIUM, source: 'PANTIN_CHROMIUM' };
    throw new Error(`PANTIN_CHROMIUM=${env.PANTIN_CHROMIUM} is not an executable file (fix it or unset it)`);
  }
  for (const p of systemPaths) {
    if (isExecutableFile(p)) return { path: p, source: 'system' };
  }
  const pw = playwrightChromiums(playwrightCacheDir(env, home));
  if (pw.length > 0) return { path: pw[0], source: 'playwright' };
  return null;
}

/**
 * The Chromium to launch: $PANTIN_CHROMIUM, then setup's saved path, then a search.
 * @returns {string} an absolute path to an executable
 * @throws Error saying how to get one when none is found.
 */
export function findChromium({
  env = process.env,
  root = REPO_ROOT,
  home = homedir(),
  systemPaths = SYSTEM_CHROMIUM,
} = {}) {
  if (!env.PANTIN_CHROMIUM) {
    const saved = readEnvFile(root)?.chromium;
    if (typeof saved === 'string' && isExecutableFile(saved)) return saved;
  }
  const found = searchChromium({ env, home, systemPaths });
  if (found) return found.path;
  const pw = playwrightCacheDir(env, home);
  throw new Error(`no Chromium found (looked at $PANTIN_CHROMIUM, ${systemPaths.join(', ')}, ${pw}); ${CHROMIUM_FIX}`);
}

/** "156.0.8078.149" from `chromium --version`, or null when it does not answer. */
export function chromiumVersion(path) {
  const r = capture(path, ['--version'], { timeout: 20_000 });
  const m = /(\d+\.\d+\.\d+\.\d+)/.exec(r.stdout);
  return r.ok && m ? m[1] : null;
}

if (process.argv[1] && import.meta.url === pathToFileURL(resolve(process.argv[1])).href) {
  try {
    console.log(findChromium());
  } catch (e) {
    console.error(`find-chromium: ${e.message}`);
    process.exit(1);
  }
}
