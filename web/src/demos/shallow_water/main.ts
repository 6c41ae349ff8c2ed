// Chapter 4: shallow water. The solver is WGSL compute (sim.ts → water.wgsl, stats.wgsl); the
// state never leaves the GPU except for the statistics (read once per frame) and on request.
// This file assembles the page: shared state (scene.ts), building and statistics (setup.ts),
// plots and table (readouts.ts), the analytic comparison (compare.ts), the brush (brush.ts) and
// automation actions (actions.ts).
import type { DemoContext, DemoInstance, DemoState, ParamValue } from '../../app/types';
import { loadCore } from '../../app/wasm';
import { unlessLost } from '../../gpu';
import { waterActions } from './actions';
import { attachBrush } from './brush';
import { createCompare } from './compare';
import { createReadouts } from './readouts';
import { createScene, dtUsed, simParams, type Scene } from './scene';
import { createSetup, type Setup } from './setup';
import { FIELD_NAMES, fieldLength, type FieldName } from './sim';

export type { ScenarioInput } from './scenario';

/** The pacer of the current solver (its measurements are forgotten when the grid changes). */
const pacer = (w: Scene) => w.pacer.of(w.sim);

function stepN(w: Scene, n: number) {
  if (n <= 0) return;
  // One submission; the pacer counts it in flight and measures its GPU time. While playing, the
  // shell has already cut n to the pacer's budget; steps asked for through the API are all taken.
  pacer(w).submit(n, (k, timing) => w.sim.step(k, timing));
  w.time += n * dtUsed(w);
  w.steps += n;
}

function getState(w: Scene): DemoState {
  const s = w.lastStats;
  return {
    nx: w.sim.nx,
    ny: w.sim.ny,
    dx: w.sim.dx,
    t: w.time,
    steps: w.steps,
    volume: s?.volume ?? NaN,
    vmax: s?.vmax ?? NaN,
    hmax: s?.hmax ?? NaN,
    hmin: s?.hmin ?? NaN,
    cfl: s?.cfl ?? NaN,
    dt_auto: s?.dtAuto ?? NaN,
    non_finite: s?.nonFinite ?? NaN,
    max_grid: w.limit.n,
  };
}

function setState(w: Scene, setup: Setup, st: Parameters<DemoInstance['setState']>[0]) {
  const fields: Partial<Record<FieldName, ArrayLike<number>>> = {};
  for (const [k, v] of Object.entries(st)) {
    if (!FIELD_NAMES.includes(k as FieldName)) throw new Error(`setState: unknown key ${k} (expected eta, g, v1, v2)`);
    if (typeof v === 'number')
      throw new Error(`setState: ${k} must be an array of ${fieldLength(k as FieldName, w.sim.nx, w.sim.ny)} values`);
    fields[k as FieldName] = v;
  }
  w.sim.upload(fields);
  w.surface = null;
  setup.poll();
}

export async function create(ctx: DemoContext): Promise<DemoInstance> {
  const P = ctx.params;
  const w = createScene(ctx);
  const readouts = createReadouts(w);
  const setup = createSetup(w, readouts);
  const stopDrag = attachBrush(w);
  setup.loadPreset();
  const compare = createCompare(w, ctx.info, loadCore());

  let frames = 0;
  const inst: DemoInstance = {
    dt: () => dtUsed(w),
    step(n) {
      stepN(w, n);
    },
    stepBudget: (frameMs) => pacer(w).budget(frameMs),
    reset() {
      setup.loadPreset();
      compare.clear();
    },
    paramChanged(key: string, _v: ParamValue) {
      if (['scheme', 'boundary', 'auto_dt', 'dt', 'cfl', 'gravity', 'damping'].includes(key)) {
        w.sim.setParams(simParams(P));
        if (key === 'scheme' || key === 'auto_dt') w.pacer.reset(); // other passes: another cost
      } else if (key === 'grid' || key === 'preset') {
        setup.loadPreset();
        compare.clear();
      }
      readouts.table();
    },
    frame() {
      if (++frames % 2 === 0) setup.poll();
      if (frames % 15 === 0) {
        readouts.table();
        void unlessLost(w.device, compare.update());
      }
      setup.keepSnapshot();
    },
    render() {
      if (w.field && w.drawField) ctx.renderer.heightField(w.field);
    },
    time: () => w.time,
    getState: () => getState(w),
    setState: (st) => setState(w, setup, st),
    actions: {
      ...waterActions(w, setup),
      /** The analytic comparison now (Comparison of compare.ts), null for a preset without one. */
      compare: () => compare.update(),
      /** How the page paces its steps (PaceInfo); `pacing('completions')` measures the GPU time
       * of a step without timestamp queries, `pacing('timestamps')` with them where the adapter
       * has them. */
      pacing: (source?: unknown) => {
        if (source === 'timestamps' || source === 'completions') pacer(w).setSource(source);
        else if (source !== undefined) throw new Error(`pacing: ${String(source)} is not timestamps or completions`);
        return pacer(w).info();
      },
    },
    gpuRestored() {
      const t = setup.restore();
      compare.clear();
      readouts.table();
      if (t > 0)
        ctx.notice({
          en: `The water carries on from its last read-back, at t = ${t.toFixed(2)} s.`,
          fr: `L’eau reprend de sa dernière relecture, à t = ${t.toFixed(2)} s.`,
        });
    },
    dispose() {
      stopDrag();
      w.field?.destroy();
      w.sim.destroy();
      w.pacer.destroy();
    },
  };
  readouts.table();
  return inst;
}
