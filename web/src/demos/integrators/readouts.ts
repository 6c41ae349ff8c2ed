// The readout table: energy drift, stability limits (theory and GPU sweep) and state per method.
import { labState } from './state';
import { COLORS, KEYS, omega, SHORT, systemId, type Scene } from './system';

function fmtPct(x: number) {
  if (!Number.isFinite(x)) return '∞';
  return Math.abs(x) >= 10 || (x !== 0 && Math.abs(x) < 1e-4)
    ? `${(100 * x).toExponential(1)} %`
    : `${(100 * x).toPrecision(3)} %`;
}

/**
 * Appends the table to the info panel; returns the function that rewrites it. `measuredLimit`
 * is the GPU sweep's limit of a method (null before a sweep completed).
 */
export function createReadouts(s: Scene, measuredLimit: (m: number) => number | null): () => void {
  const { ctx } = s;
  const P = ctx.params;
  const table = document.createElement('table');
  ctx.info.appendChild(table);
  return () => {
    const lab = s.lab;
    const st = labState(lab);
    const w = omega(P);
    const wdt = w * Number(P.dt);
    const L = ctx.lang();
    const rows = KEYS.map((k, i) => {
      if (!P[k]) return '';
      const lim = lab.stability_limit(i);
      const limTxt = lim === 0 ? (L === 'fr' ? 'aucune' : 'none') : `${(lim * w).toFixed(3)}`;
      const br = lab.broken(i);
      const status =
        br.length > 0
          ? `<span class="bad">${L === 'fr' ? 'divergé à' : 'broke at'} t=${br[0]!.toFixed(2)} s</span>`
          : `<span class="ok">${L === 'fr' ? 'borné' : 'bounded'}</span>`;
      const drift = (st.energy(i) - st.e0()) / st.e0();
      const meas = measuredLimit(i);
      return `<tr><td><span class="swatch" style="background:${COLORS[i]}"></span>${SHORT[i]}</td>
        <td>${fmtPct(drift)}</td><td>${fmtPct(lab.max_energy_drift(i))}</td><td>${limTxt}</td>
        <td>${meas === null ? '…' : meas === 0 ? '< 0.01' : meas === Infinity ? '> 3.5' : meas.toFixed(3)}</td><td>${status}</td></tr>`;
    });
    table.innerHTML = `<tr><th>${L === 'fr' ? 'méthode' : 'method'}</th><th>E/E0−1</th><th>max |ΔE|/E0</th>
      <th>${L === 'fr' ? 'limite ω·Δt' : 'limit ω·Δt'}</th><th title="${L === 'fr' ? 'plus petit ω·Δt du balayage GPU où E > 100·E0 après 20 périodes' : 'smallest ω·Δt of the GPU sweep where E > 100·E0 after 20 periods'}">${L === 'fr' ? 'mesurée' : 'measured'}</th><th>${L === 'fr' ? 'état' : 'state'}</th></tr>${rows.join('')}
      <tr><td colspan="6">ω = ${w.toFixed(4)} rad/s, ω·Δt = ${wdt.toFixed(4)}, Δt = ${Number(P.dt)} s${
        systemId(P) === 1 && lab.analytic().length === 0
          ? L === 'fr'
            ? ' — pas de solution analytique ici (amorti ou au-delà de la séparatrice) : référence RK4 à Δt/64'
            : ' — no analytic solution here (damped or past the separatrix): reference is RK4 at Δt/64'
          : ''
      }</td></tr>`;
  };
}
