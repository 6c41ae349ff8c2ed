// The chapter's four plots (x(t), E/E0, phase portrait, stability sweep) and the phase trails.
import type { Plot } from '../../app/types';
import { labState, M } from './state';
import { COLORS, KEYS, NAMES, NAMES_FR, type Scene } from './system';

export interface Plots {
  sweepPlot: Plot;
  /** Empties the trails and the time plots. */
  resetTrails(): void;
  /** Pushes the lab's current state (and the truth) onto the plots and trails. */
  record(): void;
  /** Re-sends the phase portrait if its trails grew since the last call. */
  flushPhase(): void;
}

export function createPlots(s: Scene, truth: () => number[]): Plots {
  const { ctx } = s;
  const P = ctx.params;
  // plot legends in the page's language (the page is rebuilt when it changes)
  const names = ctx.lang() === 'fr' ? NAMES_FR : NAMES;
  const analyticLabel = ctx.lang() === 'fr' ? 'analytique' : 'analytic';
  const xPlot = ctx.addPlot({
    title: {
      en: 'Position x(t) (θ for the pendulum); dashed: analytic',
      fr: 'Position x(t) (θ pour le pendule) ; pointillé : analytique',
    },
    xLabel: 't [s]',
    yLabel: 'x',
    mode: 'time',
    window: 1500,
    series: [
      ...names.map((n, i) => ({ label: n, color: COLORS[i]! })),
      { label: analyticLabel, color: '#ffffff', dash: [5, 4] },
    ],
  });
  const ePlot = ctx.addPlot({
    title: { en: 'Energy E(t)/E0', fr: 'Énergie E(t)/E0' },
    xLabel: 't [s]',
    yLabel: 'E/E0',
    mode: 'time',
    window: 1500,
    series: names.map((n, i) => ({ label: n, color: COLORS[i]! })),
  });
  const phase = ctx.addPlot({
    title: { en: 'Phase portrait (x, v)', fr: 'Portrait de phase (x, v)' },
    xLabel: 'x',
    yLabel: 'v',
    mode: 'xy',
    series: [
      ...names.map((n, i) => ({ label: n, color: COLORS[i]! })),
      { label: analyticLabel, color: '#ffffff', dash: [5, 4] },
    ],
  });
  const sweepPlot = ctx.addPlot({
    title: {
      en: 'Stability sweep (WGSL compute): log10 E/E0 after 20 periods vs ω·dt',
      fr: 'Balayage de stabilité (calcul WGSL) : log10 E/E0 après 20 périodes selon ω·dt',
    },
    xLabel: 'ω·dt',
    yLabel: 'log10 E/E0',
    mode: 'static',
    logX: true,
    marker: true,
    series: names.map((n, i) => ({ label: n, color: COLORS[i]! })),
  });

  let trail: [number[], number[]][] = [];
  let trailChanged = true; // the phase plot is re-sent only when its trails grew

  return {
    sweepPlot,
    resetTrails() {
      trailChanged = true;
      trail = Array.from({ length: M + 1 }, () => [[], []] as [number[], number[]]);
      xPlot.clear();
      ePlot.clear();
    },
    record() {
      const st = labState(s.lab);
      const t = st.t();
      const e0 = st.e0();
      const tr_ = truth();
      xPlot.push(t, [...KEYS.map((k, i) => (P[k] ? st.x(i) : NaN)), tr_[0] ?? NaN]);
      ePlot.push(
        t,
        KEYS.map((k, i) => (P[k] ? st.energy(i) / e0 : NaN)),
      );
      for (let i = 0; i < M; i++) {
        const tl = trail[i]!;
        tl[0].push(P[KEYS[i]!] ? st.x(i) : NaN);
        tl[1].push(P[KEYS[i]!] ? st.v(i) : NaN);
        if (tl[0].length > 1500) {
          tl[0].shift();
          tl[1].shift();
        }
      }
      trailChanged = true;
      const ta = trail[M]!;
      ta[0].push(tr_[0] ?? NaN);
      ta[1].push(tr_[1] ?? NaN);
      if (ta[0].length > 1500) {
        ta[0].shift();
        ta[1].shift();
      }
    },
    flushPhase() {
      if (trailChanged) {
        phase.set(trail.map(([a, b]) => [a.slice(), b.slice()] as [number[], number[]]));
        trailChanged = false;
      }
    },
  };
}
