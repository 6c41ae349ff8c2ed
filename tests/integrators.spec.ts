// Chapter integrators in the browser: WASM vs native bit for bit, the GPU sweep vs the Rust
// CPU twin (through the native CLI), live stability detection.
import { execFileSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { test, expect, load, openPaused, noErrors } from './fixtures';

const ROOT = fileURLToPath(new URL('..', import.meta.url));
function pantinCli(args: string[]): unknown {
  const exe = ['debug', 'release'].map((p) => join(ROOT, 'target', p, 'pantin')).find(existsSync);
  if (!exe) throw new Error('native CLI target/debug/pantin is missing: run cargo build --bin pantin');
  return JSON.parse(execFileSync(exe, args, { encoding: 'utf8' }));
}
function bits(x: number): string {
  const b = new DataView(new ArrayBuffer(8));
  b.setFloat64(0, x);
  return b.getBigUint64(0).toString(16).padStart(16, '0');
}

for (const sys of ['spring', 'pendulum'] as const) {
  test(`WASM trajectory equals the native one bit for bit (${sys}, 10^4 steps)`, async ({ page, watch }) => {
    const params = { system: sys, k: 7.3, m: 1.9, c: 0.05, g: 9.81, l: 1.3, x0: 1.2, v0: -0.4, dt: 0.011 };
    await load(page, './?demo=integrators');
    await openPaused(page, 'integrators', params);
    const web = await page.evaluate(async () => {
      window.pantin.step(10000);
      return {
        raw: Array.from(window.pantin.state().raw as Float64Array),
        hash: (await window.pantin.call('hash')) as string,
      };
    });
    const args = ['integrators', '--system', sys, '--steps', '10000'];
    for (const k of ['k', 'm', 'c', 'g', 'l', 'x0', 'v0', 'dt'] as const) args.push(`--${k}`, String(params[k]));
    const native = pantinCli(args) as { state: number[]; state_bits: string[]; trace_hash: string };
    expect(web.raw.map(bits)).toEqual(native.state_bits);
    // every step of every method, not only the end state
    expect(web.hash).toBe(native.trace_hash);
    noErrors(watch);
  });
}

const METHODS = ['explicit_euler', 'symplectic_euler', 'verlet', 'rk2_midpoint', 'rk4'];
for (const sys of ['spring', 'pendulum'] as const) {
  test(`sweep.wgsl in the browser matches the native CPU twin (${sys})`, async ({ page, watch }) => {
    await load(page, './?demo=integrators');
    await openPaused(page, 'integrators');
    const k = 4,
      m = 1.5,
      g = 9.81,
      l = 0.8,
      x0 = 1.1,
      v0 = 0.3,
      n = 64,
      steps = 300;
    const omega = sys === 'spring' ? Math.sqrt(k / m) : Math.sqrt(g / l);
    for (let mi = 0; mi < 5; mi++) {
      const cpu = pantinCli([
        'integrators',
        'sweep',
        '--system',
        sys,
        '--method',
        METHODS[mi]!,
        '--k',
        String(k),
        '--m',
        String(m),
        '--g',
        String(g),
        '--l',
        String(l),
        '--x0',
        String(x0),
        '--v0',
        String(v0),
        '--n',
        String(n),
        '--steps',
        String(steps),
        '--dt-max',
        String(0.5 / omega),
        '--backend',
        'cpu',
      ]) as { dt: number[]; results: { x: number[]; v: number[] }[] };
      const gpu = (await page.evaluate((spec) => window.pantin.call('sweepWith', spec), {
        method: mi,
        system: sys === 'spring' ? 0 : 1,
        k_over_m: Math.fround(k / m),
        c_over_m: 0,
        g_over_l: Math.fround(g / l),
        x0,
        v0,
        dt: cpu.dt,
        nsteps: cpu.dt.map(() => steps),
      })) as { x: number[]; v: number[] };
      const ref = cpu.results[0]!;
      // ω·dt ≤ 0.5 and 300 steps: well-conditioned runs; f32 on both sides (SwiftShader's sin
      // may differ from libm's sinf by a few ulps), so compare on the orbit's scale
      // (measured on SwiftShader: spring 0 for four methods, 1e-5 for RK4)
      const scale = Math.abs(x0) + Math.abs(v0 / omega);
      // pendulum: SwiftShader's f32 sin is a few ulps from libm's sinf and the phase error
      // grows linearly over the 300 steps (measured ≤ 7e-4 of the orbit); a wrong update is O(1)
      const tol = (sys === 'spring' ? 5e-5 : 2e-3) * scale;
      let worst = 0;
      if (sys === 'pendulum' && (mi === 0 || mi === 3)) {
        // explicit Euler and RK2 pump energy into the pendulum until it goes over the top: a
        // chaotic map where f32 sin differences decorrelate the angle; compare energies instead
        const e = (x: number, v: number) => (0.5 * v * v) / (omega * omega) + 1 - Math.cos(x);
        for (let i = 0; i < n; i++)
          worst = Math.max(worst, Math.abs(e(gpu.x[i]!, gpu.v[i]!) / e(ref.x[i]!, ref.v[i]!) - 1));
        console.log(`sweep pendulum ${METHODS[mi]}: max |E_GPU/E_CPU − 1| = ${worst.toExponential(2)}`);
        expect(worst).toBeLessThan(0.05);
        continue;
      }
      for (let i = 0; i < n; i++) {
        worst = Math.max(worst, Math.abs(gpu.x[i]! - ref.x[i]!), Math.abs(gpu.v[i]! - ref.v[i]!) / omega);
      }
      console.log(`sweep ${sys} ${METHODS[mi]}: max |GPU − CPU| / orbit = ${(worst / scale).toExponential(2)}`);
      expect(worst, `${sys} ${METHODS[mi]}`).toBeLessThan(tol);
    }
    noErrors(watch);
  });
}

test('the WGSL stability sweep in the browser shows the analytic stability limits', async ({ page, watch }) => {
  await load(page, './?demo=integrators');
  await openPaused(page, 'integrators', { k: 4, m: 1 });
  const sw = (await page.evaluate(() => window.pantin.call('sweep'))) as { s: number[]; logE: number[][] };
  expect(sw.logE).toHaveLength(5);
  const at = (m: number, s: number) => sw.logE[m]![sw.s.findIndex((v) => v >= s)]!;
  // explicit Euler grows at every dt, symplectic Euler / Verlet are bounded below ω·dt = 2 and blow up above
  expect(at(0, 0.1)).toBeGreaterThan(0.05);
  for (const m of [1, 2]) {
    expect(Math.abs(at(m, 1.5)), `method ${m} at 1.5`).toBeLessThan(1);
    expect(at(m, 2.2), `method ${m} at 2.2`).toBeGreaterThan(3);
  }
  // RK4: bounded (dissipative) below 2√2, growing above
  expect(at(4, 2.5)).toBeLessThan(0.01);
  expect(at(4, 3.2)).toBeGreaterThan(1);
  noErrors(watch);
});

test('a dt past every limit is detected: methods are marked broken and the demo pauses and explains', async ({
  page,
  watch,
}) => {
  await load(page, './?demo=integrators');
  await openPaused(page, 'integrators', { dt: 1.2, k: 10, m: 1 });
  await page.evaluate(() => window.pantin.step(400));
  const broken = (await page.evaluate(() => window.pantin.call('broken'))) as number[][];
  expect(broken.every((b) => b.length === 2)).toBe(true);
  expect(await page.evaluate(() => window.pantin.exploded())).toMatch(/diverged/);
  await expect(page.locator('#pantin-explosion')).toBeVisible();
  // step refuses until reset; reset clears it
  expect(await page.evaluate(() => window.pantin.step(1))).toBe(0);
  await page.locator('#pantin-explosion button').click();
  expect(await page.evaluate(() => window.pantin.exploded())).toBeNull();
  // below the limits: symplectic Euler stays bounded
  await page.evaluate(() => {
    window.pantin.set('dt', 0.05);
    window.pantin.reset();
    window.pantin.step(2000);
  });
  const b2 = (await page.evaluate(() => window.pantin.call('broken'))) as number[][];
  expect(b2[1]).toEqual([]);
  expect(b2[0]!.length).toBe(2); // explicit Euler always breaks eventually
  noErrors(watch);
});
