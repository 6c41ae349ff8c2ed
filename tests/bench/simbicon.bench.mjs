// SIMBICON walker speed: the paper's planar biped walking (gait walk, dt 0.1 ms, the paper's
// settings), and the 3D walk on the DeepMimic ragdoll (model=3d, dt 0.2 ms; issue target: at
// least real time in WASM), natively (`pantin simbicon run`, release: its `wall_s` covers the stepping and the
// summary) and as WASM in Chromium (the chapter's `pantin.step(n)`, rendering off: the page's
// step, with its plot point every 1/60 s simulated). Both simulate the same seconds from
// standing and must end in the same state hash (WASM = native bit for bit).
// Reported: simulated seconds per wall-clock second (the real-time factor; the target:
// ≥ 50 in WASM), WASM ÷ native, and the cost per simulated second. Each runner repeats the
// case REPEATS times, interleaved, and keeps its fastest run.
export const name = 'simbicon';
export const description =
  'SIMBICON walkers (2D walk at dt 0.1 ms; 3D walk on the ragdoll at 0.2 ms): real-time factor native vs WASM in Chromium';

const SIM_SECONDS = 10;
const SIM_SECONDS_3D = 5;
const REPEATS = 3;
const TARGET_WASM = 50;

export async function run(ctx) {
  const rows = [];
  for (const [model, seconds, target] of [
    ['2d', SIM_SECONDS, TARGET_WASM],
    ['3d', SIM_SECONDS_3D, 1],
  ])
    rows.push(...(await runModel(ctx, model, seconds, target)));
  return rows;
}

async function runModel(ctx, model, seconds, target) {
  await ctx.page.goto(`${ctx.base}?demo=simbicon&model=${model}`);
  await ctx.page.waitForFunction(() => typeof window.pantin !== 'undefined');
  await ctx.page.evaluate(async (m) => {
    await window.pantin.ready();
    await window.pantin.open('simbicon', { model: m });
    window.pantin.pause();
    window.pantin.rendering(false); // no frames while timing
  }, model);
  /** One timed page run from standing: { seconds, wall, hash }. */
  const webRun = () =>
    ctx.page.evaluate(async (s) => {
      window.pantin.reset();
      const n = Math.round(s / window.pantin.dt());
      const t0 = performance.now();
      const done = window.pantin.step(n);
      const wall = (performance.now() - t0) / 1000;
      if (done !== n) throw new Error(`the page took ${done} of ${n} steps: ${window.pantin.exploded()}`);
      const sum = await window.pantin.call('summary');
      if (sum.fell) throw new Error(`the walk fell at ${sum.fall_time} s`);
      return { seconds: sum.seconds, wall, hash: sum.hash };
    }, seconds);
  const nativeRun = () => {
    const v = ctx.native(['simbicon', 'run', '--model', model, '--seconds', String(seconds)]);
    return { seconds: v.seconds, wall: v.wall_s, hash: v.hash };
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
      throw new Error(
        `a run ended in ${r.hash} after ${r.seconds} s, native in ${native.hash} after ${native.seconds} s`,
      );
  const c = `${model} walk, ${seconds} s from standing`;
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
      case: c,
      runner: 'WASM vs the target',
      value: factor(web),
      unit: '× real time',
      ratio: factor(web) / target,
      baseline: `${target}× real time`,
      target: 1,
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
