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
  for (let n = 1; n < apex.length && apex[n]! > 0.01; n++) expect(Math.abs(apex[n]! / apex[n - 1]! - 0.49) / 0.49).toBeLessThan(0.01);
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
