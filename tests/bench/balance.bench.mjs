// Balance speed: the DeepMimic ragdoll standing 5 s under each controller (dt 0.2 ms), natively
// (`pantin balance run`, release: its `wall_s` covers the stepping and the summary) and as WASM
// in Chromium (the chapter's `pantin.step(n)`, rendering off: the page's step, with its plot
// point every 1/60 s simulated). Both must end in the same state hash (WASM = native bit for bit).
// Reported: the cost per simulated second, the real-time factor and WASM ÷ native. Each runner
// repeats the case REPEATS times, interleaved, and keeps its fastest run.
export const name = 'balance';
export const description =
  'balance: the ragdoll standing 5 s per controller (dt 0.2 ms): real-time factor and cost, native vs WASM in Chromium';

const SIM_SECONDS = 5;
const REPEATS = 3;
const CONTROLLERS = ['none', 'ankle', 'hip', 'step', 'optimise'];

export async function run(ctx) {
  await ctx.page.goto(`${ctx.base}?demo=balance`);
  await ctx.page.waitForFunction(() => typeof window.pantin !== 'undefined');
  await ctx.page.evaluate(() => window.pantin.ready());
  const rows = [];
  for (const controller of CONTROLLERS) rows.push(...(await runController(ctx, controller)));
  return rows;
}

async function runController(ctx, controller) {
  await ctx.page.evaluate(async (c) => {
    await window.pantin.open('balance', { controller: c });
    window.pantin.pause();
    window.pantin.rendering(false); // no frames while timing
  }, controller);
  const webRun = () =>
    ctx.page.evaluate(async (s) => {
      window.pantin.reset();
      const n = Math.round(s / window.pantin.dt());
      const t0 = performance.now();
      const done = window.pantin.step(n);
      const wall = (performance.now() - t0) / 1000;
      const sum = await window.pantin.call('summary');
      if (done !== n) throw new Error(`the page took ${done} of ${n} steps: ${window.pantin.exploded()}`);
      return { seconds: sum.time, wall, hash: sum.hash };
    }, SIM_SECONDS);
  const nativeRun = () => {
    const v = ctx.native(['balance', 'run', '--controller', controller, '--seconds', String(SIM_SECONDS)]);
    return { seconds: v.time, wall: v.wall_s, hash: v.hash };
  };
  await webRun(); // V8 compiles WASM in tiers: one untimed run first
  const runs = { native: [], web: [] };
  for (let k = 0; k < REPEATS; k++) {
    runs.native.push(nativeRun());
    runs.web.push(await webRun());
  }
  const fastest = (rs) => rs.reduce((a, b) => (b.wall < a.wall ? b : a));
  const [native, web] = [fastest(runs.native), fastest(runs.web)];
  for (const r of [...runs.native, ...runs.web])
    if (r.hash !== native.hash || r.seconds !== native.seconds)
      throw new Error(`a run ended in ${r.hash} at ${r.seconds} s, native in ${native.hash} at ${native.seconds} s`);
  const c = `${controller}, ${SIM_SECONDS} s standing`;
  const factor = (r) => r.seconds / r.wall;
  return [
    { case: c, runner: 'native (release)', value: factor(native), unit: '× real time', ratio: 1, baseline: 'native' },
    {
      case: c,
      runner: 'WASM (Chromium, page step)',
      value: factor(web),
      unit: '× real time',
      ratio: factor(web) / factor(native),
      baseline: 'native',
    },
    {
      case: `${c}, cost`,
      runner: 'native (release)',
      value: (1000 * native.wall) / native.seconds,
      unit: 'ms per simulated s',
    },
    {
      case: `${c}, cost`,
      runner: 'WASM (Chromium, page step)',
      value: (1000 * web.wall) / web.seconds,
      unit: 'ms per simulated s',
    },
  ];
}
