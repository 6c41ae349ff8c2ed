// The GPU stability sweep as the page runs it: the current system's grid, E/E0 rows, the marker.
import type { Plot } from '../../app/types';
import { unlessLost } from '../../gpu';
import { M } from './state';
import { omega, systemId, type Scene } from './system';
import { SweepKernel, sweepGrid } from './sweep';

export interface SweepResult {
  s: number[];
  logE: number[][];
}

export interface Stability {
  readonly kernel: SweepKernel;
  /** After a device loss: the kernel on the new device. */
  restart(device: GPUDevice): void;
  /** Runs the sweep for the current parameters; null when a newer sweep superseded it or the
   * device was lost meanwhile. */
  run(): Promise<SweepResult | null>;
  /** The last completed sweep (null before one completed). */
  last(): SweepResult | null;
  /** Makes any sweep in flight drop its result. */
  cancel(): void;
  /** The stability limit found by the GPU sweep: the first ω·Δt where E/E0 > 100 (null before the sweep ran). */
  measuredLimit(m: number): number | null;
}

export function createStability(s: Scene, sweepPlot: Plot): Stability {
  const P = s.ctx.params;
  const num = (k: string) => Number(P[k]);
  let device = s.ctx.gpu.device;
  let kernel = new SweepKernel(device);
  let sweepRun = 0;
  let lastSweep: SweepResult | null = null;
  return {
    get kernel() {
      return kernel;
    },
    restart(d) {
      sweepRun++; // a sweep in flight was on the old device
      device = d;
      kernel = new SweepKernel(d);
    },
    async run() {
      const run = ++sweepRun;
      const w = omega(P);
      const { s: grid, dt, nsteps } = sweepGrid(w);
      const sys = systemId(P);
      const x0 = num('x0');
      const v0 = num('v0');
      const energy = (x: number, v: number) =>
        sys === 1
          ? 0.5 * num('m') * num('l') ** 2 * v * v + num('m') * num('g') * num('l') * (1 - Math.cos(x))
          : 0.5 * num('m') * v * v + 0.5 * num('k') * x * x;
      const e0 = energy(x0, v0);
      const logE: number[][] = [];
      for (let m = 0; m < M; m++) {
        const r = await unlessLost(
          device,
          kernel.run({
            method: m,
            system: sys,
            kOverM: num('k') / num('m'),
            cOverM: num('c') / num('m'),
            gOverL: num('g') / num('l'),
            x0,
            v0,
            dt,
            nsteps,
          }),
        );
        // superseded by a newer sweep, or the device was lost meanwhile
        if (r === null || run !== sweepRun) return null;
        const row: number[] = [];
        for (let i = 0; i < grid.length; i++) {
          const e = energy(r.x[i]!, r.v[i]!);
          row.push(e0 > 0 ? Math.max(-12, Math.min(12, Math.log10(Math.max(1e-300, e / e0)))) : NaN);
        }
        logE.push(row);
      }
      lastSweep = { s: Array.from(grid), logE };
      sweepPlot.set([lastSweep.s, ...logE]);
      sweepPlot.setMarker(w * num('dt'));
      return lastSweep;
    },
    last: () => lastSweep,
    cancel() {
      sweepRun++;
    },
    measuredLimit(m: number): number | null {
      if (!lastSweep) return null;
      const row = lastSweep.logE[m]!;
      const i = row.findIndex((y) => !(y <= 2));
      if (i < 0) return Infinity;
      return i === 0 ? 0 : lastSweep.s[i]!;
    },
  };
}
