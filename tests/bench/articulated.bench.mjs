// Articulated bodies: ms per step of n-link pendulum chains (n = 10, 50, 200; hinge and ball
// joints; h = 1 ms, symplectic Euler, released from rest at 1 rad) for each method of the
// chapter: natively (`pantin articulated bench`, release: best of three timings), as WASM in
// Chromium (`pantin.call('bench', …)` in the articulated chapter, rendering off: step_run timed
// with performance.now(), best of five batches) and, as the outside reference, pybullet 3.2.7's
// multibody (Featherstone's ABA in Bullet) on the same chain (`python -m validation articulated
// bench`). Ratios, each against a baseline measured in the same run: WASM ÷ native speed, ABA's
// speed-up over the dense CRBA + Cholesky and over rapier's multibody, pybullet ÷ native ABA.
// The slopes of log(ms) against log(n) between 50 and 200 say the orders: ≈ 1 for ABA and
// Baraff, 2–3 for the dense solve.
import { spawnSync } from 'node:child_process';
import { join } from 'node:path';

export const name = 'articulated';
export const description =
  'Articulated chains, ms/step at n = 10/50/200 (hinge, ball): ABA, Baraff, CRBA, rapier; native vs WASM vs pybullet';

const NS = [10, 50, 200];
const JOINTS = ['hinge', 'ball'];
const METHODS = ['aba', 'baraff', 'crba', 'rapier-multibody', 'rapier-impulse'];
const DT = 0.001;

function slope(pts) {
  const xs = pts.map(([n]) => Math.log(n));
  const ys = pts.map(([, ms]) => Math.log(ms));
  const mx = xs.reduce((a, b) => a + b, 0) / xs.length;
  const my = ys.reduce((a, b) => a + b, 0) / ys.length;
  let sxy = 0;
  let sxx = 0;
  xs.forEach((x, i) => {
    sxy += (x - mx) * (ys[i] - my);
    sxx += (x - mx) ** 2;
  });
  return sxy / sxx;
}

