// Chapter 7: articulated bodies. One mechanism (a pendulum chain, a binary tree, or the
// skeleton of a library clip or of the student's own BVH, hanging from its root) run side by
// side by Featherstone's ABA, Baraff's multipliers, the dense CRBA + Cholesky solve and
// rapier's two joint formulations, all in the Rust core
// (ArticulatedLabJs, WASM). The page times each run's steps, plots energy, joint drift and step
// time, measures cost against n, and draws the runs over each other. Its parts: the state
// (state.ts), the lab's life (scene.ts), the student's BVH (loading.ts), the panel and plots
// (panel.ts), the cost measurement (cost.ts), the drawing (draw.ts) and the automation actions
// (actions.ts).
import type { DemoContext, DemoInstance, DemoState, ParamValue } from '../../app/types';
import { loadCore } from '../../app/wasm';
import { articulatedActions, type CostRunner } from './actions';
import { measureCost, type CostResult } from './cost';
import { drawScene } from './draw';
import { createLoader } from './loading';
import { createPanel } from './panel';
import { createScene } from './scene';
import { initialState, readouts, type Core } from './state';

export async function create(ctx: DemoContext): Promise<DemoInstance> {
  const core: Core = await loadCore();
  const P = ctx.params;
  const s = initialState();
  /** The clip of the current lab, name and BVH text (kept for a reset without a fetch). */
  const clip = { text: '', name: '' };
  let disposed = false;
  let lastCost: CostResult | null = null;
  let costRunning: Promise<CostResult> | null = null;

  const highlight = (k: number) => {
    s.highlight = Math.max(0, Math.min(k, s.methods.length - 1));
    panel.legend();
  };
  const panel = createPanel(ctx, s, {
    reset: () => window.pantin.reset(),
    cost: () => void cost.run({ joint: P.joint === 'ball' ? 'ball' : 'hinge' }, true),
    highlight,
    open: (f, name) => void loader.loadFile(f, name),
  });
  const cost: CostRunner = {
    run(o, plot) {
      if (costRunning) return costRunning;
      if (plot) panel.showCost(null, true);
      costRunning = measureCost(
        core,
        // the cost of a step does not depend on h: the default h keeps every chain stable while timed
        { ...o, params: { integrator: P.integrator, gravity: P.gravity, ...(o.params ?? {}) } },
        (r) => plot && panel.showCost(r, true),
        () => disposed,
      ).finally(() => (costRunning = null));
      return costRunning.then((r) => {
        if (plot) {
          lastCost = r;
          if (!disposed) panel.showCost(r, false);
        }
        return r;
      });
    },
    last: () => lastCost,
  };
  const scene = createScene(ctx, core, s, panel, clip);
  const loader = createLoader(ctx, s, panel, scene);

  ctx.renderer.camera.yaw = 0;
  ctx.renderer.camera.pitch = 0.15;
  if (!(await scene.rebuild())) throw new Error(s.buildError || 'the lab did not build');

  let frames = 0;
  const inst: DemoInstance = {
    dt: () => Number(P.dt),
    step(n) {
      scene.step(n);
    },
    reset() {
      // the same parameters, the same clip (a library clip or the student's file): rebuilt at once
      scene.build(clip.text, clip.name, { file: s.labFile !== null });
    },
    paramChanged(key: string, _value: ParamValue) {
      if (loader.switching()) return; // the student's file set the mechanism: its lab is built
      // choosing a library clip replaces the student's file
      if (key === 'clip') s.file = null;
      // every parameter of the chapter resets; chains and trees build at once, a skeleton after its clip
      if (P.mechanism === 'skeleton') void scene.rebuild();
      else {
        s.buildSeq++;
        scene.build('');
      }
    },
    frame() {
      if (++frames % 10 === 0) panel.update();
    },
    render() {
      drawScene(ctx, s);
    },
    time: () => Math.max(0, ...readouts(s).map((r) => r.time)),
    getState(): DemoState {
      const st: DemoState = { t: inst.time() };
      const lab = s.lab;
      if (!lab) return st;
      s.methods.forEach((m, k) => {
        const r = lab.readout(k);
        st[`q_${m}`] = lab.q(k);
        st[`qd_${m}`] = lab.qd(k);
        st[`energy_${m}`] = r.energy;
        st[`drift_${m}`] = r.drift;
        st[`steps_${m}`] = r.steps;
      });
      return st;
    },
    setState() {
      throw new Error('articulated: the state lives in the core; reset, or change a parameter');
    },
    actions: articulatedActions(s, panel, cost, highlight, loader),
    dispose() {
      disposed = true;
      panel.dispose();
      s.lab?.free();
      s.lab = null;
    },
  };
  panel.update();
  return inst;
}
