// Chapter articulated in the browser: the default methods run side by side and fill the plots,
// WASM gives the native CLI's state for each of the five methods (same hash), ball chains, trees
// and a clip's skeleton run, Baraff's joints drift apart without stabilisation and not with it, a run
// that fails stops alone with its message, a method far too slow for the live view is suspended
// at its first step, URL values are clamped, the cost against n is
// measured with its log-log slopes, and a student's own BVH becomes the skeleton (the native
// CLI's state on it) while a malformed one names its line and the previous lab runs on.
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import type { Page } from '@playwright/test';
import { test, expect, load, openPaused, noErrors, pantinCli } from './fixtures';

const ROOT = fileURLToPath(new URL('..', import.meta.url));
const METHODS = ['aba', 'baraff', 'crba', 'rapier-multibody', 'rapier-impulse'];
const CORPUS = join(process.env.PANTIN_SHARED ?? join(ROOT, '..', 'shared'), 'data', 'mocap');
/** A small CMU clip of the corpus (93 kB, 31 joints, 125 frames; MANIFEST.txt). */
const STUDENT_BVH = join(CORPUS, 'cmu3dsmax_jumping_jacks_30fps.bvh');

function corpus(path: string): string {
  if (!existsSync(path)) throw new Error(`BVH corpus file ${path} not found (set PANTIN_SHARED)`);
  return readFileSync(path, 'utf8');
}

interface Readout {
  method: string;
  energy: number;
  energyDrift: number;
  drift: number;
  maxDrift: number;
  steps: number;
  time: number;
  failed: string;
  msPerStep: number;
}

const readouts = (page: Page) => page.evaluate(() => window.pantin.call('readouts')) as Promise<Readout[]>;

/** Every run is still going after `steps` steps, with a finite energy error. */
async function expectAllRunning(page: Page, steps: number) {
  for (const r of await readouts(page)) {
    expect(r.failed, r.method).toBe('');
    expect(r.steps, r.method).toBe(steps);
    expect(Number.isFinite(r.energyDrift), r.method).toBe(true);
  }
}

interface Info {
  label: string;
  bodies: number;
  nv: number;
  buildError: string;
  file: string | null;
}
const info = (page: Page) => page.evaluate(() => window.pantin.call('info')) as Promise<Info>;

test('the default methods run side by side, fill the plots and draw, in both languages', async ({ page, watch }) => {
  await load(page, './?demo=articulated');
  await openPaused(page, 'articulated');
  expect(await page.evaluate(() => window.pantin.call('methods'))).toEqual([
    'aba',
    'baraff',
    'crba',
    'rapier-multibody',
  ]);
  expect(await page.evaluate(() => window.pantin.step(300))).toBe(300);
  const rs = await readouts(page);
  for (const r of rs) {
    expect(r.failed, r.method).toBe('');
    expect(r.steps, r.method).toBe(300);
    expect(r.time, r.method).toBeCloseTo(0.3, 9);
    expect(Number.isFinite(r.energy) && Math.abs(r.energyDrift) < 0.05, `${r.method}: ${r.energyDrift}`).toBe(true);
    expect(r.msPerStep, r.method).toBeGreaterThanOrEqual(0);
  }
  // the reduced methods cannot drift; Baraff's maximal coordinates do, a little
  for (const m of ['aba', 'crba', 'rapier-multibody']) expect(rs.find((r) => r.method === m)!.maxDrift, m).toBe(0);
  expect(rs.find((r) => r.method === 'baraff')!.maxDrift).toBeGreaterThan(0);
  const pts = (await page.evaluate(() => window.pantin.call('plotPoints'))) as Record<string, Record<string, number>>;
  for (const plot of ['energy', 'drift', 'ms'])
    for (const m of ['aba', 'baraff', 'crba', 'rapier-multibody'])
      expect(pts[plot]![m], `${plot} plot, ${m}`).toBeGreaterThan(10);
  expect(pts.energy!['rapier-impulse']).toBe(0);
  await expect(page.locator('.articulated-panel tr[data-method=baraff]')).toBeVisible();
  await expect(page.locator('.articulated-legend [data-method=crba]')).toBeVisible();
  const px = await page.evaluate(() => window.pantin.pixels());
  expect(px.distinctColors).toBeGreaterThan(20);
  // the explanation carries the papers' equations (KaTeX)
  expect(await page.locator('.explanation .katex').count()).toBeGreaterThan(20);
  await page.screenshot({ path: join(ROOT, 'test-results', 'articulated.png') });
  await page.evaluate(() => window.pantin.lang('fr'));
  await page.evaluate(() => window.pantin.ready());
  await expect(page.locator('.articulated-panel th').first()).toHaveText('méthode');
  await expect(page.locator('.articulated-legend')).toContainText('Baraff (multiplicateurs)');
  await expect(page.locator('.explanation')).toContainText('Featherstone');
  noErrors(watch);
});

