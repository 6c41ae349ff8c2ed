// PD tracking step time: the ragdoll of the ragdoll chapter (DeepMimic humanoid, 13 bodies) tracking
// the walk, natively (`pantin pd_tracking bench`, release) and as WASM in Chromium (the chapter's
// `pantin.step(n)`, rendering off), on the same clip, steps, dt, mode and root:
// - explicit PD torques with the hand of god at the chapter's default dt (1/2000 s);
// - rapier's motors with the hand of god at 240 Hz;
// - rapier's motors with a physical root at 60 Hz (the ragdoll falls: ground contacts).
// Each run simulates the same 2 s from the clip's start, so both runners do the same work: the
// page's parameters are read back (`pantin.call('coreParams')`, the core's own values after the
// page's clamping) and handed to the native bench as --params, and the state hash after the run
// must be the same on both (`pantin.call('hash')` vs the bench's `hash`, which equals `pantin
// pd_tracking track`'s for the same options).
// What differs: the page's step is the transport's (the chapter's step plus one plot point per
// 1/60 s simulated and the panel's bookkeeping), the native one only the lab's step.
// Runs are short (0.1–0.5 s), so each runner repeats each case REPEATS times, interleaved, and
// keeps its fastest run (the rule of ragdoll.bench.mjs). No target is stated for this chapter.
import { existsSync } from 'node:fs';
import { join } from 'node:path';

export const name = 'pd_tracking';
export const description =
  'PD tracking ms/step (walk, 13 bodies), explicit PD and rapier motors: native vs WASM in Chromium';

const SIM_SECONDS = 2;
/** [case label, page parameters (the chapter's keys)] */
const CASES = [
  ['explicit PD, hand of god, dt 1/2000', { mode: 'explicit', root: 'hand_of_god', dt: 1 / 2000 }],
  ['motors, hand of god, dt 1/240', { mode: 'motors', root: 'hand_of_god', dt: 1 / 240 }],
  ['motors, physical root, dt 1/60', { mode: 'motors', root: 'physical', dt: 1 / 60 }],
];
const REPEATS = 5;
/** The run with the smallest ms_per_step. */
const fastest = (runs) => runs.reduce((a, b) => (b.ms_per_step < a.ms_per_step ? b : a));

export async function run(ctx) {
  const bvh = join(ctx.root, 'web', 'public', 'motions', 'walk.bvh');
  if (!existsSync(bvh)) throw new Error(`${bvh} is missing: run node scripts/motion-library.mjs`);

  await ctx.page.goto(`${ctx.base}?demo=pd_tracking`);
  await ctx.page.waitForFunction(() => typeof window.pantin !== 'undefined');
  await ctx.page.evaluate(async () => {
    await window.pantin.ready();
    window.pantin.pause();
    window.pantin.rendering(false); // no frames while timing: a CPU WebGPU shares the cores with them
  });

  // A new lab for every timed run, on both sides. A reset puts the bodies back on the mocap but
  // keeps rapier's contact and solver caches of the run before (and a lab whose dt changed after
  // it had stepped keeps more): measured, motors with a physical root at 60 Hz gave another hash
  // after every reset, and explicit PD at 1/2000 s then motors at 1/240 s another than a new lab's.
  // So the page opens the chapter with each case's parameters (validated and clamped as from a
  // URL) and rebuilds the tracker before each run (`pantin.call('load', 'walk')`, untimed), and
  // the native bench times a new lab after its warm-up; every run's hash is then checked.
  /** Opens the chapter with the case's parameters; returns the core's parameters for --params. */
  const configure = (params) =>
    ctx.page.evaluate(async (p) => {
      await window.pantin.open('pd_tracking', p);
      window.pantin.pause();
      window.pantin.rendering(false);
      if (window.pantin.params().clip !== 'walk') throw new Error(`the chapter opened ${window.pantin.params().clip}`);
      window.pantin.reset();
      return await window.pantin.call('coreParams');
    }, params);
  /** One timed page run of a new tracker from the clip's start: { steps, ms_per_step, hash }. */
  const webRun = (steps) =>
    ctx.page.evaluate(async (n) => {
      if (!(await window.pantin.call('load', 'walk'))) throw new Error(`walk: ${await window.pantin.call('error')}`);
      window.pantin.reset();
      const t0 = performance.now();
      const done = window.pantin.step(n);
      const ms = performance.now() - t0;
      const why = window.pantin.exploded();
      if (done !== n || why) throw new Error(`the page stopped after ${done} of ${n} steps: ${why}`);
      const summary = await window.pantin.call('summary');
      if (summary.steps !== n) throw new Error(`the lab took ${summary.steps} steps, not ${n}`);
      return { steps: n, ms_per_step: ms / n, hash: await window.pantin.call('hash') };
    }, steps);

  const rows = [];
  for (const [cs, params] of CASES) {
    const core = await configure(params);
    const steps = Math.round(SIM_SECONDS / core.dt);
    // V8 compiles WASM in tiers: one untimed page run first (the native bench warms up itself)
    await webRun(steps);
    const args = ['pd_tracking', 'bench', '--bvh', bvh, '--steps', String(steps), '--params', JSON.stringify(core)];
    const runs = { native: [], web: [] };
    for (let k = 0; k < REPEATS; k++) {
      runs.native.push(ctx.native(args));
      runs.web.push(await webRun(steps));
    }
    const [native, web] = [fastest(runs.native), fastest(runs.web)];
    // the same case, the same number of steps, or the comparison means nothing
    if (native.mode !== params.mode || native.root !== params.root || native.dt !== core.dt || native.steps !== steps) {
      throw new Error(
        `${cs}: native ran ${native.mode} / ${native.root} / dt ${native.dt} / ${native.steps} steps, asked ${params.mode} / ${params.root} / dt ${core.dt} / ${steps}`,
      );
    }
    // the same trajectory too: the core promises WASM = native bit for bit, run after run
    for (const r of [...runs.native, ...runs.web]) {
      if (r.hash !== native.hash)
        throw new Error(`${cs}: state hash ${r.hash} differs from native's ${native.hash} after ${steps} steps`);
    }
    const c = `${cs}, ${SIM_SECONDS} s`;
    rows.push({
      case: c,
      runner: 'native (release)',
      value: native.ms_per_step,
      unit: 'ms/step',
      ratio: 1,
      baseline: 'native',
    });
    // ratio = speed relative to native (native ms / WASM ms)
    rows.push({
      case: c,
      runner: 'WASM (Chromium, page step)',
      value: web.ms_per_step,
      unit: 'ms/step',
      ratio: native.ms_per_step / web.ms_per_step,
      baseline: 'native',
    });
  }
  return rows;
}
