// Cloth step time (issue 4): 32², 64², 128², 256², for mass-spring RK2 (dt = 1e-5 s) and XPBD
// (60 Hz frame, 10 substeps × 1 iteration = 10 constraint sweeps), as WASM in Chromium, natively (release CLI) and, for XPBD, as the plain-JS baseline
// (tests/bench/cloth.xpbd-baseline.mjs, run in Node's V8).
// Targets: WASM ≥ 0.6 × native; WASM ≥ 2 × the JS baseline; 128² XPBD ≤ 4 ms per step in WASM.
import { makeCloth } from './cloth.xpbd-baseline.mjs';

export const name = 'cloth';
export const description = 'Cloth ms/step, 10 iterations: WASM in Chromium vs native vs plain JS (XPBD)';

const SIZES = [32, 64, 128, 256];
const SOLVERS = [
  ['ms_rk2', 'mass-spring RK2'],
  ['xpbd', 'XPBD'],
];

function jsBaseline(n, seconds) {
  const c = makeCloth(n, { pin: 'top_edge', iterations: 1, substeps: 10, dt: 1 / 60 });
  const warm = performance.now() + 1000;
  while (performance.now() < warm) c.step();
  let steps = 0;
  const t0 = performance.now();
  while (performance.now() - t0 < seconds * 1000) {
    c.step();
    steps++;
  }
  return (performance.now() - t0) / steps;
}

export async function run(ctx) {
  const rows = [];
  const sec = Math.max(0.5, ctx.seconds / 3);
  for (const n of SIZES) {
    for (const [solver, label] of SOLVERS) {
      // mass-spring needs dt below √(m/k) (5e-5 s at 256²) or it explodes and stops working
      // XPBD: 10 substeps × 1 iteration at 60 Hz (10 sweeps per frame; 1 substep × 10
      // iterations does not converge on a 32-wide cloth and sags past the 10× explosion limit);
      // XPBD hangs from its top edge: from two corners a 128² cloth at 10 sweeps per frame
      // stretches past the 10× limit within 0.4 s, and a benchmark of a blown-up state means nothing
      const dt = solver === 'xpbd' ? 1 / 60 : 1e-5;
      const it = solver === 'xpbd' ? 'iterations=1&substeps=10&pin=top_edge' : 'iterations=10&substeps=1';
      await ctx.page.goto(
        `${ctx.base}?demo=cloth&nx=${n}&ny=${n}&solver_a=${solver}&solver_b=${solver}&${it}&obstacles=none&self_collision=false&dt=${dt}`,
      );
      await ctx.page.waitForFunction(() => typeof window.pantin !== 'undefined');
      const web = await ctx.page.evaluate(async (sec) => {
        await window.pantin.ready();
        window.pantin.pause();
        window.pantin.rendering(false); // no frames while timing: a CPU WebGPU shares the cores with them
        window.pantin.reset();
        return window.pantin.call('bench', sec);
      }, sec);
      if (web.exploded) throw new Error(`cloth bench ${n}² ${solver}: ${web.exploded}`);
      const native = ctx.native(['cloth', 'bench', '--params', JSON.stringify(web.params), '--seconds', String(sec)]);
      const cs = `${n}², ${label}, ${solver === 'xpbd' ? '10 substeps × 1 it.' : '10 it. (unused)'}`;
      rows.push({
        case: cs,
        runner: 'native (release)',
        value: native.ms_per_step,
        unit: 'ms/step',
        ratio: 1,
        baseline: 'native',
      });
      // ratio = speed relative to native (native ms / WASM ms)
      rows.push({
        case: cs,
        runner: 'WASM (Chromium)',
        value: web.ms_per_step,
        unit: 'ms/step',
        ratio: native.ms_per_step / web.ms_per_step,
        baseline: 'native',
        target: 0.6,
      });
      if (solver === 'xpbd') {
        const js = jsBaseline(n, sec);
        rows.push({
          case: cs,
          runner: 'plain JS (Node)',
          value: js,
          unit: 'ms/step',
          ratio: js / web.ms_per_step,
          baseline: 'WASM ÷ JS speed-up',
          target: 2,
        });
        if (n === 128)
          rows.push({
            case: '128² XPBD, 10 sweeps: WASM within 4 ms',
            runner: 'WASM (Chromium)',
            value: web.ms_per_step,
            unit: 'ms/step',
            ratio: 4 / web.ms_per_step,
            baseline: '4 ms',
            target: 1,
          });
      }
    }
  }
  return rows;
}
