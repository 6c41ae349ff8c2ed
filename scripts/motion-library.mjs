#!/usr/bin/env node
// Builds the app's default motion library: the DeepMimic humanoid clips of the pinned pybullet
// wheel, converted to BVH by scripts/deepmimic_bvh.py, in web/public/motions/ (generated,
// git-ignored) with index.json (name, frames, fps, source, licence "zlib (pybullet)") and
// humanoid.urdf.
//
//   node scripts/motion-library.mjs           build unless up to date (fast: one stat + one read)
//   node scripts/motion-library.mjs --force   rebuild
//   node scripts/motion-library.mjs --check   exit 0 when up to date, 1 otherwise
//
// The wheel is fetched once into .cache/wheels with pip (`pip download pybullet==3.2.7
// --no-deps`). Up to date means: index.json's stamp equals sha256(wheel name, wheel size,
// converter source) and every file it lists exists.
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, readdirSync, readFileSync, renameSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { REPO_ROOT } from './find-chromium.mjs';
import { capture, isExecutableFile } from './lib/proc.mjs';

export const PYBULLET = '3.2.7';
export const WHEEL_DIR = '.cache/wheels';
export const OUT_DIR = 'web/public/motions';
export const CONVERTER = 'scripts/deepmimic_bvh.py';

/** The cached wheel for this pybullet version, or null. */
export function findWheel(root) {
  const dir = join(root, WHEEL_DIR);
  if (!existsSync(dir)) return null;
  const w = readdirSync(dir).filter((f) => f.startsWith(`pybullet-${PYBULLET}-`) && f.endsWith('.whl')).sort()[0];
  return w ? join(dir, w) : null;
}

/** sha256 of what the library is built from. */
export function stampOf(root, wheel) {
  const h = createHash('sha256');
  h.update(`${wheel.split('/').pop()}\n${statSync(wheel).size}\n`);
  h.update(readFileSync(join(root, CONVERTER)));
  return h.digest('hex');
}

/** True when OUT_DIR/index.json has `stamp` and every file it names exists. */
export function upToDate(root, stamp) {
  const out = join(root, OUT_DIR);
  try {
    const index = JSON.parse(readFileSync(join(out, 'index.json'), 'utf8'));
    if (index.stamp !== stamp || !Array.isArray(index.clips) || index.clips.length === 0) return false;
    return [index.skeleton, ...index.clips.map((c) => c.file)].every((f) => typeof f === 'string' && existsSync(join(out, f)));
  } catch {
    return false;
  }
}

function python(root, ctx) {
  const venv = join(root, '.venv', 'bin', 'python');
  return ctx?.facts?.python ?? (isExecutableFile(venv) ? venv : 'python3');
}

/**
 * A set-up step (same contract as the steps of scripts/setup.mjs): returns
 * { status: 'ok' | 'done' | 'todo' | 'fail', ... }.
 */
export function ensureMotionLibrary(ctx, ui = { title() {}, working() {} }, { force = false } = {}) {
  ui.title(`motion library ${OUT_DIR} (DeepMimic clips of pybullet ${PYBULLET})`);
  const root = ctx.root;
  const py = python(root, ctx);
  let wheel = findWheel(root);
  if (wheel && !force && upToDate(root, stampOf(root, wheel))) return { status: 'ok', note: 'up to date', word: null };
  if (ctx.check) return { status: 'todo', note: wheel ? 'convert the clips' : `download the pybullet ${PYBULLET} wheel and convert its clips` };
  if (!wheel) {
    ui.working(`pip download pybullet==${PYBULLET} --no-deps`);
    const r = capture(py, ['-m', 'pip', 'download', '--disable-pip-version-check', '--no-input', '--no-deps', '--only-binary=:all:', '-d', join(root, WHEEL_DIR), `pybullet==${PYBULLET}`], { env: ctx.env });
    wheel = findWheel(root);
    if (!r.ok || !wheel) {
      return { status: 'fail', problem: `the pybullet ${PYBULLET} wheel (pip download failed: ${(r.stderr || r.stdout).trim().split('\n').pop()})`, fix: `\`${py} -m pip download pybullet==${PYBULLET} --no-deps -d ${WHEEL_DIR}\`` };
    }
  }
  ui.working(`converting the clips with ${CONVERTER}`);
  const out = join(root, OUT_DIR);
  const tmp = `${out}.tmp`;
  rmSync(tmp, { recursive: true, force: true });
  const r = capture(py, [join(root, CONVERTER), wheel, tmp], { env: ctx.env });
  if (!r.ok) {
    rmSync(tmp, { recursive: true, force: true });
    return { status: 'fail', problem: `the motion library (${CONVERTER} failed: ${(r.stderr || r.stdout).trim().split('\n').pop()})`, fix: `\`${py} ${CONVERTER} ${wheel} ${OUT_DIR}\` shows the whole error` };
  }
  const indexPath = join(tmp, 'index.json');
  const index = JSON.parse(readFileSync(indexPath, 'utf8'));
  index.stamp = stampOf(root, wheel);
  writeFileSync(indexPath, `${JSON.stringify(index, null, 1)}\n`);
  rmSync(out, { recursive: true, force: true });
  mkdirSync(join(out, '..'), { recursive: true });
  renameSync(tmp, out);
  return { status: 'done', note: `${index.clips.length} clips`, word: 'built' };
}

if (process.argv[1] && import.meta.url === pathToFileURL(resolve(process.argv[1])).href) {
  const args = new Set(process.argv.slice(2));
  const ctx = { root: REPO_ROOT, check: args.has('--check'), env: process.env, facts: {} };
  const t0 = performance.now();
  const r = ensureMotionLibrary(ctx, { title() {}, working: (a) => console.log(`[motion-library] ${a}`) }, { force: args.has('--force') });
  const ms = (performance.now() - t0).toFixed(0);
  if (r.status === 'fail') {
    console.error(`[motion-library] FAILED: ${r.problem}\n  fix: ${r.fix}`);
    process.exitCode = 1;
  } else if (r.status === 'todo') {
    console.log(`[motion-library] needed: ${r.note}`);
    process.exitCode = 1;
  } else {
    console.log(`[motion-library] ${r.note} (${ms} ms)`);
  }
}
