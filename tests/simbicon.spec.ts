// Chapter simbicon in the browser: the default walk walks and fills the plots; WASM gives the
// native CLI's run (same hash) for the walk and for another gait with an edited row; a push is
// applied, drawn and survived; the paper's push test runs on its own walker; a gait switch resets
// to its Table 1 rows; with the balance feedback off it falls and the page pauses and explains;
// URL values are clamped.
import type { Page } from '@playwright/test';
import { test, expect, load, openPaused, noErrors, pantinCli } from './fixtures';

interface Readout {
  time: number;
  steps: number;
  state: number;
  cause: string;
  stance: number;
  d: number;
  v: number;
  com: number[];
  tau: number[];
  distance: number;
  footfalls: number;
  push: number;
  fallTime: number;
  fallReason: string;
  stopped: string;
}

const readout = (page: Page) => page.evaluate(() => window.pantin.call('readout')) as Promise<Readout>;
/** Steps `seconds` of simulated time through the transport; returns the steps taken. */
const simulate = (page: Page, seconds: number) =>
  page.evaluate((s) => window.pantin.step(Math.round(s / window.pantin.dt())), seconds);

test('the walk walks from standing, visits the four states and fills the plots', async ({ page, watch }) => {
  await load(page, './?demo=simbicon');
  await openPaused(page, 'simbicon');
  for (let i = 0; i < 8; i++) await simulate(page, 0.5);
  const r = await readout(page);
  expect(r.fallTime, r.fallReason).toBe(-1);
  expect(r.stopped).toBe('');
  expect(r.time).toBeCloseTo(4, 9);
  // the CLI's walk covers 18.4 m in 20 s from standing; 4 s from standing is well over a metre
  expect(r.distance).toBeGreaterThan(1.5);
  expect(r.footfalls).toBeGreaterThanOrEqual(4);
  const summary = (await page.evaluate(() => window.pantin.call('summary'))) as {
    states: { time: number; state: number; cause: string }[];
  };
  // 0 → 1 → 2 → 3 → 0 …: states 0 and 2 end by their timer, 1 and 3 at swing-foot contact
  const seq = summary.states;
  expect(seq.length).toBeGreaterThan(8);
  seq.slice(1).forEach((s, i) => {
    expect(s.state).toBe((seq[i]!.state + 1) % 4);
    expect(s.cause).toBe(s.state % 2 === 1 ? 'timer' : 'contact');
  });
  const pts = (await page.evaluate(() => window.pantin.call('plotPoints'))) as Record<string, number>;
  for (const k of ['state', 'speed', 'torso', 'torque']) expect(pts[k], k).toBeGreaterThan(200);
  expect(await page.locator('.simbicon-fsm span.on').count()).toBe(1);
  expect(await page.evaluate(() => window.pantin.call('states'))).toBe(4);
  noErrors(watch);
});

test('WASM runs the native CLI’s walker bit for bit (walk; run with an edited row)', async ({ page, watch }) => {
  await load(page, './?demo=simbicon');
  const cases: [Record<string, unknown>, string[]][] = [
    [{}, []],
    [{ gait: 'run', s0_cd: 0.1, kp: 320 }, ['--gait', 'run', '--set', 's0_cd=0.1,kp=320']],
  ];
  for (const [params, args] of cases) {
    await openPaused(page, 'simbicon', params);
    expect(await simulate(page, 1.5)).toBe(15000);
    const web = (await page.evaluate(() => window.pantin.call('summary'))) as Record<string, unknown>;
    const cli = pantinCli(['simbicon', 'run', '--seconds', '1.5', ...args]);
    expect(web.hash, JSON.stringify(params)).toBe(cli.hash);
    expect(web.sim_steps).toBe(cli.sim_steps);
    expect(web.states).toEqual(cli.states);
    expect(web.distance).toBe(cli.distance);
  }
  noErrors(watch);
});

