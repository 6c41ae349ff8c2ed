// Chapter 11: SIMBICON walking. Two scenes, both run in the Rust core (WASM,
// core-rs/src/simbicon/): the paper's planar biped (SimbiconLabJs) and the paper's 3D walk on the
// DeepMimic ragdoll (SimbiconLab3dJs, model=3d, on the library's walk clip). This page forwards
// the parameters (a live change for the gains, rows, ablations and friction; a new walker for
// those that reset: the scene, the gait, the terrain, the time step), records the plots, pauses
// and explains a fall, applies pushes and runs the paper's push test (2D) on a second walker.
// Its parts: the two scenes behind one read-out (view.ts), the panel and plots (panel.ts) and the
// drawing (draw.ts).
import type { DemoContext, DemoInstance, DemoState, ParamValue } from '../../app/types';
import { loadCore } from '../../app/wasm';
import { libraryClip } from '../../app/motions';
import { drawScene, drawScene3d } from './draw';
import { createPanel, type PushTestResult } from './panel';
import { viewOf, type Scene, type View } from './view';

/** The push test's protocol: 10 pushes 5 s apart from t = 5 s, judged up to 4 s after the last. */
const PUSH_TEST_SECONDS = 55;
/** The push test's steps per slice (a slice per timer tick keeps the page responsive). */
const PUSH_TEST_SLICE = 2000;

