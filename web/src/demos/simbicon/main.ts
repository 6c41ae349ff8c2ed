// Chapter 11: SIMBICON walking. The paper's planar biped and its controller run in the Rust core
// (SimbiconLabJs, WASM: core-rs/src/simbicon/); this page forwards the parameters (a live change
// for the gains, rows, ablations and friction; a new walker for those that reset: the gait, the
// terrain, the time step), records the plots, pauses and explains a fall, applies pushes and runs
// the paper's push test on a second walker. Its parts: the panel and plots (panel.ts) and the
// drawing (draw.ts).
import type { DemoContext, DemoInstance, DemoState, ParamValue } from '../../app/types';
import { loadCore } from '../../app/wasm';
import type { SimbiconLabJs, SimbiconReadout } from '../../pkg/pantin_core.js';
import { drawScene } from './draw';
import { createPanel, type PushTestResult } from './panel';

/** The push test's protocol: 10 pushes 5 s apart from t = 5 s, judged up to 4 s after the last. */
const PUSH_TEST_SECONDS = 55;
/** The push test's steps per slice (a slice per timer tick keeps the page responsive). */
const PUSH_TEST_SLICE = 2000;

export async function create(ctx: DemoContext): Promise<DemoInstance> {
  const core = await loadCore();
  const P = ctx.params;
  const table = JSON.parse(core.chapterParams('simbicon')) as { params: { name: string; resets: boolean }[] };
  const resets = new Set(table.params.filter((p) => p.resets).map((p) => p.name));
  let lab: SimbiconLabJs | null = null;
  let last: SimbiconReadout | null = null;
  let frames = 0;
  let disposed = false;
  let pushTestRun: Promise<PushTestResult> | null = null;
  let lastPushTest: PushTestResult | null = null;

  const build = () => {
    lab?.free();
    lab = new core.SimbiconLabJs(JSON.stringify(P));
    last = lab.readout();
  };
  const pushForce = () => (P.push_direction === 'backward' ? -1 : 1) * Number(P.push_force);

  /** Pauses with the reason once the walker fell or stopped. */
  function check() {
    if (!lab || !last || !lab.ended()) return;
    const r = last;
    if (r.stopped) {
      ctx.explode({
        en: `${r.stopped} (dt = ${(1000 * Number(P.dt)).toFixed(3)} ms, ground stiffness ${Number(P.ground_stiffness).toExponential(1)} N/m). Lower dt or the ground stiffness, then reset.`,
        fr: `${r.stopped} (dt = ${(1000 * Number(P.dt)).toFixed(3)} ms, raideur du sol ${Number(P.ground_stiffness).toExponential(1)} N/m). Réduisez dt ou la raideur du sol, puis réinitialisez.`,
      });
      return;
    }
    const push =
      r.fallPush >= 0
        ? (JSON.parse(lab.summary_json()) as { pushes: { time: number; force: number }[] }).pushes[r.fallPush]
        : null;
    const pushEn = push ? ` after the push of ${push.force.toFixed(0)} N at ${push.time.toFixed(2)} s` : '';
    const pushFr = push ? ` après la poussée de ${push.force.toFixed(0)} N à ${push.time.toFixed(2)} s` : '';
    const hintEn = P.balance_feedback ? '' : ' The balance feedback is off: switch it on to see the walk recover.';
    const hintFr = P.balance_feedback
      ? ''
      : ' La rétroaction d’équilibre est coupée : rétablissez-la pour voir la marche se rattraper.';
    ctx.explode(
      {
        en: `It fell at t = ${r.fallTime.toFixed(2)} s in state ${r.fallState}${pushEn}: ${r.fallReason}.${hintEn} Reset to walk again.`,
        fr: `Tombé à t = ${r.fallTime.toFixed(2)} s dans l’état ${r.fallState}${pushFr} : ${r.fallReason}.${hintFr} Réinitialisez pour marcher à nouveau.`,
      },
      { en: 'The biped fell: paused', fr: 'Le bipède est tombé : pause' },
    );
  }

  function push() {
    if (!lab) return;
    lab.push(pushForce(), Number(P.push_duration));
    last = lab.readout();
  }

  /** The paper's protocol on a fresh walker of the same parameters, in slices; resolves with the pushes. */
  function pushTest(): Promise<PushTestResult> {
    if (pushTestRun) return pushTestRun;
    const force = pushForce();
    const duration = Number(P.push_duration);
    const t = new core.SimbiconLabJs(JSON.stringify(P));
    t.paper_protocol(force, duration);
    const total = Math.round(PUSH_TEST_SECONDS / Number(P.dt));
    let done = 0;
    pushTestRun = new Promise<PushTestResult>((resolve, reject) => {
      const slice = () => {
        if (disposed) {
          t.free();
          reject(new Error('the page was closed'));
          return;
        }
        const k = t.step(Math.min(PUSH_TEST_SLICE, total - done));
        done += k;
        if (done < total && !t.ended() && k > 0) {
          panel.pushTest(done / total, null);
          setTimeout(slice, 0);
          return;
        }
        const s = JSON.parse(t.summary_json()) as {
          fell: boolean;
          fall_time: number | null;
          pushes: { time: number; force: number; duration: number; survived: boolean | null }[];
        };
        t.free();
        const result: PushTestResult = {
          force,
          duration,
          pushes: s.pushes,
          survived: s.pushes.filter((p) => p.survived === true).length,
          fell: s.fell,
          fallTime: s.fall_time,
        };
        lastPushTest = result;
        panel.pushTest(null, result);
        resolve(result);
      };
      setTimeout(slice, 0);
    }).finally(() => (pushTestRun = null));
    return pushTestRun;
  }

  build();
  const current = (): SimbiconLabJs | null => lab;
  const panel = createPanel(ctx, { push, pushTest: () => void pushTest() }, current()?.joint_names() ?? []);
  const onKey = (e: KeyboardEvent) => {
    const tag = (e.target as HTMLElement | null)?.tagName;
    if (tag === 'INPUT' || tag === 'SELECT' || tag === 'TEXTAREA') return;
    if (e.key === 'p') push();
  };
  window.addEventListener('keydown', onKey);

  ctx.renderer.camera.yaw = 0.25;
  ctx.renderer.camera.pitch = 0.12;
  ctx.renderer.camera.distance = 3.6;
  ctx.renderer.camera.target = [0, 0.9, 0];

  const inst: DemoInstance = {
    dt: () => Number(P.dt),
    step(n) {
      if (!lab) return;
      // about 60 plot points per simulated second
      const every = Math.max(1, Math.round(1 / 60 / Number(P.dt)));
      const limit = lab.torque_limit();
      let left = n;
      while (left > 0) {
        const k = lab.step(Math.min(left, every));
        left -= k;
        last = lab.readout();
        panel.record(last, limit);
        if (lab.ended()) break;
      }
      check();
    },
    reset() {
      build();
      panel.clearPlots();
      panel.update(lab);
    },
    paramChanged(key: string, value: ParamValue) {
      if (resets.has(key)) {
        build();
        panel.clearPlots();
      } else lab?.set(key, JSON.stringify(value));
      panel.update(lab);
    },
    frame() {
      if (++frames % 6 === 0) panel.update(lab);
    },
    render() {
      drawScene(ctx, lab, last);
    },
    time: () => lab?.time() ?? 0,
    getState(): DemoState {
      const r = last;
      if (!r) return { t: 0 };
      return {
        t: r.time,
        steps: r.steps,
        state: r.state,
        stance: r.stance,
        d: r.d,
        v: r.v,
        targets: r.targets,
        tau: r.tau,
        com: r.com,
        trunk: r.trunk,
        distance: r.distance,
        footfalls: r.footfalls,
        fallTime: r.fallTime,
      };
    },
    setState() {
      throw new Error('simbicon: the state lives in the core; reset, or change a parameter');
    },
    actions: {
      /** The walker now (SimbiconReadout, arrays as plain arrays). */
      readout: () => {
        const r = lab?.readout();
        return r && { ...r, targets: [...r.targets], tau: [...r.tau], maxTau: [...r.maxTau], com: [...r.com] };
      },
      /** The same JSON as `pantin simbicon run` prints (without the wall-clock fields). */
      summary: () => (lab ? JSON.parse(lab.summary_json()) : null),
      /** FNV-1a 64 of every step's state (the CLI's `hash` for the same parameters and steps). */
      hash: () => lab?.hash() ?? '',
      /** A push now with the panel's force, duration and direction. */
      push: () => push(),
      /** Runs the paper's push test on a fresh walker; resolves with its result. */
      pushTest: () => pushTest(),
      lastPushTest: () => lastPushTest,
      /** Points pushed to each plot since the last reset. */
      plotPoints: () => panel.points(),
      /** The number of FSM states of the gait (2 N). */
      states: () => lab?.n_states() ?? 0,
    },
    dispose() {
      disposed = true;
      window.removeEventListener('keydown', onKey);
      lab?.free();
      lab = null;
    },
  };
  panel.update(lab);
  return inst;
}
