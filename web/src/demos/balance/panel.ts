// The panel under the plots: the controller's state (the slide's state machine, what it
// minimises), the indicators in numbers, the top view, the push and one-foot buttons, the push
// test's polar plot; and the plots: margins over time, the centre of pressure against the
// projection, and the optimiser's objective per iteration.
import type { DemoContext, Plot } from '../../app/types';
import type { BalanceLabJs, BalanceReadout } from '../../pkg/pantin_core.js';
import { CSS, drawTopView } from './draw';

const STATE_FR: Record<string, string> = {
  double_support: 'double appui',
  shift_weight: 'transfert du poids',
  lift_foot: 'lever le pied',
  single_support: 'appui simple',
  put_down: 'reposer le pied',
  step: 'pas',
};
const STATES = ['double_support', 'shift_weight', 'lift_foot', 'single_support', 'put_down', 'step'];

/** The push test's answer: the largest recovered push (N) per direction (degrees). */
export interface PushTestResult {
  controller: string;
  duration: number;
  body: string;
  directions: number[];
  largest: number[];
}

export interface Panel {
  update(lab: BalanceLabJs, r: BalanceReadout): void;
  record(r: BalanceReadout): void;
  clearPlots(): void;
  pushTest(progress: number | null, result: PushTestResult | null): void;
  points(): Record<string, number>;
}

const cm = (x: number) => (Number.isFinite(x) ? `${(100 * x).toFixed(1)} cm` : '—');

export function createPanel(ctx: DemoContext, actions: { push(): void; oneFoot(): void; pushTest(): void }): Panel {
  const fr = () => ctx.lang() === 'fr';
  const L = (en: string, frText: string) => (fr() ? frText : en);
  const box = document.createElement('div');
  box.className = 'balance-panel';
  box.innerHTML = `<div data-k="status"></div><div data-k="fsm" class="simbicon-fsm"></div>
    <div data-k="optimises" class="small"></div>
    <table data-k="numbers" class="small"></table>
    <canvas data-k="top" width="240" height="240" role="img"></canvas>
    <div class="small" data-k="legend"></div>
    <div style="margin-top:8px"><button data-k="push"></button> <button data-k="oneFoot"></button>
      <button data-k="pushTest"></button></div>
    <div data-k="pushResult" class="small"></div>
    <canvas data-k="polar" width="240" height="240" role="img" hidden></canvas>`;
  ctx.info.appendChild(box);
  const el = (k: string) => box.querySelector(`[data-k="${k}"]`) as HTMLElement;
  el('push').addEventListener('click', () => actions.push());
  el('oneFoot').addEventListener('click', () => actions.oneFoot());
  el('pushTest').addEventListener('click', () => actions.pushTest());
  const top = el('top') as HTMLCanvasElement;
  const polar = el('polar') as HTMLCanvasElement;

  const counts: Record<string, number> = { margins: 0, cop: 0, objective: 0 };
  const plots: Record<string, Plot> = {
    margins: ctx.addPlot({
      title: {
        en: 'Stability margins (positive: inside the polygon)',
        fr: 'Marges de stabilité (positives : dans le polygone)',
      },
      xLabel: 't [s]',
      yLabel: 'm',
      mode: 'time',
      window: 600,
      series: [
        { label: 'COM', color: CSS.com },
        { label: 'capture', color: CSS.capture },
      ],
    }),
    cop: ctx.addPlot({
      title: {
        en: 'Forward (x): COM projection, COP, capture point',
        fr: 'Avant (x) : projection du CdM, CdP, point de capture',
      },
      xLabel: 't [s]',
      yLabel: 'x [m]',
      mode: 'time',
      window: 600,
      series: [
        { label: 'COM', color: CSS.com },
        { label: 'COP', color: CSS.cop },
        { label: 'capture', color: CSS.capture },
      ],
    }),
    objective: ctx.addPlot({
      title: {
        en: 'Optimiser’s objective per iteration (last control step)',
        fr: 'Objectif de l’optimiseur par itération (dernier pas de contrôle)',
      },
      xLabel: 'iteration',
      yLabel: 'objective',
      mode: 'static',
      logY: true,
      series: [{ label: 'objective', color: '#ff9f43' }],
    }),
  };
  let lastObjective = '';

  function labels() {
    el('push').textContent = L('Push (p)', 'Pousser (p)');
    el('oneFoot').textContent = L('Stand on one foot', 'Tenir sur un pied');
    el('pushTest').textContent = L('Push test (8 directions)', 'Test de poussées (8 directions)');
    el('legend').innerHTML =
      `<span style="color:${CSS.polygon}">■</span> ${L('support polygon', 'polygone de sustentation')} ` +
      `<span style="color:${CSS.com}">●</span> ${L('COM projection', 'projection du CdM')} ` +
      `<span style="color:${CSS.cop}">●</span> ${L('centre of pressure', 'centre de pression')} ` +
      `<span style="color:${CSS.capture}">●</span> ${L('capture point', 'point de capture')}`;
  }
  labels();

  return {
    update(lab, r) {
      labels();
      const stateName = (s: string) => (fr() ? (STATE_FR[s] ?? s) : s.replace('_', ' '));
      const fell = r.fallTime >= 0;
      el('status').innerHTML = fell
        ? `<b>${L('Fell', 'Tombé')}</b> ${L('at', 'à')} t = ${r.fallTime.toFixed(2)} s: ${r.fallReason}`
        : `<b>${L('Standing', 'Debout')}</b> — ${L('controller', 'contrôleur')} <b>${r.controller}</b>, ${r.stepsTaken} ${L('steps taken', 'pas faits')}`;
      el('fsm').innerHTML = STATES.map(
        (s) => `<span class="${s === r.state ? 'on' : ''}" data-state="${s}">${stateName(s)}</span>`,
      ).join(' → ');
      el('optimises').textContent =
        `${L('In', 'En')} ${stateName(r.state)} ${L('since', 'depuis')} ${r.stateSince.toFixed(2)} s: ${r.optimises}`;
      const row = (k: string, v: string) => `<tr><td>${k}</td><td>${v}</td></tr>`;
      const p2 = (a: Float64Array) => (a.length === 2 ? `(${a[0]!.toFixed(3)}, ${a[1]!.toFixed(3)}) m` : '—');
      el('numbers').innerHTML =
        row(L('COM margin', 'marge du CdM'), `${cm(r.marginCom)} (min ${cm(r.minMarginCom)})`) +
        row(
          L('capture-point margin', 'marge du point de capture'),
          `${cm(r.marginCapture)} (min ${cm(r.minMarginCapture)})`,
        ) +
        row(
          L('COM height h, ω = √(g/h)', 'hauteur du CdM h, ω = √(g/h)'),
          `${r.com[1]!.toFixed(3)} m, ${r.omega.toFixed(2)} 1/s`,
        ) +
        row(L('COM projection (x, z)', 'projection du CdM (x, z)'), p2(r.projection)) +
        row(L('centre of pressure', 'centre de pression'), p2(r.cop)) +
        row(L('capture point p + v/ω', 'point de capture p + v/ω'), p2(r.capturePoint)) +
        row(
          L('feet in contact', 'pieds au sol'),
          `${r.contactRight ? L('right', 'droit') : ''} ${r.contactLeft ? L('left', 'gauche') : ''}`,
        );
      top.setAttribute(
        'aria-label',
        L(
          `Top view: COM margin ${cm(r.marginCom)}, capture-point margin ${cm(r.marginCapture)}.`,
          `Vue de dessus : marge du CdM ${cm(r.marginCom)}, marge du point de capture ${cm(r.marginCapture)}.`,
        ),
      );
      drawTopView(top, lab, r);
      const obj = Array.from(r.objective);
      const key = obj.join(',');
      if (obj.length && key !== lastObjective) {
        lastObjective = key;
        plots.objective!.set([obj.map((_, i) => i), obj.map((x) => Math.max(x, 1e-12))]);
        counts.objective!++;
      }
    },
    record(r) {
      const t = r.time;
      plots.margins!.push(t, [r.marginCom, r.marginCapture]);
      counts.margins!++;
      plots.cop!.push(t, [r.projection[0]!, r.cop.length === 2 ? r.cop[0]! : NaN, r.capturePoint[0]!]);
      counts.cop!++;
    },
    clearPlots() {
      for (const p of Object.values(plots)) p.clear();
      for (const k of Object.keys(counts)) counts[k] = 0;
      lastObjective = '';
    },
    pushTest(progress, result) {
      const out = el('pushResult');
      if (progress !== null) {
        out.textContent = `${L('Push test', 'Test de poussées')}: ${(100 * progress).toFixed(0)} %`;
        return;
      }
      if (!result) return;
      out.textContent = L(
        `Largest recovered ${result.duration} s push on the ${result.body}, controller ${result.controller}: ` +
          result.directions.map((d, i) => `${d}°: ${result.largest[i]!.toFixed(0)} N`).join(', '),
        `Plus forte poussée de ${result.duration} s sur ${result.body} dont il se remet, contrôleur ${result.controller} : ` +
          result.directions.map((d, i) => `${d}° : ${result.largest[i]!.toFixed(0)} N`).join(', '),
      );
      polar.hidden = false;
      polar.setAttribute('aria-label', out.textContent);
      drawPolar(polar, result);
    },
    points: () => ({ ...counts }),
  };
}

