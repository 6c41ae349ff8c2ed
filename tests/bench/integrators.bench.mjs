// Integrator lab steps per second (all five methods per step): WASM in Chromium vs native.
// Target (issue 2): WASM ≥ 0.5 × native.
export const name = 'integrators';
export const description = 'IntegratorLab steps/s (5 methods, spring, dt = 1e-3): WASM in Chromium vs native';

export async function run(ctx) {
  const native = ctx.native(['integrators', 'bench', '--seconds', String(ctx.seconds)]);
  await ctx.page.goto(`${ctx.base}?demo=integrators&dt=0.001`);
  await ctx.page.waitForFunction(() => typeof window.pantin !== 'undefined');
  const web = await ctx.page.evaluate(async (seconds) => {
    await window.pantin.ready();
    window.pantin.pause();
    window.pantin.rendering(false); // no frames while timing: a CPU WebGPU shares the cores with them
    // warm up: V8 tiers WASM up over the first seconds
    const until = (t) => performance.now() < t;
    let end = performance.now() + 2500;
    while (until(end)) window.pantin.call('raw_step', 2000);
    let steps = 0;
    const t0 = performance.now();
    end = t0 + seconds * 1000;
    while (until(end)) {
      await window.pantin.call('raw_step', 5000);
      steps += 5000;
    }
    return { steps_per_s: steps / ((performance.now() - t0) / 1000) };
  }, ctx.seconds);
  return [
    {
      case: 'spring, 5 methods',
      runner: 'native (release)',
      value: native.steps_per_s,
      unit: 'steps/s',
      ratio: 1,
      baseline: 'native',
    },
    {
      case: 'spring, 5 methods',
      runner: 'WASM (Chromium)',
      value: web.steps_per_s,
      unit: 'steps/s',
      ratio: web.steps_per_s / native.steps_per_s,
      baseline: 'native',
      target: 0.5,
    },
  ];
}
