// Cloth plots (energy, stretch, constraint error, step time) and the readout table.
import type { Text } from '../../app/types';
import { COLORS, solverOf } from './params';
import type { Scene } from './scene';

export interface Readouts {
  /** Pushes both cloths' current metrics onto the plots. */
  record(): void;
  /** Rewrites the readout table. */
  table(): void;
  /** Empties the plots. */
  clear(): void;
}

export function createReadouts(s: Scene): Readouts {
  const { ctx, cloths } = s;
  const P = ctx.params;
  const fr = () => ctx.lang() === 'fr';
  const series = () =>
    [0, 1].map((c) => ({ label: `${c === 0 ? 'left' : 'right'}: ${solverOf(P, c)}`, color: COLORS[c]! }));
  const plot = (title: Text, yLabel: string, logY = false) =>
    ctx.addPlot({ title, xLabel: 't [s]', yLabel, mode: 'time', window: 600, series: series(), logY });
  const plots = [
    plot({ en: 'Energy E (kinetic + gravity + elastic)', fr: 'Énergie E (cinétique + gravité + élastique)' }, 'E [J]'),
    plot({ en: 'Max structural stretch', fr: 'Étirement structurel max' }, '%'),
    plot(
      { en: 'Constraint error (RMS of |x_i − x_j| − l0)', fr: 'Erreur de contrainte (RMS de |x_i − x_j| − l0)' },
      'm',
      true,
    ),
    plot({ en: 'Step time', fr: 'Temps de pas' }, 'ms'),
  ];
  const table = document.createElement('table');
  ctx.info.appendChild(table);

  return {
    record() {
      const m = cloths.map((c) => c.metrics());
      const t = m[0]!.t;
      plots[0]!.push(
        t,
        m.map((x) => x.energy),
      );
      plots[1]!.push(
        t,
        m.map((x) => 100 * x.maxStretch),
      );
      plots[2]!.push(
        t,
        m.map((x) => Math.max(1e-12, x.constraintError)),
      );
      plots[3]!.push(t, s.stepMs);
    },
    table() {
      const rows = [0, 1].map((c) => {
        const m = cloths[c]!.metrics();
        return `<tr><td><span class="swatch" style="background:${COLORS[c]}"></span>${solverOf(P, c)}</td><td>${m.energy.toFixed(4)}</td>
        <td>${(100 * m.maxStretch).toFixed(2)} %</td><td>${m.constraintError.toExponential(2)}</td><td>${s.stepMs[c]!.toFixed(3)}</td></tr>`;
      });
      table.innerHTML = `<tr><th>${fr() ? 'solveur' : 'solver'}</th><th>E [J]</th><th>${fr() ? 'étirement max' : 'max stretch'}</th><th>${fr() ? 'erreur' : 'error'} [m]</th><th>ms/${fr() ? 'pas' : 'step'}</th></tr>${rows.join('')}`;
    },
    clear() {
      for (const p of plots) p.clear();
    },
  };
}
