// Chapter 3: cloth. Two copies of the same grid run side by side under two solvers of the Rust
// core (ClothJs, WASM): mass-spring with an integrator of chapter 1, PBD or XPBD. This file
// assembles the page from its parts: parameters (params.ts, setup.ts), plots and table
// (readouts.ts), drawing (render.ts), grabbing (grab.ts) and automation actions (actions.ts).
import type { DemoContext, DemoInstance, DemoState, ParamValue } from '../../app/types';
import { loadCore } from '../../app/wasm';
import { clothActions } from './actions';
import { attachDrag } from './grab';
import { isPositionBased } from './params';
import { createReadouts } from './readouts';
import { render } from './render';
import { createScene, metricsArray, type Scene } from './scene';
import { applyParams, check, rebuild } from './setup';

/** Steps both cloths n times (in debug mode: n solver iterations of the position-based ones). */
function step(s: Scene, n: number) {
  const { cloths } = s;
  if (s.ctx.params.debug) {
    // one solver iteration per step for the position-based cloths; mass-spring waits
    for (let c = 0; c < 2; c++) {
      if (!isPositionBased(s.ctx.params, c)) continue;
      const t0 = performance.now();
      for (let k = 0; k < n && !cloths[c]!.exploded(); k++) cloths[c]!.debug_iterate();
      s.stepMs[c] = (performance.now() - t0) / n;
    }
    return;
  }
  for (let c = 0; c < 2; c++) {
    const t0 = performance.now();
    cloths[c]!.step(n);
    s.stepMs[c] = (performance.now() - t0) / n;
  }
}

function getState(s: Scene): DemoState {
  const { cloths } = s;
  const [a, b] = cloths.map((c) => c.metrics());
  return {
    positionsA: cloths[0]!.positions(),
    velocitiesA: cloths[0]!.velocities(),
    positionsB: cloths[1]!.positions(),
    velocitiesB: cloths[1]!.velocities(),
    metricsA: metricsArray(a!),
    metricsB: metricsArray(b!),
    nx: cloths[0]!.nx(),
    ny: cloths[0]!.ny(),
    t: a!.t,
  };
}

function setState(s: Scene, st: Parameters<DemoInstance['setState']>[0]) {
  for (const [c, tag] of [
    [0, 'A'],
    [1, 'B'],
  ] as const) {
    const x = st[`positions${tag}`];
    const v = st[`velocities${tag}`];
    if (x === undefined || typeof x === 'number') continue;
    const vv = v === undefined || typeof v === 'number' ? new Float32Array(x.length) : Float32Array.from(v);
    s.cloths[c]!.set_state(Float32Array.from(x), vv);
  }
}

export async function create(ctx: DemoContext): Promise<DemoInstance> {
  const core = await loadCore();
  const P = ctx.params;
  const s = createScene(ctx, core);
  const readouts = createReadouts(s);
  rebuild(s, readouts);
  const cam = ctx.renderer.camera;
  cam.fit([0, 0.7, 0], 1.6);
  const stopDrag = attachDrag(s);

  let frames = 0;
  const inst: DemoInstance = {
    dt: () => Number(P.dt),
    step(n) {
      step(s, n);
      readouts.record();
      check(s);
    },
    reset() {
      for (const c of s.cloths) c.reset();
      readouts.clear();
      s.grabbed = null;
      cam.enabled = true;
      readouts.record();
      readouts.table();
    },
    paramChanged(key: string, _value: ParamValue) {
      if (key === 'nx' || key === 'ny' || key === 'pin') rebuild(s, readouts);
      else if (key !== 'debug') applyParams(s);
      if (key === 'debug' && P.debug && !isPositionBased(P, 0) && !isPositionBased(P, 1)) {
        ctx.notice({
          en: 'debug mode steps PBD/XPBD iterations: pick a position-based solver',
          fr: 'le mode débogage avance des itérations PBD/XPBD : choisissez un solveur basé positions',
        });
      }
      readouts.table();
    },
    frame() {
      if (++frames % 15 === 0) readouts.table();
    },
    render: () => render(s),
    time: () => s.cloths[0]!.metrics().t,
    getState: () => getState(s),
    setState: (st) => setState(s, st),
    actions: clothActions(s),
    dispose() {
      stopDrag();
      cam.enabled = true;
      for (const m of s.meshes) m.destroy();
      for (const c of s.cloths) c.free();
    },
  };
  readouts.record();
  readouts.table();
  return inst;
}
