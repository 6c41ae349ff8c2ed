// The panel under the plots (the state machine, the feedback terms, the torque bars, the push
// button and the push test) and the four plots: FSM state, centre-of-mass speed, torso angle
// and its target, torque per joint with the limit.
import type { DemoContext, Plot } from '../../app/types';
import type { View } from './view';

export const JOINT_COLORS = ['#ff9f43', '#f6d55c', '#e66', '#5fb3ff', '#7bd389', '#c9a0ff'];
const JOINT_FR: Record<string, string> = {
  waist: 'taille',
  neck: 'cou',
  shoulder_r: 'épaule droite',
  elbow_r: 'coude droit',
  shoulder_l: 'épaule gauche',
  elbow_l: 'coude gauche',
  hip_r: 'hanche droite',
  knee_r: 'genou droit',
  ankle_r: 'cheville droite',
  hip_l: 'hanche gauche',
  knee_l: 'genou gauche',
  ankle_l: 'cheville gauche',
  hip_a: 'hanche A',
  knee_a: 'genou A',
  ankle_a: 'cheville A',
  hip_b: 'hanche B',
  knee_b: 'genou B',
  ankle_b: 'cheville B',
};

/** One push of the push test, as the core's summary reports it. */
export interface PushResult {
  time: number;
  force: number;
  duration: number;
  /** null: not judged (the run ended before it). */
  survived: boolean | null;
}

export interface PushTestResult {
  force: number;
  duration: number;
  pushes: PushResult[];
  survived: number;
  fell: boolean;
  fallTime: number | null;
}

export interface Panel {
  /** Status, FSM, feedback terms and torque bars. */
  update(v: View | null): void;
  /** One point on every plot. */
  record(v: View): void;
  clearPlots(): void;
  /** The push test's progress (0–1) or its result. */
  pushTest(progress: number | null, result: PushTestResult | null): void;
  /** The points pushed to each plot so far (for the tests). */
  points(): Record<string, number>;
}