export async function create(ctx: DemoContext): Promise<DemoInstance> {
  const core = await loadCore();
  const P = ctx.params;
  const table = JSON.parse(core.chapterParams('simbicon')) as { params: { name: string; resets: boolean }[] };
  const resets = new Set(table.params.filter((p) => p.resets).map((p) => p.name));
  let scene: Scene | null = null;
  let last: View | null = null;
  /** The library's walk (the 3D walker's body), fetched when the 3D scene first opens. */
  let walkText: string | null = null;
  let frames = 0;
  let disposed = false;
  let pushTestRun: Promise<PushTestResult> | null = null;
  let lastPushTest: PushTestResult | null = null;

  const build = () => {
    scene?.lab.free();
    scene = null;
    scene =
      P.model === '3d'
        ? { kind: '3d', lab: new core.SimbiconLab3dJs(JSON.stringify(P), 'walk', walkText ?? '') }
        : { kind: '2d', lab: new core.SimbiconLabJs(JSON.stringify(P)) };
    last = viewOf(scene);
  };
  /** Builds the scene, fetching the walk clip first for the 3D one. */
  const rebuild = async () => {
    if (P.model === '3d' && walkText === null) walkText = (await libraryClip('walk')).text;
    build();
    if (P.model === '3d' && P.gait !== 'walk')
      ctx.notice({
        en: `The 3D scene walks the paper's 3D walk: the gait (${String(P.gait)}), kp, kd, the torque limit, the rows and the frame ablations are the planar biped's.`,
        fr: `La scène 3D marche selon la marche 3D de l’article : l’allure (${String(P.gait)}), kp, kd, le couple max, les lignes et les ablations de repère sont ceux du bipède plan.`,
      });
  };
  /** The push of the panel: sagittal and lateral newtons (lateral pushes exist in 3D only). */
  const pushForces = (): [number, number] => {
    const f = Number(P.push_force);
    switch (P.push_direction) {
      case 'backward':
        return [-f, 0];
      case 'left':
        return [0, -f];
      case 'right':
        return [0, f];
      default:
        return [f, 0];
    }
  };

  /** Pauses with the reason once the walker fell or stopped. */
  function check() {
    if (!scene || !last || !scene.lab.ended()) return;
    const r = last;
    if (r.stopped) {
      ctx.explode({
        en: `${r.stopped} (dt = ${(1000 * Number(P.dt)).toFixed(3)} ms, ground stiffness ${Number(P.ground_stiffness).toExponential(1)} N/m). Lower dt or the ground stiffness, then reset.`,
        fr: `${r.stopped} (dt = ${(1000 * Number(P.dt)).toFixed(3)} ms, raideur du sol ${Number(P.ground_stiffness).toExponential(1)} N/m). Réduisez dt ou la raideur du sol, puis réinitialisez.`,
      });
      return;
    }
    const pushes = (
      JSON.parse(scene.lab.summary_json()) as {
        pushes: { time: number; force?: number; sagittal?: number; lateral?: number }[];
      }
    ).pushes;
    const push = r.fallPush >= 0 ? pushes[r.fallPush] : undefined;
    const pushN = push ? (push.force ?? Math.hypot(push.sagittal ?? 0, push.lateral ?? 0)).toFixed(0) : '';
    const pushEn = push ? ` after the push of ${pushN} N at ${push.time.toFixed(2)} s` : '';
    const pushFr = push ? ` après la poussée de ${pushN} N à ${push.time.toFixed(2)} s` : '';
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
    if (!scene) return;
    const [sag, lat] = pushForces();
    const dur = Number(P.push_duration);
    if (scene.kind === '3d') scene.lab.push(sag, lat, dur);
    else if (lat !== 0)
      ctx.notice({
        en: 'The planar biped has no sideways: push it forward or backward (left and right are the 3D scene’s).',
        fr: 'Le bipède plan n’a pas de côté : poussez-le vers l’avant ou l’arrière (gauche et droite sont pour la scène 3D).',
      });
    else scene.lab.push(sag, dur);
    last = viewOf(scene);
  }

  /** The paper's protocol on a fresh walker of the same parameters, in slices; resolves with the pushes. */
  function pushTest(): Promise<PushTestResult> {
    if (pushTestRun) return pushTestRun;
    if (P.model === '3d')
      return Promise.reject(
        new Error(
          'the push test runs the paper’s 2D protocol: `pantin simbicon run --model 3d --push paper3d` is the 3D one',
        ),
      );
    const [force] = pushForces();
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

  await rebuild();
  const panel = createPanel(ctx, { push, pushTest: () => void pushTest().catch((e: Error) => ctx.notice(e.message)) });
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
      const sc = scene;
      if (!sc) return;
      // about 60 plot points per simulated second
      const every = Math.max(1, Math.round(1 / 60 / Number(P.dt)));
      let left = n;
      while (left > 0) {
        const k = sc.lab.step(Math.min(left, every));
        left -= k;
        last = viewOf(sc);
        panel.record(last);
        if (sc.lab.ended()) break;
      }
      check();
    },
    reset() {
      build();
      panel.clearPlots();
      panel.update(last);
    },
    paramChanged(key: string, value: ParamValue) {
      if (resets.has(key)) {
        panel.clearPlots();
        rebuild().then(
          () => panel.update(last),
          (e: unknown) => ctx.notice(`simbicon: ${e instanceof Error ? e.message : String(e)}`),
        );
        return;
      }
      scene?.lab.set(key, JSON.stringify(value));
      if (scene) last = viewOf(scene);
      panel.update(last);
    },
    frame() {
      if (++frames % 6 === 0) panel.update(last);
    },
    render() {
      const sc = scene;
      if (sc?.kind === '3d' && last) drawScene3d(ctx, sc.lab, last);
      // the read-out of the last step (step() keeps it): no core call per frame for it
      else drawScene(ctx, sc?.kind === '2d' ? sc.lab : null, last);
    },
    time: () => scene?.lab.time() ?? 0,
    describe() {
      const r = last;
      if (!r) return { en: '', fr: '' };
      const who =
        r.kind === '2d'
          ? { en: 'The planar biped', fr: 'Le bipède plan' }
          : { en: 'The 3D ragdoll', fr: 'La poupée 3D' };
      if (r.fallTime >= 0)
        return {
          en: `${who.en} fell at ${r.fallTime.toFixed(2)} s.`,
          fr: `${who.fr} est tombé à ${r.fallTime.toFixed(2)} s.`,
        };
      return {
        en: `${who.en} walks in state ${r.state}, leg ${r.legs[r.stance]} in stance, ${r.distance.toFixed(1)} m in ${r.footfalls} steps.`,
        fr: `${who.fr} marche dans l’état ${r.state}, jambe ${r.legs[r.stance]} en appui, ${r.distance.toFixed(1)} m en ${r.footfalls} pas.`,
      };
    },
    getState(): DemoState {
      const r = last;
      if (!r) return { t: 0 };
      return {
        t: r.time,
        steps: r.steps,
        state: r.state,
        stance: r.stance,
        d: new Float64Array(r.d),
        v: new Float64Array(r.v),
        swing: new Float64Array(r.swing),
        tau: new Float64Array(r.tau),
        com: new Float64Array(r.com),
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
      /** The scene's core read-out (SimbiconReadout or SimbiconReadout3d), arrays as plain arrays. */
      readout: () => {
        const r = scene?.lab.readout();
        if (!r) return null;
        return Object.fromEntries(
          Object.entries(r).map(([k, v]) => [k, v instanceof Float64Array ? Array.from(v) : (v as unknown)]),
        );
      },
      /** The read-out both scenes share (view.ts). */
      view: () => last,
      /** Which scene runs: '2d' or '3d'. */
      scene: () => scene?.kind ?? null,
      /** The same JSON as `pantin simbicon run [--model 3d]` prints (without the wall-clock fields). */
      summary: () => (scene ? JSON.parse(scene.lab.summary_json()) : null),
      /** FNV-1a 64 of every step's state (the CLI's `hash` for the same parameters and steps). */
      hash: () => scene?.lab.hash() ?? '',
      /** A push now with the panel's force, duration and direction. */
      push: () => push(),
      /** Runs the paper's push test on a fresh walker (2D); resolves with its result. */
      pushTest: () => pushTest(),
      lastPushTest: () => lastPushTest,
      /** Points pushed to each plot since the last reset. */
      plotPoints: () => panel.points(),
      /** The number of FSM states of the gait (2 N). */
      states: () => scene?.lab.n_states() ?? 0,
    },
    dispose() {
      disposed = true;
      window.removeEventListener('keydown', onKey);
      scene?.lab.free();
      scene = null;
    },
  };
  panel.update(last);
  return inst;
}
