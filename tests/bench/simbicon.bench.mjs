// SIMBICON walker speed: the paper's planar biped walking (gait walk, dt 0.1 ms, the paper's
// settings), natively (`pantin simbicon run`, release: its `wall_s` covers the stepping and the
// summary) and as WASM in Chromium (the chapter's `pantin.step(n)`, rendering off: the page's
// step, with its plot point every 1/60 s simulated). Both simulate the same seconds from
// standing and must end in the same state hash (WASM = native bit for bit).
// Reported: simulated seconds per wall-clock second (the real-time factor; the target:
// ≥ 50 in WASM), WASM ÷ native, and the cost per simulated second. Each runner repeats the
// case REPEATS times, interleaved, and keeps its fastest run.
export const name = 'simbicon';
export const description = 'SIMBICON 2D walker, walk at dt 0.1 ms: real-time factor native vs WASM in Chromium';

const SIM_SECONDS = 10;
const REPEATS = 3;
const TARGET_WASM = 50;

export async function run(ctx) {
  await ctx.page.goto(`${ctx.base}?demo=simbicon`);
  await ctx.page.waitForFunction(() => typeof window.pantin !== 'undefined');
  await ctx.page.evaluate(async () => {
    await window.pantin.ready();
    await window.pantin.open('simbicon', {});
    window.pantin.pause();
    window.pantin.rendering(false); // no frames while timing
  });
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
    }, SIM_SECONDS);
  const nativeRun = () => {
    const v = ctx.native(['simbicon', 'run', '--seconds', String(SIM_SECONDS)]);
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
  const c = `walk, ${SIM_SECONDS} s from standing`;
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
      ratio: factor(web) / TARGET_WASM,
      baseline: `${TARGET_WASM}× real time`,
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