export async function run(ctx) {
  const py = join(ctx.root, '.venv', 'bin', 'python');
  await ctx.page.goto(`${ctx.base}?demo=articulated`);
  await ctx.page.waitForFunction(() => typeof window.pantin !== 'undefined');
  await ctx.page.evaluate(async () => {
    await window.pantin.ready();
    window.pantin.pause();
    window.pantin.rendering(false); // no frames while timing: a CPU WebGPU shares the cores with them
  });
  const seconds = Math.max(0.3, 0.3 * ctx.seconds);
  const rows = [];
  const failed = [];
  for (const joint of JOINTS) {
    // one CLI call per point: a method that fails at one n (rapier's multibody runs away on 200
    // hinges of 7.5 mm) must not lose the others; its failure is a row of its own
    const native = { rows: [] };
    for (const m of METHODS)
      for (const n of NS) {
        try {
          const r = ctx.native([
            'articulated',
            'bench',
            '--methods',
            m,
            '--n',
            String(n),
            '--joint',
            joint,
            '--seconds',
            String(seconds),
          ]);
          native.rows.push(...r.rows);
        } catch (e) {
          failed.push(
            `native chain:${n} ${joint} ${m}: ${String(e.message)
              .split('\n')[0]
              .replace(/^.*error: /, '')}`,
          );
        }
      }
    const web = await ctx.page.evaluate((o) => window.pantin.call('bench', o), {
      joint,
      ns: NS,
      methods: METHODS,
      budgetMs: 1000 * seconds,
      skipAboveMs: 5000,
      params: { dt: DT },
    });
    const pb = spawnSync(
      py,
      [
        '-m',
        'validation',
        'articulated',
        'bench',
        '--mechanism',
        'chain',
        '--joint',
        joint,
        '--n',
        NS.join(','),
        '--steps',
        '200',
        '--dt',
        String(DT),
      ],
      { cwd: ctx.root, encoding: 'utf8' },
    );
    if (pb.status !== 0) throw new Error(`pybullet articulated bench failed: ${pb.stderr}`);
    const bullet = JSON.parse(pb.stdout.trim().split('\n').pop());

    const nat = (m, n) => native.rows.find((r) => r.method === m && r.n === n);
    const wasm = (m, n) => web.rows.find((r) => r.method === m && r.n === n);
    for (const n of NS) {
      for (const m of METHODS) {
        const a = nat(m, n);
        const w = wasm(m, n);
        if (w?.skipped) failed.push(`WASM chain:${n} ${joint} ${m}: ${w.skipped}`);
        // a native run that stopped is a row of `pantin articulated bench` with its reason
        if (a?.failed) failed.push(`native chain:${n} ${joint} ${m}: ${a.failed}`);
        if (!a?.ms_per_step) continue;
        if (w && w.nv && w.nv !== a.nv) throw new Error(`${m} n=${n}: WASM has ${w.nv} dof, native ${a.nv}`);
        const cs = `chain:${n} ${joint}, ${m}`;
        rows.push({
          case: cs,
          runner: 'native (release)',
          value: a.ms_per_step,
          unit: 'ms/step',
          ratio: 1,
          baseline: 'native',
        });
        if (w?.ms_per_step)
          rows.push({
            case: cs,
            runner: 'WASM (Chromium)',
            value: w.ms_per_step,
            unit: 'ms/step',
            ratio: a.ms_per_step / w.ms_per_step, // speed relative to native
            baseline: 'native',
            target: 0.5,
          });
      }
      const aba = nat('aba', n)?.ms_per_step;
      if (!aba) continue;
      const cs = `chain:${n} ${joint}`;
      for (const [m, runner] of [
        ['crba', 'ABA ÷ dense (native)'],
        ['rapier-multibody', 'ABA ÷ rapier multibody (native)'],
      ]) {
        const other = nat(m, n)?.ms_per_step;
        // ABA's speed-up over the other method
        if (other)
          rows.push({
            case: cs,
            runner,
            value: aba,
            unit: 'ms/step',
            ratio: other / aba,
            baseline: `${m} ms ÷ aba ms`,
          });
      }
      const wa = wasm('aba', n)?.ms_per_step;
      const wc = wasm('crba', n)?.ms_per_step;
      if (wa && wc)
        rows.push({
          case: cs,
          runner: 'ABA ÷ dense (WASM)',
          value: wa,
          unit: 'ms/step',
          ratio: wc / wa,
          baseline: 'crba ms ÷ aba ms',
        });
      const b = bullet.rows.find((r) => r.n === n && r.joint === joint);
      if (b)
        rows.push({
          case: cs,
          runner: `${bullet.engine} multibody`,
          value: b.ms_per_step,
          unit: 'ms/step',
          ratio: b.ms_per_step / aba, // how much slower Bullet's ABA is than ours, natively
          baseline: 'pybullet ÷ native ABA',
        });
    }
    for (const m of METHODS) {
      const pts = (f) => NS.filter((n) => n >= 50 && f(m, n)?.ms_per_step).map((n) => [n, f(m, n).ms_per_step]);
      for (const [runner, f] of [
        ['native (release)', nat],
        ['WASM (Chromium)', wasm],
      ]) {
        const p = pts(f);
        if (p.length >= 2)
          rows.push({ case: `slope n=50..200 ${joint}, ${m}`, runner, value: slope(p), unit: 'log-log slope' });
      }
    }
    const bp = NS.filter((n) => n >= 50)
      .map((n) => bullet.rows.find((r) => r.n === n && r.joint === joint))
      .filter(Boolean)
      .map((r) => [r.n, r.ms_per_step]);
    if (bp.length >= 2)
      rows.push({
        case: `slope n=50..200 ${joint}, pybullet`,
        runner: `${bullet.engine} multibody`,
        value: slope(bp),
        unit: 'log-log slope',
      });
  }
  // what could not be timed is said, not hidden
  for (const f of failed) console.log(`  [articulated] not timed: ${f}`);
  return rows;
}
