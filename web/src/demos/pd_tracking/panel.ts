// The panel under the plots (clip, status, file picker, errors table, gains table) and the plots.
import { bvhPicker, type BvhPicker } from '../../app/bvh-file';
import type { DemoContext } from '../../app/types';
import { GROUPS } from './meta';
import type { PdState } from './state';

const COLORS = ['#ff9f43', '#5fb3ff', '#7bd389', '#e66', '#c9a0ff', '#f6d55c', '#3caea3', '#aaa'];

export interface Panel {
  picker: BvhPicker;
  /** Clip, source, status line and the gains table. */
  describe(): void;
  /** The errors and torques table, per joint group in GROUPS order. */
  readouts(): void;
  /** Pushes the tracker's last errors and torques per group to the plots. */
  record(): void;
  clearPlots(): void;
}

/** Builds the panel in ctx.info (its picker calls `open` for a local file), then the two plots. */
export function createPanel(ctx: DemoContext, s: PdState, open: (file: Blob, name: string) => void): Panel {
  const fr = () => ctx.lang() === 'fr';

  const box = document.createElement('div');
  box.className = 'pd-panel';
  box.innerHTML = `<div><b data-k="name"></b></div><div data-k="source" class="small"></div><div data-k="status"></div>
    <div data-k="picker"></div><table data-k="errors"></table><details><summary data-k="gainsTitle"></summary><table data-k="gains" class="small"></table></details>`;
  ctx.info.appendChild(box);
  const el = (k: string) => box.querySelector(`[data-k="${k}"]`) as HTMLElement;
  const picker = bvhPicker(ctx.canvas, ctx.lang, open);
  el('picker').replaceWith(picker.element);

  const series = GROUPS.map((g, i) => ({ label: g, color: COLORS[i]! }));
  const errPlot = ctx.addPlot({
    title: { en: 'Tracking error per joint group', fr: 'Erreur de suivi par groupe' },
    xLabel: 't [s]',
    yLabel: '°',
    mode: 'time',
    window: 900,
    series,
  });
  const tauPlot = ctx.addPlot({
    title: { en: 'Applied torque per joint group (mean |τ|)', fr: 'Couple appliqué par groupe (|τ| moyen)' },
    xLabel: 't [s]',
    yLabel: 'N·m',
    mode: 'time',
    window: 900,
    series,
  });

  function describe() {
    const { tracker, about, lastError } = s;
    el('name').textContent = about?.name ?? '';
    el('source').textContent = about ? `Source: ${about.source} — licence: ${about.licence}` : '';
    el('status').className = lastError ? 'bad' : '';
    el('status').textContent = lastError;
    el('gainsTitle').textContent = fr()
      ? 'Gains par articulation (kp, kd, τmax, I, dt max du PD explicite)'
      : 'Gains per joint (kp, kd, τmax, I, explicit-PD dt limit)';
    if (!tracker) return;
    const rows = JSON.parse(tracker.gains_json()) as {
      name: string;
      group: string;
      kind: string;
      kp: number;
      kd: number;
      tau_max: number;
      inertia: number;
      dt_limit: number;
    }[];
    el('gains').innerHTML =
      `<tr><th>${fr() ? 'articulation' : 'joint'}</th><th>${fr() ? 'groupe' : 'group'}</th><th>kp [N·m/rad]</th><th>kd [N·m·s/rad]</th><th>τmax [N·m]</th><th>I [kg·m²]</th><th>dt max [ms]</th></tr>` +
      rows
        .map(
          (r) =>
            `<tr><td>${r.name} (${r.kind})</td><td>${r.group}</td><td>${r.kp.toFixed(1)}</td><td>${r.kd.toFixed(2)}</td><td>${r.tau_max.toFixed(0)}</td><td>${r.inertia.toFixed(4)}</td><td>${(1000 * r.dt_limit).toFixed(2)}</td></tr>`,
        )
        .join('');
  }

  function readouts() {
    const tracker = s.tracker;
    if (!tracker) return;
    const last = tracker.errors_last();
    const mean = tracker.errors_mean();
    const tq = tracker.torques_last();
    const present = tracker.groups();
    const cell = (x: number) => (Number.isFinite(x) ? x.toFixed(2) : '—');
    el('errors').innerHTML =
      `<tr><th>${fr() ? 'groupe' : 'group'}</th><th>${fr() ? 'erreur' : 'error'} [°]</th><th>${fr() ? 'moyenne' : 'mean'} [°]</th><th>|τ| [N·m]</th></tr>` +
      GROUPS.map((g, i) =>
        present.includes(g)
          ? `<tr><td><span class="swatch" style="background:${COLORS[i]}"></span>${g}</td><td>${cell(last[i]!)}</td><td>${cell(mean[i]!)}</td><td>${cell(tq[i]!)}</td></tr>`
          : '',
      ).join('') +
      `<tr><td><b>${fr() ? 'toutes' : 'all'}</b></td><td></td><td><b>${cell(tracker.mean_error())}</b></td><td></td></tr>` +
      `<tr><td>${fr() ? 'hauteur de la racine' : 'root height'}</td><td colspan="3">${tracker.root_height().toFixed(3)} m</td></tr>`;
  }

  function record() {
    const tracker = s.tracker;
    if (!tracker) return;
    const t = tracker.time();
    errPlot.push(t, Array.from(tracker.errors_last()).slice(0, GROUPS.length));
    tauPlot.push(t, Array.from(tracker.torques_last()).slice(0, GROUPS.length));
  }

  function clearPlots() {
    errPlot.clear();
    tauPlot.clear();
  }

  return { picker, describe, readouts, record, clearPlots };
}
