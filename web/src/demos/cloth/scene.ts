// The two cloths and the page state the cloth modules share (meshes, grab, step times).
import type { DemoContext } from '../../app/types';
import type { DynamicMesh, Vec3 } from '../../gpu';
import type { loadCore } from '../../app/wasm';
import type { ClothMetrics } from '../../pkg/pantin_core.js';
import { GAP } from './params';

export type Core = Awaited<ReturnType<typeof loadCore>>;
export type ClothJs = InstanceType<Core['ClothJs']>;

/** The vertex held by the pointer: index, cloth, local point and the drag plane's normal. */
export interface Grab {
  i: number;
  c: number;
  point: Vec3;
  normal: Vec3;
}

export interface Scene {
  ctx: DemoContext;
  core: Core;
  cloths: ClothJs[];
  /** Each cloth's horizontal offset, in units of the cloth size. */
  offsets: number[];
  meshes: DynamicMesh[];
  /** Milliseconds per step of each cloth, last step call. */
  stepMs: number[];
  grabbed: Grab | null;
  /** The link pairs of the debug view, read once per grid. */
  debugPairs: Uint32Array | null;
}

export function createScene(ctx: DemoContext, core: Core): Scene {
  return {
    ctx,
    core,
    cloths: [new core.ClothJs(), new core.ClothJs()],
    offsets: [-GAP / 2, GAP / 2],
    meshes: [],
    stepMs: [0, 0],
    grabbed: null,
    debugPairs: null,
  };
}

/** pantin.state()'s metricsA/B: [t, steps, energy, max stretch, RMS constraint error, work per step]. */
export const metricsArray = (m: ClothMetrics) =>
  Float64Array.from([m.t, m.steps, m.energy, m.maxStretch, m.constraintError, m.workPerStep]);

/** Cloth c's horizontal offset (m). */
export const offsetOf = (s: Scene, c: number) => s.offsets[c]! * Number(s.cloths[c]!.param('size'));

/** Cloth c's positions in the world frame (shifted by its offset). */
export function world(s: Scene, c: number): Float32Array {
  const x = s.cloths[c]!.positions();
  const off = offsetOf(s, c);
  for (let i = 0; i < x.length; i += 3) x[i] += off;
  return x;
}