export function createPanel(ctx: DemoContext, actions: { push(): void; pushTest(): void }): Panel {
  const fr = () => ctx.lang() === 'fr';
  const L = (en: string, frText: string) => (fr() ? frText : en);
  const box = document.createElement('div');
  box.className = 'simbicon-panel';
  box.innerHTML = `<div data-k="status"></div><div data-k="fsm" class="simbicon-fsm"></div>
    <div data-k="feedback" class="small"></div><table data-k="torques" class="small"></table>
    <div style="margin-top:8px"><button data-k="push"></button> <button data-k="pushTest"></button></div>
    <div data-k="pushResult" class="small"></div>`;
  ctx.info.appendChild(box);
  const el = (k: string) => box.querySelector(`[data-k="${k}"]`) as HTMLElement;
  el('push').addEventListener('click', () => actions.push());
  el('pushTest').addEventListener('click', () => actions.pushTest());

  const counts: Record<string, number> = { state: 0, speed: 0, torso: 0, torque: 0 };
  const plots: Record<string, Plot> = {
    state: ctx.addPlot({
      title: { en: 'FSM state', fr: 'État de la machine' },
      xLabel: 't [s]',
      yLabel: 'state',
      mode: 'time',
      window: 600,
      series: [{ label: 'state', color: '#ff9f43' }],
    }),
    speed: ctx.addPlot({
      title: { en: 'Centre-of-mass speed', fr: 'Vitesse du centre de masse' },
      xLabel: 't [s]',
      yLabel: 'm/s',
      mode: 'time',
      window: 600,
      series: [{ label: 'v', color: '#5fb3ff' }],
    }),
    torso: ctx.addPlot({
      title: {
        en: 'Torso angle (world) and its target (3D: the pelvis’s tilt)',
        fr: 'Angle du tronc (monde) et sa cible (3D : inclinaison du bassin)',
      },
      xLabel: 't [s]',
      yLabel: 'rad',
      mode: 'time',
      window: 600,
      series: [
        { label: 'trunk', color: '#7bd389' },
        { label: 'target', color: '#aaa', dash: [4, 4] },
      ],
    }),
    torque: ctx.addPlot({
      title: {
        en: 'Leg torques and the hips’ limit (legs A, B; 3D: |τ|, right, left)',
        fr: 'Couples des jambes et la limite des hanches (jambes A, B ; 3D : |τ|, droite, gauche)',
      },
      xLabel: 't [s]',
      yLabel: 'N·m',
      mode: 'time',
      window: 600,
      series: [
        ...['hip A·R', 'knee A·R', 'ankle A·R', 'hip B·L', 'knee B·L', 'ankle B·L'].map((n, i) => ({
          label: n,
          color: JOINT_COLORS[i]!,
        })),
        { label: '+limit', color: '#888', dash: [2, 4] },
        { label: '−limit', color: '#888', dash: [2, 4] },
      ],
    }),
  };

  function texts() {
    el('push').textContent = L('Push now (p)', 'Pousser (p)');
    el('push').title = L(
      'the push of the panel: force, duration, direction',
      'la poussée du panneau : force, durée, sens',
    );
    el('pushTest').textContent = L('Push test (the paper’s protocol)', 'Test de poussées (protocole de l’article)');
    el('pushTest').title = L(
      '10 pushes of the panel’s force and duration, 5 s apart from t = 5 s, on a fresh walker',
      '10 poussées de la force et de la durée du panneau, toutes les 5 s à partir de t = 5 s, sur un marcheur neuf',
    );
  }

  function update(r: View | null) {
    texts();
    if (!r) return;
    const n = r.nStates;
    const half = n / 2;
    const leg = r.legs[r.stance]!;
    const legFr = r.kind === '2d' ? leg : leg === 'right' ? 'droite' : 'gauche';
    const cause =
      r.cause === 'contact'
        ? L('swing-foot contact', 'contact du pied libre')
        : r.cause === 'timer'
          ? L('its predecessor’s dt ran out', 'le dt du précédent écoulé')
          : L('the start', 'le départ');
    const status = el('status');
    if (r.fallTime >= 0) {
      status.className = 'bad';
      status.textContent = L(
        `Fell at t = ${r.fallTime.toFixed(2)} s in state ${r.fallState}: ${r.fallReason}`,
        `Tombé à t = ${r.fallTime.toFixed(2)} s dans l’état ${r.fallState} : ${r.fallReason}`,
      );
    } else if (r.stopped) {
      status.className = 'bad';
      status.textContent = r.stopped;
    } else {
      status.className = '';
      status.innerHTML = L(
        `<b>State ${r.state}</b>, leg ${leg} in stance; began at ${r.stateSince.toFixed(3)} s by ${cause}.`,
        `<b>État ${r.state}</b>, jambe ${legFr} en appui ; commencé à ${r.stateSince.toFixed(3)} s par ${cause}.`,
      );
    }
    el('fsm').innerHTML = Array.from({ length: n }, (_, s) => {
      const row = s % half;
      return `<span class="${s === r.state ? 'on' : ''}" data-state="${s}" title="${L('row', 'ligne')} ${row}">${s}</span>`;
    }).join('→');
    const f = (x: number, k = 3) => x.toFixed(k);
    const feedback =
      r.kind === '2d'
        ? `d = ${f(r.d[0]!)} m, v = ${f(r.v[0]!)} m/s → θd ${L('of the swing hip', 'de la hanche libre')} = ${f(r.swing[0]!)} rad; ` +
          `${L('torso target', 'cible du tronc')} ${f(r.trunkTarget!, 2)} rad, ${L('trunk', 'tronc')} ${f(r.trunk)} rad.`
        : `${L('sagittal', 'sagittal')}: d = ${f(r.d[0]!)} m, v = ${f(r.v[0]!)} m/s → θd = ${f(r.swing[0]!)} rad; ` +
          `${L('coronal', 'frontal')}: d = ${f(r.d[1]!)} m, v = ${f(r.v[1]!)} m/s → θd = ${f(r.swing[1]!)} rad; ` +
          `${L('pelvis tilt', 'inclinaison du bassin')} ${f(r.trunk)} rad.`;
    const speed = r.time > 0 ? r.distance / r.time : 0;
    const push = Math.hypot(r.push, r.pushLat);
    el('feedback').innerHTML =
      `${feedback}<br>${L('Walked', 'Parcouru')} ${r.distance.toFixed(2)} m ${L('in', 'en')} ${r.footfalls} ${L('steps', 'pas')}, ` +
      `${L('mean speed', 'vitesse moyenne')} ${speed.toFixed(2)} m/s; ${r.kind === '2d' ? L('hip', 'hanche') : L('pelvis', 'bassin')} ${r.height.toFixed(3)} m ${L('above the ground', 'au-dessus du sol')}` +
      (push !== 0 ? `; <b>${L('push', 'poussée')} ${push.toFixed(0)} N</b>` : '');
    el('torques').innerHTML =
      `<tr><th>${L('joint', 'articulation')}</th><th>|τ| / ${L('limit', 'limite')}</th><th>τ [N·m]</th><th>max |τ|</th><th>${L('limit', 'limite')}</th></tr>` +
      r.joints
        .map((name, i) => {
          const tau = r.tau[i]!;
          const lim = r.limits[i]!;
          const w = Math.min(100, (100 * Math.abs(tau)) / lim);
          const color = JOINT_COLORS[i % JOINT_COLORS.length]!;
          return `<tr><td><span class="swatch" style="background:${color}"></span>${fr() ? (JOINT_FR[name] ?? name) : name}</td>
            <td><div class="simbicon-bar"><div style="width:${w.toFixed(1)}%;background:${color}"></div></div></td>
            <td>${tau.toFixed(1)}</td><td>${r.maxTau[i]!.toFixed(0)}</td><td>${lim.toFixed(0)}</td></tr>`;
        })
        .join('');
  }

  function record(r: View) {
    const t = r.time;
    plots.state!.push(t, [r.state]);
    plots.speed!.push(t, [r.com[3]!]);
    plots.torso!.push(t, [r.trunk, r.trunkTarget ?? Number.NaN]);
    plots.torque!.push(t, [...r.legTau, r.legLimit, -r.legLimit]);
    for (const k of Object.keys(counts)) counts[k]!++;
  }

  function clearPlots() {
    for (const p of Object.values(plots)) p.clear();
    for (const k of Object.keys(counts)) counts[k] = 0;
  }

  function pushTest(progress: number | null, result: PushTestResult | null) {
    const out = el('pushResult');
    if (progress !== null) {
      out.textContent = L(
        `push test: ${(100 * progress).toFixed(0)} %…`,
        `test de poussées : ${(100 * progress).toFixed(0)} %…`,
      );
      return;
    }
    if (!result) {
      out.textContent = '';
      return;
    }
    const judged = result.pushes.filter((p) => p.survived !== null).length;
    out.innerHTML =
      `<b>${L('Push test', 'Test de poussées')}</b>: ${result.survived} / ${judged} ${L('survived', 'encaissées')} (${result.force.toFixed(0)} N, ${result.duration.toFixed(2)} s)` +
      (result.fell ? ` — ${L('fell at', 'tombé à')} ${result.fallTime?.toFixed(2)} s` : '') +
      '<br>' +
      result.pushes
        .map(
          (p) =>
            `<span class="${p.survived === true ? 'ok' : p.survived === false ? 'bad' : ''}">${p.time.toFixed(0)} s: ${p.survived === true ? '✓' : p.survived === false ? '✗' : '—'}</span>`,
        )
        .join(' ');
  }

  texts();
  return { update, record, clearPlots, pushTest, points: () => ({ ...counts }) };
}