test('WASM equals the native CLI bit for bit for each of the five methods', async ({ page, watch }) => {
  await load(page, './?demo=articulated&rapier_impulse=true');
  await openPaused(page, 'articulated', { rapier_impulse: true });
  expect(await page.evaluate(() => window.pantin.call('methods'))).toEqual(METHODS);
  await page.evaluate(() => window.pantin.step(500));
  for (const m of METHODS) {
    const web = await page.evaluate((m) => window.pantin.call('hash', m), m);
    const native = pantinCli(['articulated', 'run', '--mechanism', 'chain:5', '--method', m, '--steps', '500']);
    expect(native.steps, m).toBe(500);
    expect(web, m).toBe(native.hash);
  }
  noErrors(watch);
});

test('a ball chain, a binary tree and a clip skeleton open and run', async ({ page, watch }) => {
  await load(page, './?demo=articulated');
  await openPaused(page, 'articulated', { joint: 'ball', links: 8 });
  let info = (await page.evaluate(() => window.pantin.call('info'))) as { label: string; nv: number; bodies: number };
  expect(info.label).toBe('chain:8 ball');
  expect(info.nv).toBe(24);
  await page.evaluate(() => window.pantin.step(200));
  await expectAllRunning(page, 200);
  await openPaused(page, 'articulated', { mechanism: 'tree', links: 15 });
  info = (await page.evaluate(() => window.pantin.call('info'))) as typeof info;
  expect(info.label).toBe('tree:15 hinge');
  await page.evaluate(() => window.pantin.step(100));
  for (const r of await readouts(page)) expect(r.failed, r.method).toBe('');
  await openPaused(page, 'articulated', { mechanism: 'skeleton', clip: 'walk' });
  info = (await page.evaluate(() => window.pantin.call('info'))) as typeof info;
  expect(info.label).toContain('walk');
  expect(info.bodies).toBeGreaterThan(10);
  await page.evaluate(() => window.pantin.step(200));
  await expectAllRunning(page, 200);
  const px = await page.evaluate(() => window.pantin.pixels());
  expect(px.distinctColors).toBeGreaterThan(20);
  await page.screenshot({ path: join(ROOT, 'test-results', 'articulated-skeleton.png') });
  noErrors(watch);
});

test("Baraff's joints drift apart without stabilisation, far less with Baumgarte or projection", async ({
  page,
  watch,
}) => {
  await load(page, './?demo=articulated');
  const drift: Record<string, number> = {};
  for (const stabilise of ['none', 'baumgarte', 'post']) {
    await openPaused(page, 'articulated', { aba: false, crba: false, rapier_multibody: false, stabilise });
    await page.evaluate(() => window.pantin.step(2000));
    const [r] = await readouts(page);
    expect(r!.method).toBe('baraff');
    expect(r!.failed).toBe('');
    drift[stabilise] = r!.maxDrift;
  }
  // 5 links, h = 1 ms, 2 s: natively 2.4e-2 m (none), 1.0e-3 m (Baumgarte, β = 20), 2.8e-10 m (post)
  expect(drift.none!).toBeGreaterThan(5e-3);
  expect(drift.none!).toBeGreaterThan(5 * drift.baumgarte!);
  expect(drift.none!).toBeGreaterThan(1e3 * drift.post!);
  noErrors(watch);
});

test('a run that fails stops alone, with its message and a reset; the others go on', async ({ page, watch }) => {
  await load(page, './?demo=articulated');
  // h = 10 ms with β = 200: Baraff's Baumgarte term is far past its stability limit
  await openPaused(page, 'articulated', { dt: 0.01, beta: 200 });
  await page.evaluate(() => window.pantin.step(100));
  const rs = await readouts(page);
  const baraff = rs.find((r) => r.method === 'baraff')!;
  expect(baraff.failed).toMatch(/^baraff .*step \d+/);
  for (const r of rs.filter((r) => r.method !== 'baraff')) {
    expect(r.failed, r.method).toBe('');
    expect(r.steps, r.method).toBe(100);
  }
  expect(await page.evaluate(() => window.pantin.exploded())).toBeNull();
  const box = page.locator('.articulated-panel [data-failed=baraff]');
  await expect(box).toContainText(/baraff .*step \d+/);
  await expect(box.locator('button')).toBeVisible();
  await expect(page.locator('.notice', { hasText: /^Baraff.*: baraff / }).first()).toBeVisible();
  await box.locator('button').click();
  await expect(box).toHaveCount(0);
  expect((await readouts(page)).every((r) => r.failed === '' && r.steps <= 100)).toBe(true);
  noErrors(watch);
});

