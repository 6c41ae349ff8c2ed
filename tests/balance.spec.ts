// Chapter balance in the browser: the ragdoll stands under the ankle strategy and the page
// shows the indicators (the polygon holds the COM projection and the centre of pressure, the
// plots fill, the top view draws); WASM runs the native CLI's character bit for bit; a push
// topples the PD hold alone (the page pauses and explains) and not the hip strategy; the page's
// push test, run in slices, gives the CLI's numbers; the one-foot state machine runs its states;
// URL values are clamped.
import type { Page } from '@playwright/test';
import { test, expect, load, openPaused, noErrors, pantinCli } from './fixtures';

interface Readout {
  time: number;
  steps: number;
  controller: string;
  state: string;
  com: number[];
  projection: number[];
  capturePoint: number[];
  polygon: number[];
  cop: number[];
  marginCom: number;
  marginCapture: number;
  fallTime: number;
  fallReason: string;
  stopped: string;
}

const readout = (page: Page) => page.evaluate(() => window.pantin.call('readout')) as Promise<Readout>;
const simulate = (page: Page, seconds: number) =>
  page.evaluate((s) => window.pantin.step(Math.round(s / window.pantin.dt())), seconds);

/** Whether (x, z) lies inside the polygon (x, z pairs; ray casting, independent of the core). */
function inside(poly: number[], x: number, z: number): boolean {
  let odd = false;
  const n = poly.length / 2;
  for (let i = 0, j = n - 1; i < n; j = i++) {
    const [xi, zi, xj, zj] = [poly[2 * i]!, poly[2 * i + 1]!, poly[2 * j]!, poly[2 * j + 1]!];
    if (zi > z !== zj > z && x < ((xj - xi) * (z - zi)) / (zj - zi) + xi) odd = !odd;
  }
  return odd;
}

test('it stands under the ankle strategy and the page shows the indicators', async ({ page, watch }) => {
  await load(page, './?demo=balance');
  await openPaused(page, 'balance');
  for (let i = 0; i < 4; i++) {
    await simulate(page, 0.5);
    const r = await readout(page);
    expect(r.fallTime, r.fallReason).toBe(-1);
    // both feet down: a polygon of the sole corners, holding the projection and the COP
    expect(r.polygon.length).toBeGreaterThanOrEqual(8);
    expect(inside(r.polygon, r.projection[0]!, r.projection[1]!), 'COM projection inside').toBe(true);
    expect(r.cop.length).toBe(2);
    expect(inside(r.polygon, r.cop[0]!, r.cop[1]!), 'COP inside').toBe(true);
    expect(r.marginCom).toBeGreaterThan(0);
    expect(r.state).toBe('double_support');
  }
  expect((await readout(page)).time).toBeCloseTo(2, 9);
  const pts = (await page.evaluate(() => window.pantin.call('plotPoints'))) as Record<string, number>;
  expect(pts.margins).toBeGreaterThan(100);
  expect(pts.cop).toBeGreaterThan(100);
  await page.waitForTimeout(300);
  await expect(page.locator('.balance-panel [data-k=numbers]')).toContainText('capture');
  const top = await page.locator('.balance-panel canvas[data-k=top]').screenshot();
  expect(top.length).toBeGreaterThan(2000); // drawn: a blank canvas compresses to a few hundred bytes
  const px = await page.evaluate(() => window.pantin.pixels());
  expect(px.nonBackground).toBeGreaterThan(0.05);
  noErrors(watch);
});

test('WASM runs the native CLI’s character bit for bit', async ({ page, watch }) => {
  await load(page, './?demo=balance');
  const cases: [Record<string, unknown>, string[]][] = [
    [{}, []],
    [{ controller: 'hip', hip_kp: 150 }, ['--controller', 'hip', '--set', 'hip_kp=150']],
  ];
  for (const [params, args] of cases) {
    await openPaused(page, 'balance', params);
    expect(await simulate(page, 1)).toBe(5000);
    const web = (await page.evaluate(() => window.pantin.call('summary'))) as Record<string, unknown>;
    const cli = pantinCli(['balance', 'run', '--seconds', '1', ...args]);
    expect(web.hash, JSON.stringify(params)).toBe(cli.hash);
    expect(web.min_margin_com).toBe(cli.min_margin_com);
    expect(web.states).toEqual(cli.states);
  }
  noErrors(watch);
});

