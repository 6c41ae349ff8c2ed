// The shallow-water page's automation actions (pantin.call): read-backs, scenarios, brush, benchmarks.
import type { DemoInstance } from '../../app/types';
import { parseScenario, type ScenarioInput } from './scenario';
import type { Scene } from './scene';
import type { Setup } from './setup';
import { WaterSim, copyBandwidth, fieldLength, type Fields } from './sim';

export function waterActions(w: Scene, setup: Setup): NonNullable<DemoInstance['actions']> {
  return {
    /** All four fields, read back from the GPU: { eta, g, v1, v2 } as plain arrays. */
    fields: async () => {
      const f = await w.sim.read();
      return {
        nx: w.sim.nx,
        ny: w.sim.ny,
        eta: Array.from(f.eta),
        g: Array.from(f.g),
        v1: Array.from(f.v1),
        v2: Array.from(f.v2),
      };
    },
    /** The GPU reductions of the current state. */
    stats: () => setup.readStats(),
    /** Any grid and fields (README "Scenario files"): the browser runner of the format. */
    loadScenario: (raw: unknown) => {
      const s = raw as ScenarioInput;
      const { params, fields } = parseScenario(s, w.limit);
      setup.build(
        s.nx,
        s.ny,
        Number(s.dx),
        new Float32Array(fieldLength('eta', s.nx, s.ny)) as Partial<Fields>,
        params,
      );
      try {
        w.sim.upload(fields);
      } catch (e) {
        setup.loadPreset();
        throw new Error(String(e).replace('setState', 'loadScenario'));
      }
      w.scenarioMode = true;
      w.v0 = 0;
      setup.poll();
      return { nx: w.sim.nx, ny: w.sim.ny };
    },
    /** Brush in grid coordinates (m): mode 'water' | 'raise' | 'lower'. */
    brush: (mode: unknown, x: unknown, y: unknown, r: unknown, amount: unknown) => {
      const m = String(mode);
      if (!['water', 'raise', 'lower'].includes(m)) throw new Error(`brush: mode ${m} is not water, raise or lower`);
      w.sim.brush(m === 'water' ? 0 : 1, Number(x), Number(y), Number(r), Number(amount) * (m === 'lower' ? -1 : 1));
      return true;
    },
    limits: () => ({ maxGrid: w.limit.n, why: w.limit.why }),
    /** The drawn mesh: grid points per drawn cell and vertices per pass (renderer.ts MAX_DRAWN_CELLS). */
    drawn: () => ({ stride: w.field?.stride ?? 0, vertices: w.field?.vertexCount ?? 0 }),
    /** Draw the height field (true, default) or not (benchmarks). */
    draw: (on: unknown) => {
      w.drawField = Boolean(on);
      return w.drawField;
    },
    /** Benchmark: n steps submitted at once, timed until the GPU is done (s per step). */
    timeSteps: async (n: unknown) => {
      const k = Math.max(1, Math.floor(Number(n)));
      await w.device.queue.onSubmittedWorkDone();
      const t0 = performance.now();
      w.sim.step(k);
      await w.device.queue.onSubmittedWorkDone();
      w.steps += k;
      return (performance.now() - t0) / 1000 / k;
    },
    /** Benchmark: copy.wgsl bandwidth (bytes/s, read + write) for `bytes` bytes. */
    copyBandwidth: (bytes: unknown) => copyBandwidth(w.device, Number(bytes)),
    bytesPerCellStep: () => WaterSim.bytesPerCellStep(w.sim.simParams.scheme, w.sim.simParams.autoDt),
    /** Wait until the GPU has finished all submitted work. */
    sync: async () => {
      await w.device.queue.onSubmittedWorkDone();
      return w.steps;
    },
  };
}
