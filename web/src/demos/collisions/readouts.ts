// The plots (height and energy of the ground lanes) and the rebound table, fed from the lab.
import type { DemoContext } from '../../app/types';
import { COLORS, LANES, LANES_FR, N, type Lanes } from './lanes';

export interface Readouts {
  /** Empties the trails and the plots. */
  clear(): void;
  /** Pushes the current time to the plots and the positions to the trails. */
  record(): void;
  /** Rewrites the rebound table. */
  table(): void;
}

/** Adds the two plots and the table to the page. */
export function collisionReadouts(ctx: DemoContext, lanes: Lanes): Readouts {
  const num = (k: string) => Number(ctx.params[k]);
  const laneNames = ctx.lang() === 'fr' ? LANES_FR : LANES; // the page is rebuilt when the language changes
  const hPlot = ctx.addPlot({
    title: {
      en: 'Height y(t) of the ground lanes; dashed: r²·h',
      fr: 'Hauteur y(t) des voies au sol ; pointillé : r²·h',
    },
    xLabel: 't [s]',
    yLabel: 'y [m]',
    mode: 'time',
    window: 2400,
    series: [
      ...laneNames.slice(0, 3).map((l, i) => ({ label: l, color: COLORS[i]! })),
      { label: 'r²·h', color: '#ffffff', dash: [5, 4] },
    ],
  });
  const ePlot = ctx.addPlot({
    title: {
      en: 'Energy E(t) (kinetic + potential + penalty spring)',
      fr: 'Énergie E(t) (cinétique + potentielle + ressort de pénalité)',
    },
    xLabel: 't [s]',
    yLabel: 'E [J]',
    mode: 'time',
    window: 2400,
    series: laneNames.slice(0, 3).map((l, i) => ({ label: l, color: COLORS[i]! })),
  });
  const table = document.createElement('table');
  ctx.info.appendChild(table);

  return {
    clear() {
      lanes.trails = Array.from({ length: N }, () => []);
      hPlot.clear();
      ePlot.clear();
    },
    record() {
      const { t, positions: p, energies: e } = lanes.lab.readout();
      hPlot.push(t, [p[1]!, p[4]!, p[7]!, num('r') ** 2 * num('h0')]);
      ePlot.push(t, [e[0]!, e[1]!, e[2]!]);
      for (let i = 0; i < N; i++) {
        const tr = lanes.trails[i]!;
        tr.push(p[3 * i]!, p[3 * i + 1]!, p[3 * i + 2]!);
        if (tr.length > 3 * 400) tr.splice(0, 3);
      }
    },
    table() {
      const fr = ctx.lang() === 'fr';
      const r2 = num('r') ** 2;
      const rows = [0, 1, 2].map((i) => {
        const a = lanes.apexes[i]!;
        const last = a.length >= 2 ? a[a.length - 1]! : NaN;
        const prev = a.length >= 2 ? a[a.length - 2]! : NaN;
        const ratio = last / prev;
        const err = (ratio - r2) / r2;
        const ok = Number.isFinite(err);
        return `<tr><td><span class="swatch" style="background:${COLORS[i]}"></span>${(fr ? LANES_FR : LANES)[i]}</td>
        <td>${ok ? prev.toFixed(4) : '—'}</td><td>${ok ? last.toFixed(4) : '—'}</td><td>${ok ? ratio.toFixed(4) : '—'}</td>
        <td class="${ok && Math.abs(err) < 0.01 ? 'ok' : 'warn'}">${ok ? (100 * err).toFixed(2) + ' %' : '—'}</td></tr>`;
      });
      const { tunnelDiscrete: td, tunnelSwept: ts } = lanes.lab.readout();
      const udt = num('wall_u') * num('dt');
      table.innerHTML = `<tr><th>${fr ? 'voie' : 'lane'}</th><th>h<sub>n</sub> [m]</th><th>h<sub>n+1</sub> [m]</th><th>h<sub>n+1</sub>/h<sub>n</sub></th><th>${fr ? 'écart à' : 'error vs'} r² = ${r2.toFixed(4)}</th></tr>${rows.join('')}
      <tr><td colspan="5">${fr ? 'mur' : 'wall'}: u·dt = ${udt.toPrecision(3)} m ${udt > num('wall_w') ? '>' : '≤'} w = ${num('wall_w')} m —
      <span class="${td > 0 ? 'bad' : 'ok'}">${fr ? 'discret' : 'discrete'}: ${td} ${fr ? 'traversées' : 'tunnelled'}</span>,
      <span class="${ts > 0 ? 'bad' : 'ok'}">${fr ? 'continu' : 'swept'}: ${ts}</span></td></tr>`;
    },
  };
}