test('a push is applied on the trunk, drawn, and survived; the push test reports every push', async ({
  page,
  watch,
}) => {
  await load(page, './?demo=simbicon');
  await openPaused(page, 'simbicon');
  await simulate(page, 3);
  await page.evaluate(() => window.pantin.call('push'));
  await simulate(page, 0.05);
  const during = await readout(page);
  expect(during.push).toBe(600); // the panel's default: the paper's 600 N forward for 0.1 s
  await simulate(page, 4);
  const after = await readout(page);
  expect(after.push).toBe(0);
  expect(after.fallTime, after.fallReason).toBe(-1);
  const summary = (await page.evaluate(() => window.pantin.call('summary'))) as {
    pushes: { time: number; force: number; survived: boolean | null }[];
  };
  expect(summary.pushes).toHaveLength(1);
  expect(summary.pushes[0]!.time).toBeCloseTo(3, 9);
  expect(summary.pushes[0]!.survived).toBe(true);
  // the paper's protocol on a fresh walker: 10 pushes of 0.1 s, 5 s apart; the page keeps running
  const test = (await page.evaluate(() => window.pantin.call('pushTest'))) as {
    pushes: { time: number; survived: boolean | null }[];
    survived: number;
    fell: boolean;
  };
  expect(test.pushes.map((p) => p.time)).toEqual([5, 10, 15, 20, 25, 30, 35, 40, 45, 50]);
  // the paper's result, which `pantin simbicon run --push paper` and core-rs/tests/simbicon.rs reproduce
  expect(test.fell).toBe(false);
  expect(test.survived).toBe(10);
  await expect(page.locator('.simbicon-panel [data-k="pushResult"]')).toContainText('/ 10');
  noErrors(watch);
});

test('switching the gait resets the walker to its Table 1 rows', async ({ page, watch }) => {
  await load(page, './?demo=simbicon');
  await openPaused(page, 'simbicon');
  await page.evaluate(() => window.pantin.set('s1_cd', 1.5));
  await simulate(page, 1);
  await page.evaluate(() => window.pantin.set('gait', 'fast_run'));
  const p = (await page.evaluate(() => window.pantin.params())) as Record<string, unknown>;
  const gaits = pantinCli(['simbicon', 'gaits']) as {
    gaits: { name: string; rows: { dt: number | string; cd: number; swh: number }[] }[];
  };
  const fastRun = gaits.gaits.find((g) => g.name === 'fast_run')!;
  expect(fastRun.rows).toHaveLength(1);
  expect(p.s0_cd).toBe(fastRun.rows[0]!.cd);
  expect(p.s0_swh).toBe(fastRun.rows[0]!.swh);
  expect(p.s0_dt).toBe(fastRun.rows[0]!.dt);
  const r = await readout(page);
  expect(r.time).toBe(0);
  expect(await page.evaluate(() => window.pantin.call('states'))).toBe(2);
  // back to the walk: its rows again, the edit of s1_cd gone
  await page.evaluate(() => window.pantin.set('gait', 'walk'));
  const w = (await page.evaluate(() => window.pantin.params())) as Record<string, unknown>;
  expect(w.s1_cd).toBe(gaits.gaits[0]!.rows[1]!.cd);
  expect(page.url()).not.toContain('s1_cd');
  noErrors(watch);
});

test('without balance feedback it falls within 10 s; the page pauses, says why, and resets', async ({
  page,
  watch,
}) => {
  await load(page, './?demo=simbicon&balance_feedback=0');
  await openPaused(page, 'simbicon', { balance_feedback: false });
  await simulate(page, 10);
  const r = await readout(page);
  expect(r.fallTime).toBeGreaterThan(0);
  expect(r.fallTime).toBeLessThan(10);
  const why = await page.evaluate(() => window.pantin.exploded());
  expect(why).toContain('fell');
  expect(why).toContain('balance feedback is off');
  await expect(page.locator('#pantin-explosion')).toContainText('The biped fell');
  expect(await page.evaluate(() => window.pantin.step(10))).toBe(0);
  await page.evaluate(() => window.pantin.reset());
  expect(await page.evaluate(() => window.pantin.exploded())).toBeNull();
  expect((await readout(page)).time).toBe(0);
  noErrors(watch);
});

