// Chapter ragdoll in the browser: the scene renders, going limp keeps pose and velocities, a
// click throws a ball that hits the ragdoll, WASM gives the native CLI's hash for the same
// scene, URL parameters out of range are clamped, an explosion pauses, explains and resets.
import { execFileSync } from 'node:child_process';
import { existsSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { test, expect, load, openPaused, noErrors } from './fixtures';

const ROOT = fileURLToPath(new URL('..', import.meta.url));

function native(args: string[]) {
  const exes = ['release', 'debug'].map((p) => join(ROOT, 'target', p, 'pantin')).filter((e) => existsSync(e));
  if (!exes.length) throw new Error('native CLI target/debug/pantin is missing: run cargo build --bin pantin');
  const exe = exes.sort((a, b) => statSync(b).mtimeMs - statSync(a).mtimeMs)[0]!;
  return JSON.parse(execFileSync(exe, args, { encoding: 'utf8', maxBuffer: 64 << 20 }));
}

test('the ragdoll chapter draws the mocap, then the ragdoll after the hand-over', async ({ page, watch }) => {
  await load(page, './?demo=ragdoll');
  await openPaused(page, 'ragdoll', { clip: 'walk' });
  let px = await page.evaluate(() => window.pantin.pixels());
  expect(px.nonBackground).toBeGreaterThan(0.1);
  expect(px.distinctColors).toBeGreaterThan(20);
  const info = (await page.evaluate(() => window.pantin.call('info'))) as {
    names: string[];
    masses: number[];
    massTable: string;
    totalMass: number;
  };
  expect(info.names).toHaveLength(13);
  expect(info.massTable).toContain('de Leva');
  expect(info.masses.reduce((a, b) => a + b, 0)).toBeCloseTo(info.totalMass, 6);
  await expect(page.locator('.ragdoll-panel')).toContainText('de Leva');
  // the automatic hand-over at 1 s, then 2 s of simulation
  await page.evaluate(() => window.pantin.step(60 + 120));
  const st = await page.evaluate(() => window.pantin.state());
  expect(st.limp).toBe(1);
  expect(st.simTime as number).toBeGreaterThan(1.9);
  expect(await page.evaluate(() => window.pantin.exploded())).toBeNull();
  px = await page.evaluate(() => window.pantin.pixels());
  expect(px.nonBackground).toBeGreaterThan(0.1);
  noErrors(watch);
});

test("go limp: pose and velocities right after the hand-over are the mocap's", async ({ page, watch }) => {
  await load(page, './?demo=ragdoll');
  await openPaused(page, 'ragdoll', { clip: 'run', limp_at: 30 });
  await page.evaluate(() => window.pantin.step(33)); // mocap at t = 0.55 s
  const before = (await page.evaluate(() => window.pantin.state().bodies)) as Float64Array;
  const t = (await page.evaluate(() => window.pantin.state().t)) as number;
  expect(t).toBeCloseTo(0.55, 9);
  for (const f of ['impulse', 'multibody']) {
    await page.evaluate((f) => window.pantin.set('formulation', f), f);
    await page.evaluate(() => new Promise((r) => setTimeout(r, 200)));
    await page.evaluate((t) => window.pantin.call('goLimp', t), t);
    const after = (await page.evaluate(() => window.pantin.state().bodies)) as Float64Array;
    expect(await page.evaluate(() => window.pantin.state().limp)).toBe(1);
    expect(after.length).toBe(before.length);
    let dp = 0,
      dv = 0;
    for (let b = 0; b < after.length / 13; b++) {
      for (let k = 0; k < 3; k++) dp = Math.max(dp, Math.abs(after[13 * b + k]! - before[13 * b + k]!));
      for (let k = 7; k < 13; k++) dv = Math.max(dv, Math.abs(after[13 * b + k]! - before[13 * b + k]!));
    }
    expect(dp, `${f}: position jump at the hand-over (m)`).toBeLessThan(1e-4);
    expect(dv, `${f}: velocity jump at the hand-over (m/s, rad/s)`).toBeLessThan(0.02);
    // one step later the bodies moved by about v·dt: continuous
    await page.evaluate(() => window.pantin.step(1));
    const next = (await page.evaluate(() => window.pantin.state().bodies)) as Float64Array;
    let jump = 0;
    for (let b = 0; b < next.length / 13; b++) {
      for (let k = 0; k < 3; k++)
        jump = Math.max(jump, Math.abs(next[13 * b + k]! - (after[13 * b + k]! + after[13 * b + 7 + k]! / 60)));
    }
    expect(jump, `${f}: first step off the ballistic prediction (m)`).toBeLessThan(0.01);
    await page.evaluate(() => window.pantin.call('play'));
    await page.evaluate((t) => window.pantin.setState({ t }), t);
  }
  noErrors(watch);
});

test('a click throws a ball along the picking ray and it hits the ragdoll', async ({ page, watch }) => {
  await load(page, './?demo=ragdoll');
  await openPaused(page, 'ragdoll', { clip: 'walk', limp_at: 0 });
  await page.evaluate(() => window.pantin.step(1)); // limp at t = 0
  expect(await page.evaluate(() => window.pantin.state().limp)).toBe(1);
  const chest = (await page.evaluate(() =>
    (window.pantin.call('info') as Promise<{ names: string[] }>).then((i) => i.names.indexOf('chest')),
  )) as number;
  expect(chest).toBeGreaterThan(0);
  const at = (await page.evaluate((b) => window.pantin.call('screenOf', b), chest)) as { x: number; y: number };
  await page.mouse.click(at.x, at.y);
  const pick = (await page.evaluate(() => window.pantin.call('lastPick'))) as { kind: number; body: number };
  expect(pick.kind).toBe(1); // the ray hit a ragdoll body
  const v0 = (await page.evaluate(() => window.pantin.state().bodies)) as Float64Array;
  await page.evaluate(() => window.pantin.step(20));
  const st = await page.evaluate(() => window.pantin.state());
  expect((st.balls as Float32Array).length).toBe(4);
  const v1 = st.bodies as Float64Array;
  // the chest was pushed: its velocity changed by more than gravity alone gives in 1/3 s
  const dv = Math.hypot(v1[13 * chest + 7]! - v0[13 * chest + 7]!, v1[13 * chest + 9]! - v0[13 * chest + 9]!);
  expect(dv).toBeGreaterThan(0.3);
  expect(await page.evaluate(() => window.pantin.exploded())).toBeNull();
  noErrors(watch);
});

test('WASM = native: the same scene gives the hash of `pantin ragdoll run`', async ({ page, watch }) => {
  await load(page, './?demo=ragdoll');
  await openPaused(page, 'ragdoll', { clip: 'walk' });
  for (const f of ['impulse', 'multibody']) {
    const page_ = (await page.evaluate((f) => window.pantin.call('runScene', 0.5, 90, f), f)) as {
      hash: string;
      exploded: string | null;
    };
    const nat = native([
      'ragdoll',
      'run',
      '--bvh',
      join(ROOT, 'web/public/motions/walk.bvh'),
      '--limp-at',
      '0.5',
      '--steps',
      '90',
      '--formulation',
      f,
      '--iterations',
      '8',
    ]);
    expect(page_.exploded).toBeNull();
    expect(page_.hash, f).toBe(nat.hash);
  }
  // the in-page benchmark runs the CLI's bench scene
  const b = (await page.evaluate(() =>
    window.pantin.call('bench', { count: 2, seconds: 0.5, formulation: 'impulse', iterations: 8 }),
  )) as { hash: string; steps: number; bodies: number };
  const nb = native([
    'ragdoll',
    'bench',
    '--bvh',
    join(ROOT, 'web/public/motions/walk.bvh'),
    '--count',
    '2',
    '--seconds',
    '0.5',
    '--iterations',
    '8',
  ]);
  expect(b.steps).toBe(nb.steps);
  expect(b.bodies).toBe(nb.bodies);
  expect(b.hash).toBe(nb.hash);
  noErrors(watch);
});

test('out-of-range URL parameters are clamped and reported', async ({ page, watch }) => {
  await load(page, './?demo=ragdoll&iterations=1000&gravity=-4&radius_scale=50&formulation=nonsense');
  const notices = (await page.evaluate(() => window.pantin.notices())).join('\n');
  expect(notices).toMatch(/iterations/);
  expect(notices).toMatch(/gravity/);
  const p = await page.evaluate(() => window.pantin.params());
  expect(p.iterations).toBe(64);
  expect(p.gravity).toBe(0);
  expect(p.radius_scale).toBe(2);
  expect(p.formulation).toBe('impulse');
  await page.evaluate(() => window.pantin.step(120));
  expect(await page.evaluate(() => window.pantin.exploded())).toBeNull();
  noErrors(watch);
});

test('a fast heavy ball on a bouncy multibody ragdoll with one iteration explodes: paused, explained, reset recovers', async ({
  page,
  watch,
}) => {
  // all within the sliders' ranges: multibody joints, restitution 1, 1 solver iteration, a 20 kg ball at 40 m/s
  await load(page, './?demo=ragdoll');
  await openPaused(page, 'ragdoll', {
    clip: 'walk',
    limp_at: 0,
    formulation: 'multibody',
    restitution: 1,
    iterations: 1,
    ball_speed: 40,
    ball_mass: 20,
  });
  expect(await page.evaluate(() => window.pantin.notices())).toEqual([]);
  await page.evaluate(() => window.pantin.step(1)); // limp at t = 0
  const chest = (await page.evaluate(() =>
    (window.pantin.call('info') as Promise<{ names: string[] }>).then((i) => i.names.indexOf('chest')),
  )) as number;
  const at = (await page.evaluate((b) => window.pantin.call('screenOf', b), chest)) as { x: number; y: number };
  await page.mouse.click(at.x, at.y);
  expect(((await page.evaluate(() => window.pantin.call('lastPick'))) as { kind: number }).kind).toBe(1);
  expect(await page.evaluate(() => window.pantin.exploded())).toBeNull();
  // playing: the animation loop meets the explosion and pauses itself
  await page.evaluate(() => window.pantin.play());
  await page.waitForFunction(() => window.pantin.exploded() !== null, undefined, { timeout: 20_000 });
  expect(await page.evaluate(() => window.pantin.playing())).toBe(false);
  const why = (await page.evaluate(() => window.pantin.exploded()))!;
  expect(why).toMatch(/multibody/);
  expect(why).toMatch(/not finite|runaway|m from the origin/);
  for (const what of ['ball speed', 'ball mass', 'restitution', 'iterations', 'reset']) expect(why).toContain(what);
  const banner = page.locator('#pantin-explosion');
  await expect(banner).toBeVisible();
  await expect(banner).toContainText('ball speed');
  await expect(banner).toContainText('iterations');
  await expect(page.locator('.ragdoll-panel [data-k="status"]')).toHaveClass(/bad/);
  // stays paused: no steps, play is refused until a reset
  expect(await page.evaluate(() => window.pantin.step(1))).toBe(0);
  await page.evaluate(() => window.pantin.play());
  expect(await page.evaluate(() => window.pantin.playing())).toBe(false);
  // the banner's reset button: back to the mocap, hand-over at 0 s again, finite and steady
  await banner.getByRole('button').click();
  await expect(banner).toHaveCount(0);
  expect(await page.evaluate(() => window.pantin.exploded())).toBeNull();
  expect(await page.evaluate(() => window.pantin.state().limp)).toBe(0);
  expect(await page.evaluate(() => window.pantin.step(180))).toBe(180);
  expect(await page.evaluate(() => window.pantin.exploded())).toBeNull();
  const st = await page.evaluate(() => window.pantin.state());
  expect(st.limp).toBe(1);
  expect(st.simTime as number).toBeGreaterThan(2.9);
  expect((st.balls as Float32Array).length).toBe(0);
  expect(Array.from(st.bodies as Float64Array).every(Number.isFinite)).toBe(true);
  expect(st.maxSpeed as number).toBeLessThan(100);
  await expect(page.locator('.ragdoll-panel [data-k="status"]')).not.toHaveClass(/bad/);
  noErrors(watch);
});
