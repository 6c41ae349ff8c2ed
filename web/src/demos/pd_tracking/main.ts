// Chapter 8: PD tracking. The ragdoll of the ragdoll chapter (rapier3d, Rust core) tracks a
// library clip: explicit PD torques τ = kp(θd ⊖ θ) + kd(θ̇d − θ̇) per joint (slide 26) or
// rapier's implicit joint motors, with the root held by the "hand of god" or left physical.
// Everything is computed by PdTrackerJs (core-rs/src/control, WASM); this file forwards the
// parameters and assembles the chapter from its parts: the state (state.ts), the panel and
// plots (panel.ts), clip loading (loading.ts), stepping (stepping.ts), the drawing of the
// ragdoll beside its mocap ghost (draw.ts) and the automation actions (actions.ts).
import type { DemoContext, DemoInstance, DemoState, ParamValue } from '../../app/types';
import { loadCore } from '../../app/wasm';
import { pdActions } from './actions';
import { drawScene } from './draw';
import { createLoader } from './loading';
import { createPanel } from './panel';
import { applyParams, initialState, type Core } from './state';
import { stepTracker } from './stepping';

export async function create(ctx: DemoContext): Promise<DemoInstance> {
  const core: Core = await loadCore();
  const P = ctx.params;
  const s = initialState();

  const panel = createPanel(ctx, s, (f, name) => void loader.loadFile(f, name));
  const loader = createLoader(ctx, core, s, panel);

  ctx.renderer.camera.yaw = 0.9;
  ctx.renderer.camera.pitch = 0.25;
  await loader.loadLibrary(String(P.clip));
  if (!s.tracker) throw new Error(s.lastError || 'the default clip did not load');

  let frames = 0;
  const inst: DemoInstance = {
    dt: () => Number(P.dt),
    step(n) {
      stepTracker(ctx, s, panel, n);
    },
    reset() {
      s.tracker?.reset();
      panel.clearPlots();
      panel.record();
      panel.readouts();
    },
    paramChanged(key: string, value: ParamValue) {
      if (key === 'clip') {
        void loader.loadLibrary(String(value));
        return;
      }
      if (s.tracker) applyParams(ctx, s.tracker);
      panel.describe();
    },
    frame() {
      if (++frames % 10 === 0) panel.readouts();
    },
    render() {
      drawScene(ctx, s);
    },
    time: () => s.tracker?.time() ?? 0,
    getState(): DemoState {
      const tracker = s.tracker;
      if (!tracker) return { t: 0 };
      return {
        t: tracker.time(),
        steps: tracker.steps(),
        /** 7 per body: x y z (m), qx qy qz qw */
        bodies: tracker.body_poses(),
        /** the mocap ghost: joints (3·J) then end sites (3·E), m, without the display offset */
        ghost: tracker.ghost(),
        errorsLast: tracker.errors_last(),
        errorsMean: tracker.errors_mean(),
        torques: tracker.torques_last(),
        meanError: tracker.mean_error(),
        rootHeight: tracker.root_height(),
      };
    },
    setState(st) {
      if (typeof st.t !== 'number' || !s.tracker)
        throw new Error('setState expects { t: seconds } (the ragdoll restarts on the mocap at t)');
      s.tracker.restart_at(st.t);
      panel.clearPlots();
    },
    actions: pdActions(core, s, loader),
    dispose() {
      panel.picker.dispose();
      s.tracker?.free();
      s.tracker = null;
    },
  };
  panel.readouts();
  return inst;
}