test('the 3D scene walks the DeepMimic ragdoll, bit for bit the CLI’s 3D walk, and takes a sideways push', async ({
  page,
  watch,
}) => {
  await load(page, './?demo=simbicon&model=3d');
  await openPaused(page, 'simbicon', { model: '3d' });
  expect(await page.evaluate(() => window.pantin.call('scene'))).toBe('3d');
  const p = (await page.evaluate(() => window.pantin.params())) as Record<string, unknown>;
  // the 3D walk's own defaults follow the scene
  expect([p.dt, p.friction, p.ground_stiffness, p.ground_damping]).toEqual([2e-4, 0.8, 5e4, 500]);
  expect(await simulate(page, 2)).toBe(10000);
  const web = (await page.evaluate(() => window.pantin.call('summary'))) as Record<string, unknown>;
  const cli = pantinCli(['simbicon', 'run', '--model', '3d', '--seconds', '2']);
  expect(web.hash).toBe(cli.hash);
  expect(web.states).toEqual(cli.states);
  expect(web.fell).toBe(false);
  const v = (await page.evaluate(() => window.pantin.call('view'))) as {
    footfalls: number;
    distance: number;
    legs: string[];
    tau: number[];
  };
  expect(v.footfalls).toBeGreaterThanOrEqual(3);
  // from standing it walks 0.42 m in its first 2 s (11.6 m in 20 s: `pantin simbicon run --model 3d`)
  expect(web.distance).toBe(cli.distance);
  expect(v.distance).toBeGreaterThan(0.3);
  expect(v.legs).toEqual(['right', 'left']);
  expect(v.tau).toHaveLength(12);
  // a 100 N push to the right for 0.1 s: the chest is pushed, the walk goes on
  await page.evaluate(() => {
    window.pantin.set('push_direction', 'right');
    window.pantin.set('push_force', 100);
  });
  await page.evaluate(() => window.pantin.call('push'));
  await simulate(page, 0.05);
  const during = (await page.evaluate(() => window.pantin.call('view'))) as { push: number; pushLat: number };
  expect([during.push, during.pushLat]).toEqual([0, 100]);
  await simulate(page, 2);
  const after = (await page.evaluate(() => window.pantin.call('summary'))) as { fell: boolean; pushes: unknown[] };
  expect(after.fell).toBe(false);
  expect(after.pushes).toHaveLength(1);
  // back to the planar biped: its own defaults again
  await page.evaluate(() => window.pantin.set('model', '2d'));
  await page.waitForFunction(() => window.pantin.state().t === 0);
  expect((await page.evaluate(() => window.pantin.params())).dt).toBe(1e-4);
  noErrors(watch);
});

test('a runaway state (the largest dt on the stiffest ground) pauses with the reason and what to lower', async ({
  page,
  watch,
}) => {
  await load(page, './?demo=simbicon&dt=0.0005&ground_stiffness=1000000');
  await openPaused(page, 'simbicon', { dt: 0.0005, ground_stiffness: 1e6 });
  expect(await simulate(page, 0.1)).toBe(200);
  const why = await page.evaluate(() => window.pantin.exploded());
  expect(why).toContain('runaway');
  expect(why).toContain('dt = 0.500 ms');
  expect(why).toContain('Lower dt or the ground stiffness');
  await expect(page.locator('#pantin-explosion')).toContainText('blew up');
  expect(((await readout(page)) as Readout).stopped).toContain('runaway');
  await page.evaluate(() => window.pantin.reset());
  expect(await page.evaluate(() => window.pantin.exploded())).toBeNull();
  noErrors(watch);
});

test('URL values out of range are clamped with a notice', async ({ page, watch }) => {
  await load(page, './?demo=simbicon&kp=5000&s0_dt=-1&gait=run');
  const p = (await page.evaluate(() => window.pantin.params())) as Record<string, unknown>;
  expect(p.kp).toBe(2000);
  expect(p.s0_dt).toBe(0);
  expect(p.gait).toBe('run');
  const notices = (await page.evaluate(() => window.pantin.notices())) as string[];
  expect(notices.join(' ')).toContain('kp');
  noErrors(watch);
});
