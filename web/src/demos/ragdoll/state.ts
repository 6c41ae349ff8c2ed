// The chapter's shared state (both ragdolls, mocap time, selection, explosion) and its constants.
import type { ParamValues } from '../../app/types';
import { libraryClip } from '../../app/motions';
import type { loadCore } from '../../app/wasm';
import type { RagdollJs } from '../../pkg/pantin_core.js';

export type Core = Awaited<ReturnType<typeof loadCore>>;
export type RGBA = [number, number, number, number];

export const DT = 1 / 60;
export const FORMULATIONS = ['impulse', 'multibody'] as const;
/** The parameters that a world takes live (set_param), without a rebuild. */
export const LIVE_PARAMS = ['gravity', 'friction', 'restitution', 'iterations', 'damping'];

/** What a click's ray hit: kind 1 a ragdoll body, 2 the scenery, 0 nothing. */
export interface PickHit {
  kind: number;
  body: number;
  distance: number;
}

export interface RagdollState {
  /** One world per formulation, in FORMULATIONS order. */
  rags: RagdollJs[];
  clipName: string;
  /** Mocap time (s). */
  t: number;
  autoLimp: boolean;
  /** Last step time per formulation (ms per step). */
  stepMs: number[];
  /** Joint whose limits are drawn. */
  selected: number;
  lastPick: PickHit | null;
  /** Why a world blew up ('' while none did), and which one. */
  exploded: string;
  explodedIn: number;
}

export function initialState(): RagdollState {
  return {
    rags: [],
    clipName: '',
    t: 0,
    autoLimp: true,
    stepMs: [0, 0],
    selected: -1,
    lastPick: null,
    exploded: '',
    explodedIn: 0,
  };
}

/** The parameter k as a number. */
export const num = (P: ParamValues, k: string) => Number(P[k]);

/** Index of the formulation the panel shows. */
export const shown = (P: ParamValues) => (P.formulation === 'multibody' ? 1 : 0);

/** The BVH text of the library clip `name`. */
export const clipText = async (name: string) => (await libraryClip(name)).text;
