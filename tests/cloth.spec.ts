// Chapter cloth in the browser: grab-and-drag through the automation API (and the pointer),
// a non-blank picture, explosion detection, and WASM trajectories equal to the native CLI's.
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { test, expect, load, openPaused, noErrors, pantinCli } from './fixtures';

const ROOT = fileURLToPath(new URL('..', import.meta.url));

test('dragging a vertex through the automation API moves it; the canvas is not blank', async ({ page, watch }) => {
  await load(page, './?demo=cloth');
  await openPaused(page, 'cloth', { nx: 16, ny: 12, solver_a: 'ms_symplectic_euler', solver_b: 'xpbd', dt: 0.001 });
  const i = 6 * 16 + 8;
  const before = await page.evaluate(
    (i) => Array.from((window.pantin.state().positionsB as Float32Array).slice(3 * i, 3 * i + 3)),
    i,
  );
  await page.evaluate((i) => window.pantin.call('grab', i, 0.3, 1.7, 0.2), i);
  await page.evaluate(() => window.pantin.step(600));
  const st = await page.evaluate(() => window.pantin.state());
  for (const key of ['positionsA', 'positionsB'] as const) {
    const x = st[key] as Float32Array;
    expect(Math.abs(x[3 * i]! - 0.3), key).toBeLessThan(1e-4);
    expect(Math.abs(x[3 * i + 1]! - 1.7), key).toBeLessThan(1e-4);
    expect(Math.hypot(x[3 * i]! - before[0]!, x[3 * i + 1]! - before[1]!, x[3 * i + 2]! - before[2]!)).toBeGreaterThan(
      0.4,
    );
  }
  // dragged far outside the view: clamped, finite, no explosion pause for XPBD
  await page.evaluate((i) => window.pantin.call('grab', i, 1e9, -1e9, 1e9), i);
  await page.evaluate(() => window.pantin.step(100));
  const far = (await page.evaluate(() => window.pantin.state().positionsB)) as Float32Array;
  expect(Array.from(far).every(Number.isFinite)).toBe(true);
  expect(await page.evaluate(() => window.pantin.exploded())).toBeNull();
  await page.evaluate(() => window.pantin.call('release'));
  const px = await page.evaluate(() => window.pantin.pixels());
  expect(px.distinctColors).toBeGreaterThan(20);
  expect(px.nonBackground).toBeGreaterThan(0.2);
  await page.screenshot({ path: join(ROOT, 'test-results', 'cloth.png') });
  noErrors(watch);
});

test('debug mode draws every link of the PBD/XPBD cloth coloured by its projection', async ({ page, watch }) => {
  await load(page, './?demo=cloth');
  await openPaused(page, 'cloth', { nx: 16, ny: 12, solver_a: 'pbd', solver_b: 'xpbd', debug: true });
  await page.evaluate(() => window.pantin.step(3));
  // a drawn frame with the links (the shell draws after stepping; pixels() waits for a frame)
  const px = await page.evaluate(() => window.pantin.pixels());
  expect(px.distinctColors).toBeGreaterThan(20);
  noErrors(watch);
});

test('the mouse grabs the vertex under the pointer and drags it, with the camera held still', async ({
  page,
  watch,
}) => {
  await load(page, './?demo=cloth');
  await openPaused(page, 'cloth', {
    nx: 12,
    ny: 12,
    solver_a: 'xpbd',
    solver_b: 'pbd',
    dt: 1 / 120,
    obstacles: 'none',
  });
  await page.evaluate(() => window.pantin.step(60));
  const i = 11 * 12 + 6; // bottom row, middle
  const [sx, sy] = (await page.evaluate((i) => window.pantin.call('project', 0, i), i)) as number[];
  const y0 = ((await page.evaluate(() => window.pantin.state().positionsA)) as Float32Array)[3 * i + 1]!;
  const corner0 = (await page.evaluate(() => window.pantin.call('project', 0, 0))) as number[];
  await page.mouse.move(sx!, sy!);
  await page.mouse.down();
  await page.mouse.move(sx!, sy! - 80, { steps: 5 });
  await page.evaluate(() => window.pantin.step(120));
  const y1 = ((await page.evaluate(() => window.pantin.state().positionsA)) as Float32Array)[3 * i + 1]!;
  // the camera did not orbit: a pinned corner is where it was on the screen
  const corner1 = (await page.evaluate(() => window.pantin.call('project', 0, 0))) as number[];
  await page.mouse.up();
  expect(y1 - y0).toBeGreaterThan(0.05);
  expect(Math.hypot(corner1[0]! - corner0[0]!, corner1[1]! - corner0[1]!)).toBeLessThan(0.5);
  noErrors(watch);
});

test('explicit Euler above its limit explodes: paused, explained with dt and √(m/k)', async ({ page, watch }) => {
  await load(page, './?demo=cloth');
  await openPaused(page, 'cloth', { nx: 8, ny: 8, solver_a: 'ms_explicit_euler', solver_b: 'xpbd', dt: 0.005 });
  await page.evaluate(() => window.pantin.step(2000));
  const why = await page.evaluate(() => window.pantin.exploded());
  expect(why).toMatch(/explicit_euler/);
  expect(why).toMatch(/√\(m\/k\)/);
  await expect(page.locator('#pantin-explosion')).toBeVisible();
  expect(await page.evaluate(() => window.pantin.step(1))).toBe(0);
  noErrors(watch);
});

for (const solver of ['ms_rk4', 'xpbd', 'pbd'] as const) {
  test(`WASM trajectory equals the native one bit for bit (${solver})`, async ({ page, watch }) => {
    await load(page, './?demo=cloth');
    await openPaused(page, 'cloth', {
      nx: 10,
      ny: 7,
      solver_a: solver,
      solver_b: 'ms_verlet',
      dt: solver === 'ms_rk4' ? 0.001 : 1 / 240,
      substeps: 2,
      damping: 0.02,
      obstacles: 'both',
      wind: 2,
    });
    const web = await page.evaluate(async () => {
      await window.pantin.call('trace', true);
      window.pantin.step(150);
      return {
        x: Array.from(window.pantin.state().positionsA as Float32Array),
        hash: ((await window.pantin.call('hash')) as string[])[0]!,
        params: (await window.pantin.call('coreParams', 0)) as Record<string, number>,
      };
    });
    const native = pantinCli(['cloth', 'step', '--params', JSON.stringify(web.params), '--steps', '150']);
    expect(native.exploded).toBeNull();
    expect(web.x).toEqual(native.x);
    expect(web.hash).toBe(native.trace_hash);
    noErrors(watch);
  });
}
