// Shallow-water plots (volume drift, CFL) and the readout table (grid, statistics, GPU cost).
import type { Stats } from './sim';
import { WaterSim } from './sim';
import type { Scene } from './scene';

export interface Readouts {
  clear(): void;
  /** Pushes one statistics read-back onto the plots. */
  push(s: Stats): void;
  /** Rewrites the table. */
  table(): void;
}

/** The measured GPU time of a step, and how it is measured. */
function gpuStep(w: Scene, fr: boolean): string {
  const p = w.pacer.info();
  if (!(p.msPerStep > 0))
    return p.source === 'completions'
      ? fr
        ? `non mesurable ici (fins de travaux trop grossières) : ${Math.floor(p.probe)} pas par image, au débit`
        : `not measurable here (completions too coarse): ${Math.floor(p.probe)} steps a frame, by throughput`
      : '…';
  const how =
    p.source === 'timestamps'
      ? fr
        ? 'horodatages GPU'
        : 'GPU timestamps'
      : fr
        ? 'entre deux fins de travaux'
        : 'between completions';
  return `${p.msPerStep.toPrecision(3)} ms (${how})`;
}

export function createReadouts(w: Scene): Readouts {
  const { ctx } = w;
  const num = (k: string) => Number(ctx.params[k]);
  const volumePlot = ctx.addPlot({
    title: { en: 'Volume drift (V − V0)/V0 (GPU reduction)', fr: 'Dérive du volume (V − V0)/V0 (réduction GPU)' },
    xLabel: 't [s]',
    yLabel: 'ΔV/V0',
    mode: 'time',
    window: 600,
    series: [{ label: 'volume', color: '#5fb3ff' }],
  });
  const cflPlot = ctx.addPlot({
    title: { en: 'CFL number Δt·(|v|max + √(a·hmax))/dx', fr: 'Nombre CFL Δt·(|v|max + √(a·hmax))/dx' },
    xLabel: 't [s]',
    yLabel: 'CFL',
    mode: 'time',
    window: 600,
    series: [
      { label: 'CFL', color: '#f5c542' },
      { label: 'C', color: '#ffffff', dash: [5, 4] },
    ],
  });
  const table = document.createElement('table');
  ctx.info.appendChild(table);

  return {
    clear() {
      volumePlot.clear();
      cflPlot.clear();
    },
    push(s) {
      volumePlot.push(w.time, [w.v0 > 0 ? s.volume / w.v0 - 1 : 0]);
      cflPlot.push(w.time, [s.cfl, num('cfl')]);
    },
    table() {
      const { sim, limit, v0 } = w;
      const s = w.lastStats;
      const L = ctx.lang();
      const fr = L === 'fr';
      const bytes = WaterSim.bytesPerCellStep(sim.simParams.scheme, sim.simParams.autoDt);
      const row = (k: string, v: string) => `<tr><td>${k}</td><td>${v}</td></tr>`;
      table.innerHTML =
        row(
          fr ? 'grille' : 'grid',
          `${sim.nx} × ${sim.ny}, dx = ${sim.dx.toPrecision(3)} m${w.scenarioMode ? (fr ? ' (scénario)' : ' (scenario)') : ''}`,
        ) +
        row(fr ? 'limite de l’adaptateur' : 'adapter limit', `${limit.n}² (${limit.why})`) +
        (s
          ? row(
              'volume',
              `${s.volume.toPrecision(7)} m³ (${v0 > 0 ? ((s.volume / v0 - 1) * 100).toExponential(2) : '0'} %)`,
            ) +
            row('|v|max', `${s.vmax.toPrecision(4)} m/s`) +
            row(fr ? 'profondeur max' : 'max depth', `${s.hmax.toPrecision(4)} m`) +
            row('CFL', s.cfl.toFixed(3)) +
            row(
              'dt',
              `${(sim.simParams.autoDt ? s.dtAuto : num('dt')).toPrecision(3)} s${sim.simParams.autoDt ? ' (auto)' : ''}`,
            )
          : '') +
        row(fr ? 'octets/cellule/pas' : 'bytes/cell/step', `${bytes}`) +
        row(fr ? 'pas GPU' : 'GPU step', gpuStep(w, fr));
    },
  };
}
