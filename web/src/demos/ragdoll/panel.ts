// The panel under the plots (buttons, status, drift readout, mass table) and the two plots.
import type { DemoContext } from '../../app/types';
import { FORMULATIONS, num, shown, type RagdollState } from './state';

const COLORS = ['#ff9f43', '#5fb3ff'];

export interface Panel {
  /** The panel's element with data-k="k". */
  el<T extends HTMLElement>(k: string): T;
  /** Rewrites the buttons' and the mass table's titles in the current language. */
  labels(): void;
  massTable(): void;
  status(): void;
  readout(): void;
  clearPlots(): void;
  /** Pushes the drift and step time of both worlds (while the shown one is limp). */
  record(): void;
}

/** Builds the panel in ctx.info, then the drift and step-time plots. */
export function createPanel(ctx: DemoContext, s: RagdollState): Panel {
  const P = ctx.params;
  const fr = () => ctx.lang() === 'fr';

  const box = document.createElement('div');
  box.className = 'ragdoll-panel';
  box.innerHTML = `
    <div><button data-k="limp"></button> <button data-k="drop"></button> <button data-k="play"></button></div>
    <div data-k="status"></div>
    <div data-k="readout" class="small"></div>
    <div data-k="warnings" class="small warn"></div>
    <details><summary data-k="massTitle"></summary><div data-k="masses" class="small"></div></details>`;
  ctx.info.appendChild(box);
  const el = <T extends HTMLElement>(k: string) => box.querySelector(`[data-k="${k}"]`) as T;

  const plots = [
    ctx.addPlot({
      title: { en: 'Joint drift (largest anchor separation)', fr: 'Dérive des liaisons (plus grand écart des ancres)' },
      xLabel: 't [s]',
      yLabel: 'm',
      mode: 'time',
      window: 600,
      logY: true,
      series: FORMULATIONS.map((f, i) => ({ label: f, color: COLORS[i]! })),
    }),
    ctx.addPlot({
      title: { en: 'Step time', fr: 'Temps de pas' },
      xLabel: 't [s]',
      yLabel: 'ms',
      mode: 'time',
      window: 600,
      series: FORMULATIONS.map((f, i) => ({ label: f, color: COLORS[i]! })),
    }),
  ];

  function labels() {
    el('limp').textContent = fr() ? 'Relâcher' : 'Go limp';
    el('drop').textContent = fr() ? 'Lâcher de haut' : 'Drop from height';
    el('play').textContent = fr() ? 'Revenir à la capture' : 'Back to the mocap';
    el('massTitle').textContent = fr() ? 'Corps, masses et source' : 'Bodies, masses and their source';
  }

  function massTable() {
    const r = s.rags[0];
    if (!r) return;
    const names = r.names();
    const segs = r.segments();
    const m = r.masses();
    const src = r.mass_sources();
    const radii = r.radii();
    const rows = names
      .map(
        (n, i) =>
          `<tr><td>${n}</td><td>${segs[i]}</td><td>${m[i]!.toFixed(2)}</td><td>${radii[i]!.toFixed(3)}</td><td>${src[i]}</td></tr>`,
      )
      .join('');
    el('masses').innerHTML = `<p>${r.mass_table()}; ${fr() ? 'total' : 'total'} ${r.total_mass().toFixed(1)} kg</p>
      <table><tr><th>${fr() ? 'corps' : 'body'}</th><th>segment</th><th>kg</th><th>${fr() ? 'rayon' : 'radius'} [m]</th><th>source</th></tr>${rows}</table>`;
    const w = r.warnings();
    el('warnings').textContent = w.length ? `${fr() ? 'Avertissements' : 'Warnings'}: ${w.join('; ')}` : '';
  }

  function status() {
    const r = s.rags[shown(P)];
    const st = el('status');
    if (s.exploded) {
      st.className = 'bad';
      st.textContent = s.exploded;
      return;
    }
    st.className = '';
    st.textContent = r?.limp()
      ? `${fr() ? 'simulation' : 'simulating'} (${P.formulation}), ${r.time().toFixed(2)} s`
      : `${fr() ? 'capture' : 'mocap'} ${s.clipName}, t = ${s.t.toFixed(2)} s${s.autoLimp ? (fr() ? `, relâchement à ${num(P, 'limp_at')} s` : `, goes limp at ${num(P, 'limp_at')} s`) : ''}`;
  }

  function readout() {
    const r = s.rags[shown(P)];
    if (!r || !r.limp()) {
      el('readout').textContent = '';
      return;
    }
    const d = s.rags.map((x) => x.drift());
    el('readout').textContent = FORMULATIONS.map(
      (f, i) =>
        `${f}: ${fr() ? 'dérive' : 'drift'} ${d[i]!.max.toExponential(2)} m, ${s.stepMs[i]!.toFixed(3)} ms/${fr() ? 'pas' : 'step'}`,
    ).join(' · ');
  }

  function clearPlots() {
    for (const p of plots) p.clear();
  }

  function record() {
    const r = s.rags[shown(P)];
    if (!r?.limp()) return;
    const time = r.time();
    plots[0]!.push(
      time,
      s.rags.map((x) => Math.max(1e-9, x.drift().max)),
    );
    plots[1]!.push(time, s.stepMs);
  }

  return { el, labels, massTable, status, readout, clearPlots, record };
}
