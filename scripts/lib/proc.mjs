// Small process helpers shared by the set-up and build scripts (Node stdlib only).
import { spawnSync } from 'node:child_process';
import { accessSync, constants, statSync } from 'node:fs';
import { delimiter, join } from 'node:path';

/**
 * Runs a command and captures its output (for quick probes such as `--version`).
 * Never throws: a missing program gives `{ ok: false, missing: true }`.
 * @returns {{ ok: boolean, code: number|null, stdout: string, stderr: string, missing: boolean }}
 */
export function capture(cmd, args = [], opts = {}) {
  const r = spawnSync(cmd, args, { encoding: 'utf8', maxBuffer: 64 * 1024 * 1024, ...opts });
  const missing = r.error?.code === 'ENOENT';
  return {
    ok: !r.error && r.status === 0,
    code: r.status,
    stdout: r.stdout ?? '',
    stderr: r.stderr ?? (r.error ? String(r.error.message) : ''),
    missing,
  };
}

/**
 * Runs a command with its output streamed to this terminal (for installs that take minutes).
 * @returns {number} the exit status (127 when the program is missing, 128+n for signal n).
 */
export function stream(cmd, args = [], opts = {}) {
  const r = spawnSync(cmd, args, { stdio: 'inherit', ...opts });
  if (r.error) {
    process.stderr.write(`  could not run ${cmd}: ${r.error.message}\n`);
    return r.error.code === 'ENOENT' ? 127 : 1;
  }
  if (r.signal) return 128 + (signalNumber(r.signal) ?? 1);
  return r.status ?? 1;
}

function signalNumber(name) {
  return { SIGHUP: 1, SIGINT: 2, SIGQUIT: 3, SIGKILL: 9, SIGTERM: 15 }[name];
}

/** True when `path` is a regular file (or a link to one) that this user may execute. */
export function isExecutableFile(path) {
  try {
    if (!statSync(path).isFile()) return false;
    accessSync(path, constants.X_OK);
    return true;
  } catch {
    return false;
  }
}

/** The first executable called `name` on `env.PATH`, or null. */
export function which(name, env = process.env) {
  for (const dir of (env.PATH ?? '').split(delimiter)) {
    if (!dir) continue;
    const p = join(dir, name);
    if (isExecutableFile(p)) return p;
  }
  return null;
}

/** "0.4s", "12s", "3m05s": a duration in milliseconds for people. */
export function formatDuration(ms) {
  if (ms < 10_000) return `${(ms / 1000).toFixed(1)}s`;
  const s = Math.round(ms / 1000);
  if (s < 60) return `${s}s`;
  return `${Math.floor(s / 60)}m${String(s % 60).padStart(2, '0')}s`;
}

/** Parses "1.2.3" (leading "v" and trailing text allowed) into [1, 2, 3], or null. */
export function parseVersion(text) {
  const m = /(\d+)\.(\d+)(?:\.(\d+))?/.exec(text ?? '');
  return m ? [Number(m[1]), Number(m[2]), Number(m[3] ?? 0)] : null;
}

/** True when version `v` (as from parseVersion) is at least `min`. */
export function versionAtLeast(v, min) {
  for (let i = 0; i < 3; i++) {
    if ((v[i] ?? 0) !== (min[i] ?? 0)) return (v[i] ?? 0) > (min[i] ?? 0);
  }
  return true;
}
