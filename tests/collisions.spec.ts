// Chapter collisions in the browser: rebound heights, tunnelling, explosion detection.
import { test, expect, load, openPaused, noErrors } from './fixtures';

test('time-of-impact rebound is r²·h; discrete detection tunnels and swept does not', async ({ page, watch }) => {
  await load(page, './?demo=collisions');
  await openPaused(page, 'collisions', { r: 0.7, h0: 2, wall_u: 60, wall_w: 0.05, dt: 1 / 240 });
  await page.evaluate(() => window.pantin.step(480)); // 2 s: one bounce
  const reb = (await page.evaluate(() => window.pantin.call('rebounds'))) as number[];
  expect(Math.abs(reb[2]! - 0.49 * 2) / (0.49 * 2)).toBeLessThan(0.01);
  // later arcs too: h_{n+1}/h_n = r² for the time-of-impact lane
  await page.evaluate(() => window.pantin.step(720));
  const apex = ((await page.evaluate(() => window.pantin.call('apexes'))) as number[][])[2]!;
  expect(apex.length).toBeGreaterThanOrEqual(4);
  // arcs above 1 cm (dozens of steps long); below that the particle comes to rest
  for (let n = 1; n < apex.length && apex[n]! > 0.01; n++)
    expect(Math.abs(apex[n]! / apex[n - 1]! - 0.49) / 0.49).toBeLessThan(0.01);
  const st = await page.evaluate(() => window.pantin.state());
  expect(st.tunnelDiscrete as number).toBeGreaterThan(0); // u·dt = 0.25 m > w = 0.05 m
  expect(st.tunnelSwept).toBe(0);
  const pos = Array.from(st.position as Float64Array);
  for (const lane of [1, 2]) expect(pos[3 * lane + 1]!).toBeGreaterThanOrEqual(0);
  noErrors(watch);
});

test('a penalty spring too stiff for dt is detected, paused and explained', async ({ page, watch }) => {
  await load(page, './?demo=collisions');
  await openPaused(page, 'collisions', { k_pen: 1e6, mass: 0.01, dt: 0.02 });
  await page.evaluate(() => window.pantin.step(2000));
  const why = await page.evaluate(() => window.pantin.exploded());
  expect(why).toMatch(/2·√\(m\/k\)/);
  await expect(page.locator('#pantin-explosion')).toContainText('Lower dt');
  noErrors(watch);
});

test('a ball grabbed and released at a new height rebounds to r² of it', async ({ page, watch }) => {
  await load(page, './?demo=collisions');
  await openPaused(page, 'collisions', { r: 0.6 });
  const p = (await page.evaluate(() => window.pantin.call('grab', 2, 1.0, 3.0))) as number[];
  expect(p[1]).toBe(3.0);
  await page.evaluate(() => window.pantin.step(100)); // held: it does not fall
  const y = await page.evaluate(() => (window.pantin.state().position as Float64Array)[7]);
  expect(y).toBe(3.0);
  await page.evaluate(async () => {
    await window.pantin.call('release');
    window.pantin.step(240 * 3);
  });
  const apex = ((await page.evaluate(() => window.pantin.call('apexes'))) as number[][])[2]!;
  expect(apex[0]).toBeCloseTo(3.0, 6);
  expect(Math.abs(apex[1]! / 3.0 - 0.36) / 0.36).toBeLessThan(0.01);
  noErrors(watch);
});

test('the mouse grabs a ball through the picking ray and drags it up', async ({ page, watch }) => {
  await load(page, './?demo=collisions');
  await openPaused(page, 'collisions', { h0: 0.5 });
  await page.evaluate(() => window.pantin.step(600)); // let the balls settle low
  // where lane 1's ball is on screen, through the renderer's own camera
  const box = await page.locator('#pantin-canvas').boundingBox();
  const yBefore = await page.evaluate(() => (window.pantin.state().position as Float64Array)[4]!);
  const hit = await page.evaluate(() => window.pantin.call('screenOf', 1));
  const [sx, sy] = hit as [number, number];
  await page.mouse.move(box!.x + sx, box!.y + sy);
  await page.mouse.down();
  await page.mouse.move(box!.x + sx, box!.y + sy - 120, { steps: 6 });
  const held = await page.evaluate(() => (window.pantin.state().position as Float64Array)[4]!);
  await page.mouse.up();
  expect(held).toBeGreaterThan(yBefore + 0.3);
  noErrors(watch);
});
