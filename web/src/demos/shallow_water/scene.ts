// The shallow-water page's shared state: the solver, its height field, time, statistics, flags.
import type { DemoContext, ParamValues } from '../../app/types';
import type { HeightField } from '../../gpu';
import { Pacer } from './pacing';
import { SCHEME_NAMES } from './schemes';
import { maxGrid, type Fields, type SimParams, type Stats, type WaterSim } from './sim';

/** A state is "runaway" past these: |v| (m/s) and depth (m) far beyond any preset. */
export const V_RUNAWAY = 200;
export const H_RUNAWAY = 1000;

export interface Scene {
  ctx: DemoContext;
  device: GPUDevice;
  /** The largest grid this adapter holds, and the limit that sets it. */
  limit: { n: number; why: string };
  sim: WaterSim;
  field: HeightField | null;
  time: number;
  steps: number;
  /** Volume at t = 0 (m³); 0 until known. */
  v0: number;
  lastStats: Stats | null;
  statsPending: boolean;
  /** How many steps a frame may submit, from the measured GPU time of a step (pacing.ts). */
  pacer: Pacer;
  scenarioMode: boolean;
  /** Off while benchmarking: the height field's draw shares the GPU queue with the solver. */
  drawField: boolean;
  /** CPU copy of the surface h = g + η for picking, refreshed while brushing. */
  surface: { g: Float32Array; eta: Float32Array } | null;
  /** The last read-back of the whole state (about once a second while it changes): what a
   * restart after a device loss carries on from. */
  snapshot: Snapshot | null;
}

/** The fields and the clock as read back, with the solver they came from. */
export interface Snapshot {
  sim: WaterSim;
  fields: Fields;
  time: number;
  steps: number;
  /** The solver's edits (WaterSim.edits) when it was read. */
  edits: number;
  /** performance.now() when it was asked for. */
  at: number;
}

/** The scene before its first build (sim is set by setup.ts's build()). */
export function createScene(ctx: DemoContext): Scene {
  const device = ctx.gpu.device;
  return {
    ctx,
    device,
    limit: maxGrid(device.limits),
    sim: undefined as unknown as WaterSim,
    field: null,
    time: 0,
    steps: 0,
    v0: 0,
    lastStats: null,
    statsPending: false,
    pacer: new Pacer(device),
    scenarioMode: false,
    drawField: true,
    surface: null,
    snapshot: null,
  };
}

/** The solver parameters the page's controls give. */
export const simParams = (P: ParamValues): SimParams => ({
  scheme: Math.max(0, SCHEME_NAMES.indexOf(String(P.scheme))),
  boundary: P.boundary === 'open' ? 1 : 0,
  autoDt: Boolean(P.auto_dt),
  dt: Number(P.dt),
  a: Number(P.gravity),
  damping: Number(P.damping),
  cfl: Number(P.cfl),
});

/** The step (s) the solver takes now: the auto one from the last statistics, or dt. */
export const dtUsed = (s: Scene) =>
  s.sim.simParams.autoDt ? (s.lastStats?.dtAuto ?? Number(s.ctx.params.dt)) : Number(s.ctx.params.dt);