test('a method far too slow to run live is suspended at its first step, not after a frozen chunk', async ({
  page,
  watch,
}) => {
  await load(page, './?demo=articulated');
  // rapier's multibody on 150 ball links takes about a second a step; ABA a few microseconds
  await openPaused(page, 'articulated', { links: 150, joint: 'ball', baraff: false, crba: false });
  await page.evaluate(() => window.pantin.step(17)); // one chunk: 1/60 s at h = 1 ms
  const rs = (await readouts(page)) as (Readout & { suspended: boolean })[];
  const mb = rs.find((r) => r.method === 'rapier-multibody')!;
  expect(mb.suspended).toBe(true);
  expect(mb.steps).toBe(1);
  const failures = (await page.evaluate(() => window.pantin.call('failures'))) as string[];
  expect(failures[rs.indexOf(mb)]).toMatch(/ms per step, too slow to run live/);
  const aba = rs.find((r) => r.method === 'aba')!;
  expect(aba.suspended).toBe(false);
  expect(aba.steps).toBe(17);
  noErrors(watch);
});

test('an out-of-range URL value is clamped and reported', async ({ page, watch }) => {
  await load(page, './?demo=articulated&links=999&beta=-3');
  const p = await page.evaluate(() => window.pantin.params());
  expect(p.links).toBe(200);
  expect(p.beta).toBe(0);
  const notices = await page.evaluate(() => window.pantin.notices());
  expect(notices.some((n) => n.includes('links=999') && n.includes('clamped to 200'))).toBe(true);
  await expect(page.locator('.notice').first()).toContainText('links=999');
  const info = (await page.evaluate(() => window.pantin.call('info'))) as { label: string };
  expect(info.label).toBe('chain:200 hinge');
  await page.evaluate(() => window.pantin.pause());
  noErrors(watch);
});

test('the cost against n is measured and drawn, with log-log slopes per method', async ({ page, watch }) => {
  await load(page, './?demo=articulated');
  await openPaused(page, 'articulated');
  await page.evaluate(() => window.pantin.rendering(false));
  const r = (await page.evaluate(() =>
    window.pantin.call('measureCost', { joint: 'hinge', methods: ['aba', 'baraff', 'crba'], budgetMs: 40 }),
  )) as {
    rows: { method: string; n: number; ms_per_step: number | null }[];
    slopes: Record<string, number | null>;
  };
  await page.evaluate(() => window.pantin.rendering(true));
  expect(r.rows).toHaveLength(3 * 8);
  for (const row of r.rows) expect(row.ms_per_step, `${row.method} n=${row.n}`).toBeGreaterThan(0);
  const pts = (await page.evaluate(() => window.pantin.call('plotPoints'))) as Record<string, Record<string, number>>;
  expect(pts.cost!.aba).toBe(8);
  expect(pts.cost!.crba).toBe(8);
  await expect(page.locator('[data-slope=aba] b')).toHaveText(/^\d+\.\d\d$/);
  await expect(page.locator('[data-slope=crba] b')).toHaveText(/^\d+\.\d\d$/);
  // O(n) against O(n³): the slopes between n = 25 and 200 (natively 0.86 and 2.66)
  expect(r.slopes.aba!).toBeLessThan(1.6);
  expect(r.slopes.crba!).toBeGreaterThan(1.6);
  await page.screenshot({ path: join(ROOT, 'test-results', 'articulated-cost.png'), fullPage: true });
  noErrors(watch);
});

