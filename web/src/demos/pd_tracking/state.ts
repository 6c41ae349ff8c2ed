// The chapter's shared state (the tracker, the clip it tracks, the last load error) and coreParams.
import type { DemoContext, ParamValues } from '../../app/types';
import type { loadCore } from '../../app/wasm';
import type { PdTrackerJs } from '../../pkg/pantin_core.js';
import { GROUPS } from './meta';

export type Core = Awaited<ReturnType<typeof loadCore>>;

/** What the panel says of the clip being tracked. */
export interface ClipInfo {
  name: string;
  source: string;
  licence: string;
}

export interface PdState {
  tracker: PdTrackerJs | null;
  /** The BVH text the tracker was built from. */
  clipText: string;
  about: ClipInfo | null;
  lastError: string;
}

export function initialState(): PdState {
  return { tracker: null, clipText: '', about: null, lastError: '' };
}

/** Core parameter values of the demo's keys (names of `pantin_core::control::params`). */
export function coreParams(P: ParamValues): Record<string, number> {
  const out: Record<string, number> = {
    mode: P.mode === 'motors' ? 1 : 0,
    root: P.root === 'physical' ? 1 : 0,
    dt: Number(P.dt),
    gravity: Number(P.gravity),
    looped: 1,
    velocity_target: P.velocity_target ? 1 : 0,
    root_omega: Number(P.root_omega),
  };
  for (const g of GROUPS) for (const k of ['kp', 'kd', 'tau']) out[`${k}_${g}`] = Number(P[`${k}_${g}`]);
  return out;
}

/** Forwards the page's parameters to tracker t; the notices it answers are shown. */
export function applyParams(ctx: DemoContext, t: PdTrackerJs) {
  for (const [k, v] of Object.entries(coreParams(ctx.params))) {
    const n = t.set_param(k, v);
    if (n) ctx.notice(n);
  }
}
