// Ragdoll step time (issue 5, item 9): 1, 10 and 100 ragdolls of the DeepMimic humanoid (the walk's
// first frame) dropped from 1 m on a grid 1.5 m apart, passive, 60 Hz, 4 solver iterations, for
// rapier's two joint formulations: natively (`pantin ragdoll bench`, release), as WASM in Chromium
// (`pantin.call('bench', …)` in the ragdoll chapter, rendering off) and in pybullet 3.2.7 (Bullet,
// the engine of the course's practical) with the same ragdoll rebuilt from `pantin ragdoll
// describe` (validation/ragdoll/bullet.py: multibody ↔ rapier's multibody joints, maximal ↔
// rapier's impulse joints; what differs is listed there).
// Each run simulates the same 2 s (120 steps: fall, impact, rest), so every runner does the same work.
// Runs of 1 and 10 ragdolls are short (0.1–0.7 s), so one scheduler hiccup moves them by tens of
// per cent: each runner repeats them REPEATS times, interleaved, and keeps its fastest run (the
// same rule for every runner). 100 ragdolls run once (several seconds each).
// Targets: WASM ≥ 0.5 × native speed; 100 ragdolls within 16 ms per step natively.
import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { join } from 'node:path';

export const name = 'ragdoll';
export const description =
  'Ragdoll ms/step at 60 Hz, 1/10/100 ragdolls: native vs WASM in Chromium vs pybullet (Bullet)';

const COUNTS = [1, 10, 100];
// [rapier formulation, pybullet's equivalent]
const FORMULATIONS = [
  ['impulse', 'maximal'],
  ['multibody', 'multibody'],
];
const ITERATIONS = 4;
const SIM_SECONDS = 2;
const DT = 1 / 60;
const REPEATS = 5;
/** The run with the smallest ms_per_step. */
const fastest = (runs) => runs.reduce((a, b) => (b.ms_per_step < a.ms_per_step ? b : a));

export async function run(ctx) {
  const bvh = join(ctx.root, 'web', 'public', 'motions', 'walk.bvh');
  if (!existsSync(bvh)) throw new Error(`${bvh} is missing: run node scripts/motion-library.mjs`);
  const py = join(ctx.root, '.venv', 'bin', 'python');
  const cli = join(ctx.root, 'target', 'release', 'pantin');

  await ctx.page.goto(`${ctx.base}?demo=ragdoll`);
  await ctx.page.waitForFunction(() => typeof window.pantin !== 'undefined');
  await ctx.page.evaluate(async () => {
    await window.pantin.ready();
    window.pantin.pause();
    window.pantin.rendering(false); // no frames while timing: a CPU WebGPU shares the cores with them
  });

  // V8 compiles WASM in tiers: one untimed run per formulation first
  for (const [formulation] of FORMULATIONS) {
    await ctx.page.evaluate((o) => window.pantin.call('bench', o), {
      count: 4,
      seconds: 1,
      formulation,
      iterations: ITERATIONS,
      dt: DT,
    });
  }
  const rows = [];
  for (const count of COUNTS) {
    for (const [formulation, bullet] of FORMULATIONS) {
      const cs = `${count} ragdoll${count > 1 ? 's' : ''}, ${formulation}, ${ITERATIONS} it.`;
      const args = [
        '--count',
        String(count),
        '--seconds',
        String(SIM_SECONDS),
        '--formulation',
        formulation,
        '--iterations',
        String(ITERATIONS),
        '--dt',
        String(DT),
      ];
      const runs = { native: [], web: [], bullet: [] };
      for (let k = 0; k < (count <= 10 ? REPEATS : 1); k++) {
        runs.native.push(ctx.native(['ragdoll', 'bench', '--bvh', bvh, ...args]));
        runs.web.push(
          await ctx.page.evaluate((o) => window.pantin.call('bench', o), {
            count,
            seconds: SIM_SECONDS,
            formulation,
            iterations: ITERATIONS,
            dt: DT,
          }),
        );
        const pb = spawnSync(
          py,
          [
            '-m',
            'validation',
            'ragdoll',
            'bench',
            '--bvh',
            bvh,
            '--pantin',
            cli,
            ...args.map((a) => (a === formulation ? bullet : a)),
          ],
          { cwd: ctx.root, encoding: 'utf8' },
        );
        if (pb.status !== 0) throw new Error(`pybullet ragdoll bench failed: ${pb.stderr}`);
        runs.bullet.push(JSON.parse(pb.stdout.trim().split('\n').pop()));
      }
      const [native, web, bulletRun] = [fastest(runs.native), fastest(runs.web), fastest(runs.bullet)];
      for (const [who, r] of [
        ['WASM', web],
        ['pybullet', bulletRun],
      ]) {
        // the same ragdolls, the same number of steps, or the comparison means nothing
        if (r.bodies !== native.bodies || r.count !== count || r.steps !== native.steps) {
          throw new Error(
            `${cs}: ${who} ran ${r.count} ragdolls / ${r.bodies} bodies / ${r.steps} steps, native ${native.count} / ${native.bodies} / ${native.steps}`,
          );
        }
      }
      // the same trajectory too: the core promises WASM = native bit for bit
      if (web.hash !== native.hash)
        throw new Error(`${cs}: WASM state hash ${web.hash} differs from native ${native.hash}`);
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
        target: 0.5,
      });
      // ratio = native's speed-up over Bullet (pybullet ms / native ms)
      rows.push({
        case: cs,
        runner: `pybullet 3.2.7 (${bullet})`,
        value: bulletRun.ms_per_step,
        unit: 'ms/step',
        ratio: bulletRun.ms_per_step / native.ms_per_step,
        baseline: 'pybullet ÷ native',
      });
      if (count === 100) {
        rows.push({
          case: `100 ragdolls, ${formulation}: native within 16 ms`,
          runner: 'native (release)',
          value: native.ms_per_step,
          unit: 'ms/step',
          ratio: 16 / native.ms_per_step,
          baseline: '16 ms',
          target: 1,
        });
      }
    }
  }
  return rows;
}