test("a student's BVH (action and file input) becomes the skeleton, runs every method, equals the native CLI", async ({
  page,
  watch,
}) => {
  const text = corpus(STUDENT_BVH);
  await load(page, './?demo=articulated');
  await openPaused(page, 'articulated');
  expect(await page.evaluate(([t, n]) => window.pantin.call('loadBvh', t, n), [text, 'jacks.bvh'])).toBe(true);
  const i = await info(page);
  expect(i.file).toBe('jacks.bvh');
  expect(i.label).toContain('jacks.bvh');
  expect(i.bodies).toBeGreaterThan(10);
  expect(i.buildError).toBe('');
  // the mechanism switched to the skeleton; the file is not in the URL, the page says a link gives the library clip
  expect((await page.evaluate(() => window.pantin.params())).mechanism).toBe('skeleton');
  expect(page.url()).toContain('mechanism=skeleton');
  expect(page.url()).not.toContain('jacks');
  await expect(page.locator('.articulated-panel [data-k=status]')).toContainText('jacks.bvh');
  await expect(page.locator('.articulated-panel [data-file="jacks.bvh"]')).toContainText('library clip only');
  expect(await page.evaluate(() => window.pantin.step(300))).toBe(300);
  await expectAllRunning(page, 300);
  const native = pantinCli([
    'articulated',
    'run',
    '--mechanism',
    `bvh:${STUDENT_BVH}`,
    '--method',
    'aba',
    '--steps',
    '300',
  ]);
  expect(native.steps).toBe(300);
  expect(await page.evaluate(() => window.pantin.call('hash', 'aba'))).toBe(native.hash);
  // a reset keeps the file's skeleton
  await page.evaluate(() => window.pantin.reset());
  expect((await info(page)).file).toBe('jacks.bvh');

  // the real file input: the same skeleton under another name, read locally with its progress bar
  await openPaused(page, 'articulated');
  await page
    .locator('.articulated-panel input[type=file]')
    .setInputFiles({ name: 'my_jacks.bvh', mimeType: 'text/plain', buffer: Buffer.from(text) });
  await expect.poll(async () => (await info(page)).file).toBe('my_jacks.bvh');
  await expect(page.locator('.articulated-panel progress')).toBeHidden();
  expect(await page.evaluate(() => window.pantin.step(100))).toBe(100);
  for (const r of await readouts(page)) expect(r.failed, r.method).toBe('');
  const native100 = pantinCli([
    'articulated',
    'run',
    '--mechanism',
    `bvh:${STUDENT_BVH}`,
    '--method',
    'aba',
    '--steps',
    '100',
  ]);
  expect(await page.evaluate(() => window.pantin.call('hash', 'aba'))).toBe(native100.hash);
  // choosing a library clip replaces the file
  await page.evaluate(() => window.pantin.set('clip', 'walk'));
  await expect.poll(async () => (await info(page)).label).toContain('walk');
  expect((await info(page)).file).toBeNull();
  noErrors(watch);
});

test('a malformed BVH names its line; the previous mechanism keeps running', async ({ page, watch }) => {
  const lines = corpus(STUDENT_BVH).split('\n');
  const first = lines.findIndex((l) => l.startsWith('Frame Time')) + 1; // 0-based index of frame 0's line
  const values = lines[first + 3]!.trim().split(/\s+/);
  values[2] = '1.5x';
  lines[first + 3] = values.join(' ');
  const bad = lines.join('\n');
  const line = `line ${first + 4},`;
  await load(page, './?demo=articulated');
  await openPaused(page, 'articulated');
  await page.evaluate(() => window.pantin.step(50));
  // through the file input
  await page
    .locator('.articulated-panel input[type=file]')
    .setInputFiles({ name: 'bad.bvh', mimeType: 'text/plain', buffer: Buffer.from(bad) });
  await expect.poll(async () => (await info(page)).buildError).toContain(line);
  let i = await info(page);
  expect(i.buildError).toContain('bad.bvh');
  expect(i.buildError).toContain('previous mechanism');
  expect(i.label).toBe('chain:5 hinge');
  expect(i.file).toBeNull();
  await expect(page.locator('.articulated-panel [data-k=status]')).toContainText(line);
  await expect(page.locator('.notice', { hasText: line }).first()).toBeVisible();
  expect((await page.evaluate(() => window.pantin.params())).mechanism).toBe('chain');
  // the chain was not rebuilt and goes on
  expect(await page.evaluate(() => window.pantin.time())).toBeCloseTo(0.05, 9);
  expect(await page.evaluate(() => window.pantin.step(50))).toBe(50);
  expect(await page.evaluate(() => window.pantin.time())).toBeCloseTo(0.1, 9);
  // through the action
  expect(await page.evaluate((t) => window.pantin.call('loadBvh', t, 'bad2.bvh'), bad)).toBe(false);
  i = await info(page);
  expect(i.buildError).toContain('bad2.bvh');
  expect(i.buildError).toContain(line);
  expect(i.label).toBe('chain:5 hinge');
  for (const r of await readouts(page)) {
    expect(r.failed, r.method).toBe('');
    expect(r.steps, r.method).toBe(100);
  }
  noErrors(watch);
});
