// The panel under the plots (status, failures, the read-out table, the student's BVH picker, the
// cost measurement), the four plots (energy, joint drift, step time, cost against n) and the
// legend over the scene.
import { bvhPicker, type BvhPicker } from '../../app/bvh-file';
import type { DemoContext, Plot } from '../../app/types';
import { COST_METHODS, SLOPE_FROM, SLOPE_TO, type CostResult } from './cost';
import { METHODS, methodInfo, readouts, type ArtState } from './state';

/** Joint drift below this is drawn at it on the log plot (the reduced methods' exact 0). */
export const DRIFT_FLOOR = 1e-12;

export interface Panel {
  el<T extends HTMLElement>(k: string): T;
  /** The student's BVH: a file picker with progress, and drops on the canvas. */
  picker: BvhPicker;
  /** Status line, the student's file, failures and the read-out table. */
  update(): void;
  /** The failure boxes (one per stopped run, with a reset button). */
  failures(): void;
  /** Pushes every run's energy error, joint drift and step time to the time plots. */
  record(): void;
  clearPlots(): void;
  /** Draws a (partial) cost measurement and its slopes. */
  showCost(r: CostResult | null, running: boolean): void;
  /** The legend over the scene (which run is solid). */
  legend(): void;
  /** Finite points per plot and method since the last clear (the cost plot: measured points). */
  plotPoints(): Record<string, Record<string, number>>;
  dispose(): void;
}

