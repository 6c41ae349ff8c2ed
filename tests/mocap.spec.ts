// Chapter mocap in the browser: the library clip, FK in WASM against the native CLI, local
// files parsed in the worker (file picker and the automation API), malformed files keeping the
// previous clip, export and re-import, unit overrides.
import { execFileSync } from 'node:child_process';
import { existsSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { test, expect, load, openPaused, noErrors } from './fixtures';

const ROOT = fileURLToPath(new URL('..', import.meta.url));
const CORPUS = join(process.env.PANTIN_SHARED ?? join(ROOT, '..', 'shared'), 'data', 'mocap');
const MALFORMED = 'alderson_kick_singleline_TESTONLY.bvh';

function native(args: string[]) {
  const exes = ['release', 'debug'].map((p) => join(ROOT, 'target', p, 'pantin')).filter((e) => existsSync(e));
  if (!exes.length) throw new Error('native CLI target/debug/pantin is missing: run cargo build --bin pantin');
  const exe = exes.sort((a, b) => statSync(b).mtimeMs - statSync(a).mtimeMs)[0]!;
  return JSON.parse(execFileSync(exe, args, { encoding: 'utf8', maxBuffer: 64 << 20 }));
}

function corpus(name: string): string {
  const p = join(CORPUS, name);
  if (!existsSync(p)) throw new Error(`BVH corpus file ${p} not found (set PANTIN_SHARED)`);
  return readFileSync(p, 'utf8');
}

type Info = {
  name: string;
  source: string;
  licence: string;
  frames: number;
  frameTime: number;
  unit: string;
  up: string;
  scale: number;
  names: string[];
  warnings: string[];
};
const info = (page: import('@playwright/test').Page) =>
  page.evaluate(() => window.pantin.call('info')) as Promise<Info>;

test('the library walk plays, is drawn, and its WASM FK equals the native FK', async ({ page, watch }) => {
  await load(page, './?demo=mocap');
  await openPaused(page, 'mocap', { clip: 'walk' });
  const i = await info(page);
  expect(i.frames).toBe(39);
  expect(i.licence).toBe('zlib (pybullet)');
  expect(i.source).toContain('pybullet');
  expect([i.unit, i.up]).toEqual(['m', 'Y']);
  await expect(page.locator('.mocap-panel')).toContainText('zlib (pybullet)');
  const lib = (await page.evaluate(() => window.pantin.call('library'))) as { name: string }[];
  expect(lib.map((c) => c.name)).toEqual(
    expect.arrayContaining([
      'walk',
      'run',
      'jump',
      'roll',
      'getup_faceup',
      'getup_facedown',
      'kick',
      'punch',
      'cartwheel',
      'backflip',
    ]),
  );

  // playback: 60 steps of 1/60 s at speed 1 is one second
  await page.evaluate(() => window.pantin.step(60));
  const st = await page.evaluate(() => window.pantin.state());
  expect(st.t as number).toBeCloseTo(1, 9);
  const world = Array.from(st.world as Float32Array);
  expect(world.every(Number.isFinite)).toBe(true);
  expect(world[1]!).toBeGreaterThan(0.7); // root (pelvis) height of the walk, m
  expect(world[1]!).toBeLessThan(1.0);
  const px = await page.evaluate(() => window.pantin.pixels());
  expect(px.nonBackground).toBeGreaterThan(0.1); // fraction of pixels that are not background

  // WASM vs native FK, every 5th frame (f32 in the page: 1e-5 m)
  const nat = native(['mocap', 'fk', join(ROOT, 'web/public/motions/walk.bvh'), '--stride', '5']);
  const npts = nat.joints + nat.end_sites;
  for (const [k, f] of (nat.frames as number[]).entries()) {
    const w = (await page.evaluate((f) => window.pantin.call('frameWorld', f), f)) as Float32Array;
    for (let p = 0; p < 3 * npts; p++) expect(Math.abs(w[p]! - nat.positions[3 * npts * k + p])).toBeLessThan(1e-5);
  }
  noErrors(watch);
});

test('a local file parses in the worker; a malformed one shows its line and keeps the previous clip', async ({
  page,
  watch,
}) => {
  await load(page, './?demo=mocap');
  await openPaused(page, 'mocap', { clip: 'run' });
  const walk = corpus('cmu_02_01_walk.bvh');
  expect(await page.evaluate((t) => window.pantin.call('loadFileText', t, 'cmu_02_01_walk.bvh'), walk)).toBe(true);
  let i = await info(page);
  expect(i.frames).toBe(343);
  expect([i.unit, i.up]).toEqual(['cmu', 'Y']);
  expect(i.names).toHaveLength(31);
  // same world pose as the main-thread parser of the same text
  const a = (await page.evaluate(() => window.pantin.call('frameWorld', 100))) as Float32Array;
  expect(await page.evaluate((t) => window.pantin.call('loadText', t, 'cmu_02_01_walk.bvh'), walk)).toBe(true);
  const b = (await page.evaluate(() => window.pantin.call('frameWorld', 100))) as Float32Array;
  expect(Array.from(a)).toEqual(Array.from(b));

  // malformed: in the worker and on the main thread, the message names line 35, the clip stays
  const bad = corpus(MALFORMED);
  expect(await page.evaluate((t) => window.pantin.call('loadFileText', t, 'bad.bvh'), bad)).toBe(false);
  expect(await page.evaluate(() => window.pantin.call('error'))).toContain('line 35, column 1');
  expect(await page.evaluate((t) => window.pantin.call('loadText', t, 'bad.bvh'), bad)).toBe(false);
  await expect(page.locator('.mocap-panel')).toContainText('line 35');
  i = await info(page);
  expect(i.frames).toBe(343);

  // the file picker path, with a file that has a warning (one extra data line)
  await page.locator('.mocap-panel input[type=file]').setInputFiles({
    name: 'boxing.bvh',
    mimeType: 'text/plain',
    buffer: Buffer.from(corpus('assimp_Boxing_Toes_fall.bvh')),
  });
  await expect.poll(async () => (await info(page)).frames).toBe(3069);
  i = await info(page);
  expect(i.warnings.join(' ')).toContain('ignored');
  expect(i.unit).toBe('cm');
  noErrors(watch);
});

test('export of a frame range reads back with the same poses; units can be overridden', async ({ page, watch }) => {
  await load(page, './?demo=mocap');
  await openPaused(page, 'mocap', { clip: 'jump' });
  const before = (await page.evaluate(() => window.pantin.call('frameWorld', 12))) as Float32Array;
  const text = (await page.evaluate(() => window.pantin.call('export', 10, 30))) as string;
  expect(text.startsWith('HIERARCHY')).toBe(true);
  expect(text).toContain('Frames: 20');
  expect(await page.evaluate((t) => window.pantin.call('loadText', t, 'part.bvh'), text)).toBe(true);
  expect((await info(page)).frames).toBe(20);
  const after = (await page.evaluate(() => window.pantin.call('frameWorld', 2))) as Float32Array;
  expect(Array.from(after)).toEqual(Array.from(before));
  // an empty selection is refused
  await expect(page.evaluate(() => window.pantin.call('export', 5, 5))).rejects.toThrow(/empty/);

  // Z-up file: detected and turned Y-up; forcing Y-up leaves the height along Z
  const z = corpus('animdrawings_fair1_jumping.bvh');
  expect(await page.evaluate((t) => window.pantin.call('loadText', t, 'z.bvh'), z)).toBe(true);
  expect((await info(page)).up).toBe('Z');
  const yHeight = async () => {
    const w = (await page.evaluate(() => window.pantin.state().world)) as Float32Array;
    const n = (await page.evaluate(() => window.pantin.state().joints)) as number;
    let lo = Infinity,
      hi = -Infinity;
    for (let j = 0; j < n; j++) {
      lo = Math.min(lo, w[3 * j + 1]!);
      hi = Math.max(hi, w[3 * j + 1]!);
    }
    return hi - lo;
  };
  const hz = await yHeight();
  expect(hz).toBeGreaterThan(0.8);
  await page.evaluate(() => window.pantin.set('up', 'Y'));
  expect(await yHeight()).toBeLessThan(0.5 * hz);
  await page.evaluate(() => window.pantin.set('unit', 'cm'));
  expect((await info(page)).scale).toBe(0.01);
  noErrors(watch);
});

test('a 100 MB file streams through the worker with progress while the page stays responsive', async ({
  page,
  watch,
}, testInfo) => {
  // ~100 MB: the CMU walk's header and its 343 frames repeated, with the Frames: line to match
  const src = corpus('cmu_02_01_walk.bvh');
  const m = /Frames:\s*\d+\s*\r?\nFrame Time:[^\n]*\n/.exec(src);
  if (!m) throw new Error('cmu_02_01_walk.bvh has no Frames: / Frame Time: lines');
  const head = src.slice(0, m.index);
  const body = Buffer.from(src.slice(m.index + m[0].length).replace(/\s+$/, '') + '\n');
  const repeats = Math.ceil(100e6 / body.length);
  const framesPer = body
    .toString()
    .split('\n')
    .filter((l) => l.trim()).length;
  const frames = repeats * framesPer;
  const file = testInfo.outputPath('huge.bvh');
  writeFileSync(
    file,
    Buffer.concat([Buffer.from(`${head}Frames: ${frames}\nFrame Time: 0.008333\n`), ...Array(repeats).fill(body)]),
  );
  const bytes = statSync(file).size;
  expect(bytes).toBeGreaterThan(100e6);

  await load(page, './?demo=mocap');
  await openPaused(page, 'mocap', { clip: 'walk' });
  // no drawing (SwiftShader draws on the CPU, ~5 frames per second here): animation frames then
  // come at the display rate unless the main thread is busy, so their gaps measure its blocking
  await page.evaluate(() => window.pantin.rendering(false));
  // every animation frame records its time and what the progress bar and status line show
  await page.evaluate(() => {
    const w = window as unknown as { ticks: { t: number; p: number | null; s: string }[]; stopTicks: boolean };
    w.ticks = [];
    w.stopTicks = false;
    const bar = document.querySelector('.mocap-panel progress') as HTMLProgressElement;
    const st = document.querySelector('.mocap-panel [data-k="status"]') as HTMLElement;
    const tick = () => {
      w.ticks.push({ t: performance.now(), p: bar.hidden ? null : bar.value, s: st.textContent ?? '' });
      if (!w.stopTicks) requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
  const t0 = await page.evaluate(() => performance.now());
  await page.locator('.mocap-panel input[type=file]').setInputFiles(file);
  await expect.poll(async () => (await info(page)).frames, { timeout: 90_000 }).toBe(frames);
  const all = await page.evaluate(() => {
    const w = window as unknown as { ticks: { t: number; p: number | null; s: string }[]; stopTicks: boolean };
    w.stopTicks = true;
    return w.ticks;
  });
  // the load, as the page showed it: from the first frame with the progress bar to the first
  // frame without it after that
  const first = all.findIndex((k) => k.t >= t0 && k.p !== null);
  const end = all.findIndex((k, i) => i > first && k.p === null);
  expect(first, 'a frame showed the progress bar').toBeGreaterThanOrEqual(0);
  expect(end, 'a frame after the load hid the progress bar').toBeGreaterThan(first);
  const ticks = all.slice(first, end + 1);

  // progress: the bar was shown with many intermediate values, while reading (MB counted in the
  // status line) and while building the clip
  const shown = new Set(ticks.map((k) => k.p).filter((p): p is number => p !== null && p > 0 && p < 1));
  expect(shown.size, 'distinct progress values seen in animation frames').toBeGreaterThanOrEqual(10);
  expect(ticks.some((k) => k.s.includes(`/ ${(bytes / 1e6).toFixed(1)} MB`) && k.p! > 0 && k.p! < 1)).toBe(true);
  expect(ticks.some((k) => k.s.includes(`/ ${frames} frames`))).toBe(true);
  // the main thread stayed responsive: with drawing off, animation frames come at the display
  // rate (60 Hz) unless the main thread is busy. Measured here: ~45 per second, longest gap
  // ~120 ms (the values' check); 24 per second and 307 ms with the 2 cores at load 13. The bounds
  // leave room for a loaded machine, and a parse on the main thread (> 2 s for 100 MB) or
  // building the clip in one go (~0.6 s) would break them.
  const secs = (ticks.at(-1)!.t - ticks[0]!.t) / 1000;
  const maxGap = Math.max(...ticks.slice(1).map((k, i) => k.t - ticks[i]!.t));
  const note = `${(bytes / 1e6).toFixed(1)} MB, ${frames} frames loaded in ${secs.toFixed(1)} s, ${(ticks.length / secs).toFixed(0)} animation frames per second, longest gap ${maxGap.toFixed(0)} ms, ${shown.size} progress values`;
  testInfo.annotations.push({ type: 'numbers', description: note });
  console.log(note);
  expect(ticks.length / secs, 'animation frames per second during the load').toBeGreaterThanOrEqual(10);
  expect(maxGap, 'longest gap between animation frames during the load, ms').toBeLessThan(500);

  const i = await info(page);
  expect(i.names).toHaveLength(31);
  expect(await page.locator('.mocap-panel progress').isHidden()).toBe(true);
  // the repeats are exact copies: the last frame is the walk's last frame
  const world = (f: number) => page.evaluate((f) => window.pantin.call('frameWorld', f), f) as Promise<Float32Array>;
  const last = Array.from(await world(frames - 1));
  expect(last.every(Number.isFinite)).toBe(true);
  expect(last).toEqual(Array.from(await world(framesPer - 1)));
  noErrors(watch);
});

test('NaN in the motion is reported with its line, frame and joint, and the previous clip is kept', async ({
  page,
  watch,
}) => {
  await load(page, './?demo=mocap');
  await openPaused(page, 'mocap', { clip: 'jump' });
  const before = await info(page);
  const src = corpus('cmu_02_01_walk.bvh');
  const lines = src.split('\n');
  // the joint of each channel, from the header
  const owner: string[] = [];
  let joint = '';
  for (const l of lines) {
    const t = l.trim().split(/\s+/);
    if (t[0] === 'ROOT' || t[0] === 'JOINT') joint = t.slice(1).join(' ');
    if (t[0] === 'CHANNELS') for (let k = 0; k < Number(t[1]); k++) owner.push(`${joint} ${t[2 + k]}`);
    if (t[0] === 'MOTION') break;
  }
  const first = lines.findIndex((l) => l.startsWith('Frame Time')) + 1; // 0-based index of frame 0's line
  const frame = 100;
  const channel = 40;
  const values = lines[first + frame]!.trim().split(/\s+/);
  expect(values).toHaveLength(owner.length);
  values[channel] = 'nan';
  lines[first + frame] = values.join(' ');
  const bad = lines.join('\n');
  const [name, ch] = owner[channel]!.split(' ');
  const expectMessage = (m: string) => {
    expect(m).toContain(`line ${first + frame + 1},`);
    expect(m).toContain(`frame ${frame}`);
    expect(m).toContain(`joint '${name}'`);
    expect(m).toContain(ch!);
  };
  // main thread and worker (the file picker's path) alike
  expect(await page.evaluate((t) => window.pantin.call('loadText', t, 'nan.bvh'), bad)).toBe(false);
  expectMessage((await page.evaluate(() => window.pantin.call('error'))) as string);
  await page
    .locator('.mocap-panel input[type=file]')
    .setInputFiles({ name: 'nan.bvh', mimeType: 'text/plain', buffer: Buffer.from(bad) });
  await expect(page.locator('.mocap-panel [data-k="status"]')).toContainText(`frame ${frame}`);
  expectMessage(await page.locator('.mocap-panel [data-k="status"]').innerText());
  await expect(page.locator('.mocap-panel [data-k="status"]')).toContainText(
    /previous clip is kept|clip précédent est conservé/,
  );
  expect(await info(page)).toEqual(before);
  // and the state that plays is still finite
  await page.evaluate(() => window.pantin.step(10));
  expect(
    Array.from((await page.evaluate(() => window.pantin.state().world)) as Float32Array).every(Number.isFinite),
  ).toBe(true);
  noErrors(watch);
});
