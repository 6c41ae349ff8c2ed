// Chapter pd_tracking in the browser: the ragdoll tracks the walk within the stated bound at
// the default gains (hand of god), the page draws, WASM gives the native CLI's trajectory
// (same hash), explicit PD past its dt limit is caught and explained, URL values are clamped.
import { execFileSync } from 'node:child_process';
import { existsSync, readFileSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { test, expect, load, openPaused, noErrors } from './fixtures';

const ROOT = fileURLToPath(new URL('..', import.meta.url));
const WALK = join(ROOT, 'web', 'public', 'motions', 'walk.bvh');
const RUN = join(ROOT, 'web', 'public', 'motions', 'run.bvh');
/** The bound of core-rs/tests/pd_track.rs on the mean joint-angle error of the walk (degrees). */
const BOUND_DEG = 5;

function pantinCli(args: string[]): Record<string, unknown> {
  const exes = ['debug', 'release'].map((p) => join(ROOT, 'target', p, 'pantin')).filter(existsSync);
  if (!exes.length) throw new Error('native CLI target/debug/pantin is missing: run cargo build --bin pantin');
  const exe = exes.sort((a, b) => statSync(b).mtimeMs - statSync(a).mtimeMs)[0]!;
  return JSON.parse(execFileSync(exe, args, { encoding: 'utf8', maxBuffer: 64 << 20 }));
}

type Summary = {
  mean_error_deg: number;
  steps: number;
  hash: string;
  exploded: string | null;
  root_height_min: number;
  groups: Record<string, { mean_deg: number }>;
};

test('the default scene tracks the walk within the bound, draws, and plots per-group errors', async ({
  page,
  watch,
}) => {
  await load(page, './?demo=pd_tracking');
  await openPaused(page, 'pd_tracking', {});
  const steps = await page.evaluate(() => Math.round(2 / window.pantin.dt()));
  await page.evaluate((n) => window.pantin.step(n), steps);
  expect(await page.evaluate(() => window.pantin.exploded())).toBeNull();
  const s = (await page.evaluate(() => window.pantin.call('summary'))) as Summary;
  expect(s.steps).toBe(steps);
  expect(s.mean_error_deg).toBeGreaterThan(0);
  expect(s.mean_error_deg).toBeLessThan(BOUND_DEG);
  const groups = (await page.evaluate(() => window.pantin.call('groups'))) as string[];
  expect(groups).toEqual(expect.arrayContaining(['hips', 'knees', 'ankles', 'spine', 'neck', 'shoulders', 'elbows']));
  const st = await page.evaluate(() => window.pantin.state());
  const errs = Array.from(st.errorsMean as Float64Array);
  for (const [i, g] of ['hips', 'knees', 'ankles', 'spine', 'neck', 'shoulders', 'elbows'].entries()) {
    expect(errs[i], g).toBeGreaterThanOrEqual(0);
    expect(errs[i], g).toBeLessThan(3 * BOUND_DEG);
  }
  const px = await page.evaluate(() => window.pantin.pixels());
  expect(px.distinctColors).toBeGreaterThan(20);
  expect(px.nonBackground).toBeGreaterThan(0.2);
  await page.screenshot({ path: join(ROOT, 'test-results', 'pd_tracking.png') });
  noErrors(watch);
});

for (const [mode, root] of [
  ['explicit', 'hand_of_god'],
  ['motors', 'physical'],
] as const) {
  test(`WASM run equals the native CLI's (${mode}, ${root})`, async ({ page, watch }) => {
    await load(page, './?demo=pd_tracking');
    await openPaused(page, 'pd_tracking', { mode, root, dt: mode === 'explicit' ? 1 / 600 : 1 / 60, kp_knees: 2 });
    const web = await page.evaluate(async () => {
      window.pantin.step(300);
      return {
        summary: (await window.pantin.call('summary')) as Summary,
        params: (await window.pantin.call('coreParams')) as Record<string, number>,
      };
    });
    const native = pantinCli([
      'pd_tracking',
      'track',
      '--bvh',
      WALK,
      '--steps',
      '300',
      '--params',
      JSON.stringify(web.params),
    ]) as unknown as Summary;
    expect(native.steps).toBe(300);
    expect(web.summary.hash).toBe(native.hash);
    expect(web.summary.mean_error_deg).toBe(native.mean_error_deg);
    noErrors(watch);
  });
}

test('explicit PD at a large dt blows up: paused, explained with kd, dt and the limit; motors hold', async ({
  page,
  watch,
}) => {
  await load(page, './?demo=pd_tracking');
  await openPaused(page, 'pd_tracking', {
    mode: 'explicit',
    dt: 1 / 60,
    kp_ankles: 100,
    kd_ankles: 100,
    tau_ankles: 100,
  });
  await page.evaluate(() => window.pantin.step(120));
  const why = await page.evaluate(() => window.pantin.exploded());
  expect(why).toMatch(/kd/);
  expect(why).toMatch(/dt/);
  expect(why).toMatch(/4\/\(kd\/I/);
  await expect(page.locator('#pantin-explosion')).toBeVisible();
  expect(await page.evaluate(() => window.pantin.step(1))).toBe(0);
  // reset, then the same gains and dt with rapier's motors stay finite
  await page.evaluate(() => window.pantin.set('mode', 'motors'));
  await page.evaluate(() => window.pantin.reset());
  expect(await page.evaluate(() => window.pantin.step(120))).toBe(120);
  expect(await page.evaluate(() => window.pantin.exploded())).toBeNull();
  noErrors(watch);
});

test('URL values are clamped and reported', async ({ page, watch }) => {
  await load(page, './?demo=pd_tracking&dt=5&kp_hips=1e6&mode=bogus&root=physical');
  const p = await page.evaluate(() => window.pantin.params());
  expect(p.dt).toBeCloseTo(1 / 20, 12);
  expect(p.kp_hips).toBe(100);
  expect(p.mode).toBe('explicit');
  expect(p.root).toBe('physical');
  const notices = (await page.evaluate(() => window.pantin.notices())).join(' ');
  expect(notices).toMatch(/dt/);
  expect(notices).toMatch(/kp_hips/);
  expect(notices).toMatch(/mode/);
  noErrors(watch);
});

test('a local BVH from the file picker is tracked; a malformed one names its line and keeps the clip', async ({
  page,
  watch,
}) => {
  await load(page, './?demo=pd_tracking');
  await openPaused(page, 'pd_tracking', {});
  const input = page.locator('.pd-panel input[type=file]');
  const run = readFileSync(RUN, 'utf8');
  await input.setInputFiles({ name: 'my_run.bvh', mimeType: 'text/plain', buffer: Buffer.from(run) });
  await expect.poll(() => page.evaluate(() => window.pantin.call('clip'))).toMatchObject({ name: 'my_run.bvh' });
  expect(await page.evaluate(() => window.pantin.call('clipText'))).toBe(run);
  await expect(page.locator('.pd-panel')).toContainText('my_run.bvh');
  // the ragdoll now tracks that file: the same trajectory as the native CLI on it
  const web = await page.evaluate(async () => {
    window.pantin.step(120);
    return {
      summary: (await window.pantin.call('summary')) as Summary,
      params: (await window.pantin.call('coreParams')) as Record<string, number>,
    };
  });
  const native = pantinCli([
    'pd_tracking',
    'track',
    '--bvh',
    RUN,
    '--steps',
    '120',
    '--params',
    JSON.stringify(web.params),
  ]) as unknown as Summary;
  expect(web.summary.steps).toBe(120);
  expect(web.summary.exploded).toBeNull();
  expect(web.summary.hash).toBe(native.hash);

  // a bad number in the motion: the message names its line, the run clip stays
  const lines = run.split('\n');
  const first = lines.findIndex((l) => l.startsWith('Frame Time')) + 1; // 0-based index of frame 0's line
  const values = lines[first + 3]!.trim().split(/\s+/);
  values[2] = '1.5x';
  lines[first + 3] = values.join(' ');
  await input.setInputFiles({ name: 'bad.bvh', mimeType: 'text/plain', buffer: Buffer.from(lines.join('\n')) });
  const line = `line ${first + 4},`;
  await expect.poll(() => page.evaluate(() => window.pantin.call('error'))).toContain(line);
  expect(await page.evaluate(() => window.pantin.call('error'))).toContain('bad.bvh');
  await expect(page.locator('.pd-panel')).toContainText(line);
  expect(await page.evaluate(() => window.pantin.call('clip'))).toMatchObject({ name: 'my_run.bvh' });
  expect(await page.evaluate(() => window.pantin.call('clipText'))).toBe(run);
  expect(await page.evaluate(() => window.pantin.step(10))).toBe(10);
  noErrors(watch);
});