const fmtE = (x: number) => (Number.isFinite(x) ? x.toExponential(2) : '—');
/** Text for innerHTML: labels and errors carry the names of the student's files. */
const esc = (t: string) =>
  t.replace(/[&<>"']/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' })[c]!);

export function createPanel(
  ctx: DemoContext,
  s: ArtState,
  on: { reset(): void; cost(): void; highlight(k: number): void; open(file: Blob, name: string): void },
): Panel {
  const fr = () => ctx.lang() === 'fr';
  const L = (t: { en: string; fr: string }) => t[ctx.lang()];
  const names = METHODS.map((m) => L(m.label));

  const box = document.createElement('div');
  box.className = 'articulated-panel';
  box.innerHTML = `
    <div data-k="status"></div>
    <div data-k="failures"></div>
    <table data-k="table"></table>
    <div data-k="picker"></div>
    <div data-k="file" class="small"></div>
    <div style="margin-top:8px"><button data-k="cost"></button> <span data-k="costState" class="small"></span></div>
    <div data-k="slopes" class="small"></div>`;
  ctx.info.appendChild(box);
  const el = <T extends HTMLElement>(k: string) => box.querySelector(`[data-k="${k}"]`) as T;
  el('cost').textContent = fr() ? 'Mesurer le coût selon n' : 'Measure cost against n';
  el('cost').addEventListener('click', () => on.cost());
  const picker = bvhPicker(ctx.canvas, ctx.lang, on.open);
  el('picker').replaceWith(picker.element);

  // the legend over the scene: a swatch per run; a click makes that run the solid one
  const legendEl = document.createElement('div');
  legendEl.className = 'articulated-legend';
  legendEl.style.cssText =
    'position:absolute;left:8px;bottom:52px;background:#12151ccc;border:1px solid #2a3140;border-radius:6px;padding:6px 9px;font-size:12px;line-height:1.6;max-width:330px';
  ctx.canvas.parentElement?.appendChild(legendEl);

  const energyPlot = ctx.addPlot({
    title: { en: 'Energy error E(t)/E0 − 1 per method', fr: 'Erreur d’énergie E(t)/E0 − 1 par méthode' },
    xLabel: 't [s]',
    yLabel: 'E/E0 − 1',
    mode: 'time',
    window: 1200,
    series: METHODS.map((m, i) => ({ label: names[i]!, color: m.color })),
  });
  const driftPlot = ctx.addPlot({
    title: {
      en: 'Joint drift: largest anchor separation (m); reduced methods are exactly 0, drawn at 1e-12',
      fr: 'Dérive des liaisons : plus grand écart des ancres (m) ; les méthodes réduites valent exactement 0, tracé à 1e-12',
    },
    xLabel: 't [s]',
    yLabel: 'm',
    mode: 'time',
    window: 1200,
    logY: true,
    series: METHODS.map((m, i) => ({ label: names[i]!, color: m.color })),
  });
  const msPlot = ctx.addPlot({
    title: {
      en: 'Wall time per step per method (ms, performance.now() around step_run)',
      fr: 'Temps réel par pas et par méthode (ms, performance.now() autour de step_run)',
    },
    xLabel: 't [s]',
    yLabel: 'ms',
    mode: 'time',
    window: 1200,
    series: METHODS.map((m, i) => ({ label: names[i]!, color: m.color })),
  });
  const costPlot = ctx.addPlot({
    title: {
      en: 'Cost against n: ms per step of a chain of n links, each method alone (log–log); dashed: slopes 1 and 3',
      fr: 'Coût selon n : ms par pas d’une chaîne de n maillons, chaque méthode seule (log–log) ; pointillés : pentes 1 et 3',
    },
    xLabel: 'n',
    yLabel: 'ms/step',
    mode: 'static',
    logX: true,
    logY: true,
    series: [
      ...COST_METHODS.map((m) => ({ label: L(methodInfo(m).label), color: methodInfo(m).color })),
      { label: 'n¹', color: '#9aa4b2', dash: [4, 4] },
      { label: 'n³', color: '#ffffff', dash: [2, 5] },
    ],
  });

  // finite points pushed per plot and method (for the tests: the plots fill)
  const zero = () => Object.fromEntries(METHODS.map((m) => [m.name, 0]));
  let points: Record<string, Record<string, number>> = { energy: zero(), drift: zero(), ms: zero(), cost: zero() };
  const count = (plot: string, ys: number[]) =>
    ys.forEach((y, i) => {
      if (Number.isFinite(y)) points[plot]![METHODS[i]!.name]! += 1;
    });

  function status() {
    const lab = s.lab;
    const st = el('status');
    if (!lab) {
      st.className = 'bad';
      st.textContent = s.buildError;
      return;
    }
    // (how much of real time it keeps is the transport bar's figure, as in every chapter)
    st.className = '';
    st.innerHTML = `<b>${esc(lab.label())}</b>: ${lab.bodies()} ${fr() ? 'corps' : 'bodies'}, ${lab.nv()} dof, h = ${(1000 * Number(ctx.params.dt)).toPrecision(3)} ms${
      s.buildError ? `<div class="bad">${esc(s.buildError)}</div>` : ''
    }`;
  }

  function failures() {
    const host = el('failures');
    host.innerHTML = '';
    s.failed.forEach((why, k) => {
      if (!why) return;
      const m = methodInfo(s.methods[k]!);
      const d = document.createElement('div');
      d.className = s.suspended[k] ? 'warn' : 'bad';
      d.dataset.failed = m.name;
      d.style.cssText = `border:1px solid ${s.suspended[k] ? 'var(--warn)' : 'var(--bad)'};border-radius:6px;padding:5px 8px;margin:4px 0;background:#3a1e2280`;
      const t = document.createElement('span');
      t.textContent = s.suspended[k]
        ? `${L(m.label)} ${fr() ? 'suspendu' : 'suspended'}: ${why}. ${fr() ? 'Les autres méthodes continuent.' : 'The other methods go on.'} `
        : `${L(m.label)} ${fr() ? 'arrêté' : 'stopped'}: ${why} ${
            fr() ? 'Les autres méthodes continuent.' : 'The other methods go on.'
          } `;
      const b = document.createElement('button');
      b.textContent = fr() ? 'Réinitialiser' : 'Reset';
      b.addEventListener('click', () => on.reset());
      d.append(t, b);
      host.appendChild(d);
    });
  }

  function table() {
    const rs = readouts(s);
    const rows = rs
      .map((r, k) => {
        const m = methodInfo(r.method);
        const state = s.failed[k]
          ? `<span class="${s.suspended[k] ? 'warn' : 'bad'}">${s.suspended[k] ? (fr() ? 'suspendu' : 'suspended') : fr() ? 'échoué' : 'failed'}</span>`
          : `<span class="ok">ok</span>`;
        return `<tr data-method="${r.method}"><td><span class="swatch" style="background:${m.color}"></span>${L(m.label)}</td><td>${fmtE(r.energyDrift)}</td><td>${fmtE(r.drift)}</td><td>${fmtE(r.maxDrift)}</td><td>${(s.stepMs[k] ?? 0).toFixed(4)}</td><td>${r.time.toFixed(2)}</td><td>${state}</td></tr>`;
      })
      .join('');
    el('table').innerHTML =
      `<tr><th>${fr() ? 'méthode' : 'method'}</th><th title="(E − E0)/|E0|">E/E0 − 1</th><th title="${fr() ? 'plus grand écart des ancres maintenant' : 'largest anchor separation now'}">${fr() ? 'dérive' : 'drift'} [m]</th><th>max [m]</th><th>ms/${fr() ? 'pas' : 'step'}</th><th>t [s]</th><th>${fr() ? 'état' : 'state'}</th></tr>${rows}`;
  }

  function legend() {
    const solid = s.methods[s.highlight];
    legendEl.innerHTML = '';
    const head = document.createElement('div');
    head.style.color = '#9aa4b2';
    head.textContent = fr()
      ? 'plein : la méthode choisie ; fin : les autres (cachées dedans quand elles coïncident) — cliquez pour choisir'
      : 'solid: the chosen method; thin: the others (hidden inside when they agree) — click to choose';
    legendEl.appendChild(head);
    s.methods.forEach((name, k) => {
      const m = methodInfo(name);
      const row = document.createElement('div');
      row.dataset.method = name;
      row.style.cssText = `cursor:pointer;${name === solid ? 'font-weight:600' : 'opacity:0.85'}`;
      row.innerHTML = `<span style="display:inline-block;width:${name === solid ? 14 : 14}px;height:${name === solid ? 10 : 4}px;background:${m.color};border-radius:2px;margin-right:6px;vertical-align:${name === solid ? -1 : 2}px"></span>${L(m.label)}${
        s.failed[k]
          ? ` <span style="color:var(--bad)">(${s.suspended[k] ? (fr() ? 'suspendu' : 'suspended') : fr() ? 'échoué' : 'failed'})</span>`
          : ''
      }`;
      row.addEventListener('click', () => on.highlight(k));
      legendEl.appendChild(row);
    });
  }

  function record() {
    const rs = readouts(s);
    if (!rs.length) return;
    const t = Math.max(...rs.map((r) => r.time));
    const by = new Map(rs.map((r, k) => [r.method, [r, k] as const]));
    const col = (f: (r: (typeof rs)[number], k: number) => number) =>
      METHODS.map((m) => {
        const e = by.get(m.name);
        // nothing before a run's first step (rapier's energy is not defined there) nor after it
        // stopped (a blown-up state would squash the others' scale)
        return e && e[0].steps > 0 && !s.failed[e[1]] ? f(e[0], e[1]) : NaN;
      });
    const e = col((r) => r.energyDrift);
    const d = col((r) => Math.max(DRIFT_FLOOR, r.drift));
    const ms = col((_r, k) => (s.failed[k] ? NaN : (s.stepMs[k] ?? NaN)));
    energyPlot.push(t, e);
    driftPlot.push(t, d);
    msPlot.push(t, ms);
    count('energy', e);
    count('drift', d);
    count('ms', ms);
  }

  function clearPlots() {
    energyPlot.clear();
    driftPlot.clear();
    msPlot.clear();
    points = { energy: zero(), drift: zero(), ms: zero(), cost: points.cost! };
  }

  function showCost(r: CostResult | null, running: boolean) {
    el<HTMLButtonElement>('cost').disabled = running;
    points.cost = zero();
    if (r)
      for (const row of r.rows)
        if (row.ms_per_step !== null && row.method in points.cost) points.cost[row.method]! += 1;
    if (!r) {
      costPlot.clear();
      el('slopes').innerHTML = '';
      el('costState').textContent = '';
      return;
    }
    setCostPlot(costPlot, r);
    const done = r.rows.length;
    const total = r.ns.length * r.methods.length;
    el('costState').textContent = running
      ? `${fr() ? 'mesure' : 'measuring'} ${done}/${total}…`
      : `${fr() ? 'chaînes' : 'chains'} (${r.joint === 'ball' ? (fr() ? 'rotules' : 'balls') : fr() ? 'charnières' : 'hinges'}), n = ${r.ns.join(', ')}`;
    const slopes = r.methods
      .map((m) => {
        const x = r.slopes[m];
        const info = methodInfo(m);
        return `<span data-slope="${m}"><span class="swatch" style="background:${info.color}"></span>${L(info.label)}: <b>${x == null ? '—' : x.toFixed(2)}</b></span>`;
      })
      .join(' · ');
    el('slopes').innerHTML =
      `${fr() ? `Pentes log–log entre n = ${SLOPE_FROM} et ${SLOPE_TO} (moindres carrés)` : `Log–log slopes between n = ${SLOPE_FROM} and ${SLOPE_TO} (least squares)`}: ${slopes}` +
      (r.skipped.length ? `<div class="warn">${r.skipped.join('; ')}</div>` : '');
  }

  /** Which skeleton the student's file gives, and what a link reproduces. */
  function file() {
    const P = ctx.params;
    const f = s.labFile;
    const text = f
      ? fr()
        ? `Squelette de votre fichier ${f} (lu ici, jamais envoyé). Un lien ne reproduit que le clip de la bibliothèque (${String(P.clip)}) : un fichier local ne peut pas être dans l’URL. Choisir un clip de la bibliothèque remplace le fichier.`
        : `Skeleton of your file ${f} (read here, never uploaded). A link reproduces the library clip only (${String(P.clip)}): a local file cannot be in the URL. Choosing a library clip replaces the file.`
      : fr()
        ? 'Votre propre BVH devient le mécanisme (squelette suspendu à sa racine). Un lien ne reproduit que le clip de la bibliothèque : un fichier local ne peut pas être dans l’URL.'
        : 'Your own BVH becomes the mechanism (its skeleton hanging from its root). A link reproduces the library clip only: a local file cannot be in the URL.';
    const host = el('file');
    if (host.textContent !== text) host.textContent = text;
    host.dataset.file = f ?? '';
  }

  function update() {
    status();
    file();
    table();
  }

  return {
    el,
    picker,
    update,
    failures,
    record,
    clearPlots,
    showCost,
    legend,
    plotPoints: () => JSON.parse(JSON.stringify(points)) as Record<string, Record<string, number>>,
    dispose: () => {
      picker.dispose();
      legendEl.remove();
    },
  };
}

/** The cost plot's data: one column per n, one series per method, then the guides n¹ and n³. */
function setCostPlot(plot: Plot, r: CostResult) {
  const ns = r.ns;
  const val = (m: string, n: number) => r.rows.find((x) => x.method === m && x.n === n)?.ms_per_step ?? NaN;
  const series = COST_METHODS.map((m) => ns.map((n) => val(m, n)));
  // guides from the first method's and the dense method's value at n = 25 (or the first measured one)
  const anchor = (m: string) => {
    const n0 =
      ns.find((n) => n >= SLOPE_FROM && Number.isFinite(val(m, n))) ?? ns.find((n) => Number.isFinite(val(m, n)));
    return n0 === undefined ? null : ([n0, val(m, n0)] as const);
  };
  // a factor 2 below and above, so the guides do not hide the measured lines
  const guide = (m: string, p: number, shift: number) => {
    const a = anchor(m);
    return ns.map((n) => (a ? shift * a[1] * (n / a[0]) ** p : NaN));
  };
  const dense = r.methods.includes('crba') ? 'crba' : (r.methods[0] ?? 'aba');
  plot.set([ns, ...series, guide(r.methods[0] ?? 'aba', 1, 0.5), guide(dense, 3, 2)]);
}
