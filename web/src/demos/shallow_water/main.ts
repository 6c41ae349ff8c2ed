// Chapter 4: shallow water. The solver is WGSL compute (sim.ts → water.wgsl, stats.wgsl); the
// state never leaves the GPU except for the statistics (read once per frame) and on request.
// This file assembles the page: shared state (scene.ts), building and statistics (setup.ts),
// plots and table (readouts.ts), the brush (brush.ts) and automation actions (actions.ts).
import type { DemoContext, DemoInstance, DemoState, ParamValue } from '../../app/types';
import { waterActions } from './actions';
import { attachBrush } from './brush';
import { createReadouts } from './readouts';
import { createScene, dtUsed, simParams, type Scene } from './scene';
import { createSetup, type Setup } from './setup';
import { FIELD_NAMES, fieldLength, type FieldName } from './sim';

export type { ScenarioInput } from './scenario';

function stepN(w: Scene, n: number) {
  // While playing, never queue more GPU work than about one frame's worth; steps asked for
  // through the API (paused) are always taken exactly.
  if (window.pantin?.playing?.()) n = Math.min(n, Math.max(1, Math.floor(16 / w.gpuMsPerStep)));
  const t0 = performance.now();
  w.sim.step(n);
  w.pending++;
  void w.device.queue.onSubmittedWorkDone().then(() => {
    w.pending--;
    w.gpuMsPerStep = 0.8 * w.gpuMsPerStep + (0.2 * (performance.now() - t0)) / n;
  });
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
  void setup.pollStats();
}

export async function create(ctx: DemoContext): Promise<DemoInstance> {
  const P = ctx.params;
  const w = createScene(ctx);
  const readouts = createReadouts(w);
  const setup = createSetup(w, readouts);
  const stopDrag = attachBrush(w);
  setup.loadPreset();

  let frames = 0;
  const inst: DemoInstance = {
    // While the GPU is behind, ask the shell for no steps this frame.
    dt: () => (w.pending > 1 ? Infinity : dtUsed(w)),
    step(n) {
      stepN(w, n);
    },
    reset() {
      setup.loadPreset();
    },
    paramChanged(key: string, _v: ParamValue) {
      if (['scheme', 'boundary', 'auto_dt', 'dt', 'cfl', 'gravity', 'damping'].includes(key))
        w.sim.setParams(simParams(P));
      else if (key === 'grid' || key === 'preset') setup.loadPreset();
      readouts.table();
    },
    frame() {
      if (++frames % 2 === 0) void setup.pollStats();
      if (frames % 15 === 0) readouts.table();
    },
    render() {
      if (w.field && w.drawField) ctx.renderer.heightField(w.field);
    },
    time: () => w.time,
    getState: () => getState(w),
    setState: (st) => setState(w, setup, st),
    actions: waterActions(w, setup),
    dispose() {
      stopDrag();
      w.field?.destroy();
      w.sim.destroy();
    },
  };
  readouts.table();
  return inst;
}
