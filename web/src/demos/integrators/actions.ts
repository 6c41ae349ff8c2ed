// The integrators page's automation actions (pantin.call): sweeps, hashes, raw steps, truth.
import type { DemoInstance } from '../../app/types';
import type { Stability } from './stability';
import { labState } from './state';
import { KEYS, type Scene } from './system';

export function integratorActions(
  s: Scene,
  stability: Stability,
  truth: () => number[],
): NonNullable<DemoInstance['actions']> {
  return {
    sweep: async () => {
      const r = await stability.run();
      return r;
    },
    hash: () => s.lab.trace_hash(),
    /** Step the core only (no plots, no readouts): what the benchmark times. */
    raw_step: (n: unknown) => {
      s.lab.step(Number(n));
      return labState(s.lab).t();
    },
    broken: () => KEYS.map((_k, i) => Array.from(s.lab.broken(i))),
    limits: () => KEYS.map((_k, i) => s.lab.stability_limit(i)),
    truth: () => truth(),
    lastSweep: () => stability.last(),
    /** Run sweep.wgsl on a given grid (for comparisons with the native CPU twin): returns final x, v. */
    sweepWith: async (spec: unknown) => {
      const q = spec as {
        method: number;
        system: number;
        k_over_m: number;
        c_over_m: number;
        g_over_l: number;
        x0: number;
        v0: number;
        dt: number[];
        nsteps: number[];
      };
      const r = await stability.kernel.run({
        method: q.method,
        system: q.system,
        kOverM: q.k_over_m,
        cOverM: q.c_over_m,
        gOverL: q.g_over_l,
        x0: q.x0,
        v0: q.v0,
        dt: Float32Array.from(q.dt),
        nsteps: Uint32Array.from(q.nsteps),
      });
      return { x: Array.from(r.x), v: Array.from(r.v) };
    },
  };
}