test('a push topples the PD hold alone, which pauses and explains, and not the hip strategy', async ({
  page,
  watch,
}) => {
  await load(page, './?demo=balance');
  // 95 N for 0.2 s on the chest, forward: `pantin balance run --push 0.5:95,0,0:0.2:chest` falls
  // under none and recovers under hip (the push test's numbers are in README)
  const push = { push_force: 95, push_direction: 0, push_duration: 0.2, push_body: 'chest' };
  await openPaused(page, 'balance', { controller: 'none', ...push });
  await simulate(page, 0.5);
  await page.evaluate(() => window.pantin.call('push'));
  await simulate(page, 4);
  const r = await readout(page);
  expect(r.fallTime, 'the PD hold falls').toBeGreaterThan(0.5);
  const why = await page.evaluate(() => window.pantin.exploded());
  expect(why).toContain('after the push of 95 N');
  await expect(page.locator('#pantin-explosion')).toContainText('fell');
  await page.locator('#pantin-explosion button').click();
  expect(await page.evaluate(() => window.pantin.exploded())).toBeNull();
  await openPaused(page, 'balance', { controller: 'hip', ...push });
  await simulate(page, 0.5);
  await page.evaluate(() => window.pantin.call('push'));
  await simulate(page, 4);
  expect((await readout(page)).fallTime, 'the hip strategy recovers').toBe(-1);
  noErrors(watch);
});

test('the page’s push test, in slices, gives the CLI’s numbers and draws its polar plot', async ({ page, watch }) => {
  test.setTimeout(240_000);
  await load(page, './?demo=balance');
  await openPaused(page, 'balance', { controller: 'ankle' });
  const web = (await page.evaluate(() => window.pantin.call('pushTest'))) as {
    largest: number[];
    directions: number[];
  };
  const cli = pantinCli(['balance', 'push-test', '--controller', 'ankle']) as {
    directions: { direction: number; largest: number }[];
  };
  expect(web.directions).toEqual(cli.directions.map((d) => d.direction));
  expect(web.largest).toEqual(cli.directions.map((d) => d.largest));
  await expect(page.locator('.balance-panel [data-k=pushResult]')).toContainText('0°');
  await expect(page.locator('.balance-panel canvas[data-k=polar]')).toBeVisible();
  noErrors(watch);
});

test('the one-foot state machine runs the slide’s states', async ({ page, watch }) => {
  await load(page, './?demo=balance');
  await openPaused(page, 'balance');
  await simulate(page, 0.3);
  expect(await page.evaluate(() => window.pantin.call('oneFoot'))).toBe(true);
  const seen = new Set<string>();
  for (let i = 0; i < 40 && !seen.has('single_support'); i++) {
    await simulate(page, 0.25);
    seen.add((await readout(page)).state);
  }
  expect([...seen]).toEqual(expect.arrayContaining(['shift_weight', 'lift_foot', 'single_support']));
  await expect(page.locator('.balance-panel [data-k=fsm] span.on')).toHaveCount(1);
  noErrors(watch);
});

test('URL values out of range are clamped with a notice', async ({ page, watch }) => {
  await load(page, './?demo=balance&push_force=5000&controller=banana&dt=1');
  const p = await page.evaluate(() => window.pantin.params());
  expect(p.push_force).toBe(1000);
  expect(p.controller).toBe('ankle');
  expect(p.dt).toBe(5e-4);
  const notices = (await page.evaluate(() => window.pantin.notices())).join('\n');
  expect(notices).toContain('push_force');
  expect(notices).toContain('banana');
  noErrors(watch);
});
