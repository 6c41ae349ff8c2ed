// Shallow water, slides scheme, drop in a pool, fixed dt: steps/s and Mcell-steps/s of WGSL in
// Chromium, native wgpu, OpenCL on PoCL and vectorised numpy, side by side at 128²..1024², each
// also as a fraction of a copy kernel's bandwidth on its own device (bytes/cell/step counted from
// the kernels: 52 B for the slides scheme — advect 24, fused height + velocity with the walls
// 28 — see core-rs water::runner::bytes_per_cell_step).
// Targets: WGSL in the browser ≥ 1.5× numpy from 256² up (issue 17; it was ≥ 1× in issue 3, and
// numpy is now validation/shallow_water/fast_numpy.py, the fastest numpy of the step we have);
// OpenCL (PoCL) and native wgpu (lavapipe) ≥ 40 % of their device's copy bandwidth at 1024²;
// ≥ 50 % on a GPU (not measured here: no GPU was lent; SwiftShader and lavapipe are CPUs).
import { spawnSync } from 'node:child_process';
import { join } from 'node:path';

export const name = 'shallow_water';
export const description =
  'shallow water (slides scheme) steps/s: WGSL in Chromium, native wgpu, OpenCL (PoCL), numpy; fraction of copy bandwidth';

const SIZES = [128, 256, 512, 1024];
// SwiftShader and numpy share the 2 cores with the OS: back-to-back runs of the same runner on a
// quiet machine moved by up to 30 % (256² WGSL 60–85 steps/s). Each runner runs ROUNDS times,
// the runners interleaved, and each keeps its fastest round (the same rule for all four).
const ROUNDS = 3;
const fastest = (runs) => runs.reduce((a, b) => (b.steps_per_s > a.steps_per_s ? b : a));

function oracle(ctx, n, numpy) {
  const py = join(ctx.root, '.venv', 'bin', 'python');
  const args = ['-m', 'validation.shallow_water.bench', '--n', String(n), '--seconds', String(ctx.seconds)];
  if (numpy) args.push('--numpy');
  const r = spawnSync(py, args, { cwd: ctx.root, encoding: 'utf8' });
  if (r.status !== 0) throw new Error(`validation.shallow_water.bench ${args.join(' ')}: ${r.stderr}`);
  return JSON.parse(r.stdout);
}

async function browser(ctx, n) {
  await ctx.page.goto(
    `${ctx.base}?demo=shallow_water&preset=drop&grid=${n}&scheme=slides&auto_dt=0&dt=${(0.2 * (8 / n)) / Math.sqrt(9.81 * 1.1)}`,
  );
  await ctx.page.waitForFunction(() => typeof window.pantin !== 'undefined');
  return ctx.page.evaluate(
    async ([n, seconds]) => {
      await window.pantin.ready();
      window.pantin.pause();
      await window.pantin.call('draw', false); // the solver alone on the GPU queue
      window.pantin.rendering(false); // and no frames at all: SwiftShader shares the CPU with them
      await window.pantin.call('timeSteps', 4); // warm-up (pipeline compilation)
      let batch = 1;
      let steps = 0;
      let secs = 0;
      while (secs < seconds) {
        const perStep = await window.pantin.call('timeSteps', batch);
        secs += perStep * batch;
        steps += batch;
        if (perStep * batch < 0.2) batch = Math.min(batch * 2, 256);
      }
      const bytes = await window.pantin.call('bytesPerCellStep');
      const copy = await window.pantin.call('copyBandwidth', (n * n * bytes) / 2);
      return { steps_per_s: steps / secs, bytes_per_cell_step: bytes, copy_bandwidth_bytes_per_s: copy };
    },
    [n, ctx.seconds],
  );
}

export async function run(ctx) {
  const rows = [];
  for (const n of SIZES) {
    const cells = n * n;
    const runs = { np: [], cl: [], nat: [], web: [] };
    for (let k = 0; k < ROUNDS; k++) {
      runs.np.push(oracle(ctx, n, true));
      runs.cl.push(oracle(ctx, n, false));
      runs.nat.push(ctx.native(['shallow_water', '--bench', '--n', String(n), '--seconds', String(ctx.seconds)]));
      runs.web.push(await browser(ctx, n));
    }
    const [np_, cl, nat, web] = [fastest(runs.np), fastest(runs.cl), fastest(runs.nat), fastest(runs.web)];
    web.fraction_of_copy = (web.steps_per_s * cells * web.bytes_per_cell_step) / web.copy_bandwidth_bytes_per_s;
    const runners = [
      ['numpy (vectorised)', np_],
      ['OpenCL (PoCL)', cl],
      [`native wgpu (${nat.adapter.split(' ')[0]})`, nat],
      ['WGSL (Chromium)', web],
    ];
    for (const [runner, r] of runners) {
      const isWeb = runner.startsWith('WGSL');
      rows.push({
        case: `${n}² steps/s`,
        runner,
        value: r.steps_per_s,
        unit: 'steps/s',
        ratio: r.steps_per_s / np_.steps_per_s,
        baseline: 'numpy',
        ...(isWeb && n >= 256 ? { target: 1.5 } : {}),
      });
      rows.push({ case: `${n}² Mcell-steps/s`, runner, value: (r.steps_per_s * cells) / 1e6, unit: 'Mcell-steps/s' });
      const cpuTarget = n === 1024 && (runner.startsWith('OpenCL') || runner.startsWith('native'));
      rows.push({
        case: `${n}² of copy bandwidth`,
        runner,
        value: r.fraction_of_copy,
        ...(cpuTarget ? { ratio: r.fraction_of_copy, baseline: 'copy kernel', target: 0.4 } : {}),
        unit: `fraction (copy ${(r.copy_bandwidth_bytes_per_s / 1e9).toPrecision(3)} GB/s; GPU target 0.5 not measured on a GPU)`,
      });
    }
  }
  return rows;
}
