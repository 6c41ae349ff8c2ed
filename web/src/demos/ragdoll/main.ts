// Chapter 6: ragdolls. The ragdoll is built from the mocap skeleton and simulated by rapier3d in
// the Rust core (RagdollJs, WASM). Two worlds run in lockstep, one per joint formulation
// (impulse and multibody joints), so the plots compare their joint drift and step time; the
// panel's choice is the one drawn. This file assembles the chapter from its parts: the state
// (state.ts), the panel and plots (panel.ts), the worlds' actions (scene.ts), the clicks that
// throw balls (pointer.ts), the drawing (draw.ts) and the automation actions (actions.ts).
import type { DemoContext, DemoInstance, DemoState, ParamValue } from '../../app/types';
import { loadCore } from '../../app/wasm';
import { ragdollActions } from './actions';
import { drawScene } from './draw';
import { createPanel } from './panel';
import { listenClicks } from './pointer';
import { createScene } from './scene';
import { DT, initialState, LIVE_PARAMS, shown, type Core } from './state';

export async function create(ctx: DemoContext): Promise<DemoInstance> {
  const core: Core = await loadCore();
  const P = ctx.params;
  const s = initialState();

  const panel = createPanel(ctx, s);
  const scene = createScene(ctx, core, s, panel);
  panel.el('limp').addEventListener('click', () => scene.goLimp());
  panel.el('drop').addEventListener('click', () => scene.drop());
  panel.el('play').addEventListener('click', () => scene.play());
  const stopClick = listenClicks(ctx, s);

  panel.labels();
  ctx.renderer.camera.yaw = 0.7;
  ctx.renderer.camera.pitch = 0.25;
  await scene.rebuild();

  let frames = 0;
  const inst: DemoInstance = {
    dt: () => DT,
    step(n) {
      scene.step(n);
    },
    reset() {
      scene.resetScene();
    },
    paramChanged(key: string, _value: ParamValue) {
      if (key === 'formulation') {
        panel.status();
        panel.readout();
        return;
      }
      if (['clip', 'radius_scale', 'stairs', 'obstacles', 'limp_at'].includes(key)) {
        void scene.rebuild();
        return;
      }
      if (LIVE_PARAMS.includes(key)) scene.applyParams();
    },
    frame() {
      if (++frames % 10 === 0) {
        panel.status();
        panel.readout();
      }
    },
    render() {
      drawScene(ctx, s);
    },
    time: () => (s.rags[shown(P)]?.limp() ? s.t + s.rags[shown(P)]!.time() : s.t),
    getState(): DemoState {
      const r = s.rags[shown(P)];
      if (!r) return { t: s.t };
      const d = r.drift();
      return {
        t: s.t,
        limp: r.limp() ? 1 : 0,
        simTime: r.time(),
        bodies: new Float64Array(r.limp() ? r.bodies() : r.mocap_bodies(s.t)),
        driftMax: d.max,
        driftMean: d.mean,
        maxSpeed: r.max_speed(),
        balls: new Float32Array(r.balls()),
      };
    },
    setState(st) {
      if (typeof st.t !== 'number') throw new Error('setState expects { t: mocap seconds }');
      scene.play();
      s.t = st.t;
    },
    actions: ragdollActions(ctx, core, s, scene),
    dispose() {
      stopClick();
      for (const r of s.rags) r.free();
      s.rags = [];
    },
  };
  return inst;
}