/** The push test as a polar plot: per direction (0° forward, up; 90° right) the largest push. */
function drawPolar(canvas: HTMLCanvasElement, r: PushTestResult) {
  const g = canvas.getContext('2d');
  if (!g) return;
  const w = canvas.width;
  const h = canvas.height;
  g.fillStyle = '#1b1f27';
  g.fillRect(0, 0, w, h);
  const max = Math.max(50, ...r.largest) * 1.1;
  const R = 0.42 * Math.min(w, h);
  const at = (deg: number, f: number): [number, number] => {
    const a = (deg * Math.PI) / 180;
    return [w / 2 + (f / max) * R * Math.sin(a), h / 2 - (f / max) * R * Math.cos(a)];
  };
  g.strokeStyle = '#2c3340';
  g.fillStyle = '#8a94a6';
  g.font = '10px sans-serif';
  // rings at a round step (1, 2 or 5 × 10^k) giving at most five of them
  const raw = max / 5;
  const p10 = Math.pow(10, Math.floor(Math.log10(raw)));
  const ring = ([1, 2, 5, 10].find((m) => m * p10 >= raw) ?? 10) * p10;
  for (let f = ring; f < max; f += ring) {
    g.beginPath();
    g.arc(w / 2, h / 2, (f / max) * R, 0, 2 * Math.PI);
    g.stroke();
    g.fillText(`${f} N`, w / 2 + 2, h / 2 - (f / max) * R - 2);
  }
  g.strokeStyle = '#ff9f43';
  g.fillStyle = 'rgba(255, 159, 67, 0.2)';
  g.lineWidth = 2;
  g.beginPath();
  r.directions.forEach((d, i) => {
    const [x, y] = at(d, r.largest[i]!);
    if (i === 0) g.moveTo(x, y);
    else g.lineTo(x, y);
  });
  g.closePath();
  g.fill();
  g.stroke();
  g.fillStyle = '#c8d0dc';
  g.fillText('0° (x)', w / 2 - 14, 12);
  g.fillText('90°', w - 22, h / 2 - 4);
}
