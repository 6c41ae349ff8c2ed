// "Compare with the analytic solution" (issue 17): for the presets with a known solution — the
// dam break onto wet ground (Stoker) and onto a dry bed (Ritter), uniform in y, and the bowl
// (Thacker's plane lake sloshing in a paraboloid) — a cut through the basin along x at
// mid-height, the exact depth drawn over the simulated one, and
// the error norms of SWASHES (L1 = Σ|e|·dx, L2 = (Σ e²·dx)^½, L∞ = max|e|, e = η − η_exact)
// live. The exact profiles come from the core (core-rs/src/shallow_water/analytic.rs, through
// WASM), which validation/shallow_water/test_swashes.py checks against SWASHES's executable;
// the simulated row and the kernels' clock are read back together, so the profile is the
// exact one at the simulated time of the row.
import type { Plot, Text } from '../../app/types';
import { loadCore } from '../../app/wasm';
import { BOWL, DAM, DRY_DAM, SIDE } from './presets';
import type { Scene } from './scene';

type Core = Awaited<ReturnType<typeof loadCore>>;

/** An analytic solution of a preset: the core's case name, its parameters, what it is. */
export interface AnalyticCase {
  name: 'stoker' | 'ritter' | 'bowl';
  params: Record<string, number>;
  label: Text;
  /** The exact depth at y (m) from the core's profile along the centre line (the bowl's
   * ground rises by k·(y − yc)² across it; the dam breaks are uniform in y). */
  across(h: number, y: number): number;
}

const uniform = (h: number) => h;

/** The analytic solution of a preset at gravity g, or null when it has none. */
export function analyticCase(preset: string, g: number): AnalyticCase | null {
  if (preset === 'dam_break')
    return {
      name: 'stoker',
      params: { ...DAM, g },
      label: { en: 'Stoker (dam break onto wet ground)', fr: 'Stoker (rupture de barrage sur fond mouillé)' },
      across: uniform,
    };
  if (preset === 'dry_dam_break')
    return {
      name: 'ritter',
      params: { ...DRY_DAM, g },
      label: { en: 'Ritter (dam break onto a dry bed)', fr: 'Ritter (rupture de barrage sur fond sec)' },
      across: uniform,
    };
  if (preset === 'bowl')
    return {
      name: 'bowl',
      params: { ...BOWL, g },
      label: {
        en: 'Thacker (a plane lake sloshing in a paraboloid)',
        fr: 'Thacker (un lac plan qui oscille dans un paraboloïde)',
      },
      // the surface is a plane: off the centre line the depth is smaller by the ground's rise
      across: (h, y) => Math.max(0, h - BOWL.k * (y - BOWL.xc) ** 2),
    };
  return null;
}

/** One comparison: the simulated time, the norms, until when the solution holds in the box. */
export interface Comparison {
  case: string;
  /** The row compared (cells along y from the bottom) and its y (m). */
  row: number;
  y: number;
  t: number;
  validUntil: number;
  l1: number;
  l2: number;
  linf: number;
}

/** The error norms of SWASHES between two depth profiles of cell size dx. */
export function norms(h: ArrayLike<number>, exact: ArrayLike<number>, dx: number) {
  let l1 = 0;
  let l2 = 0;
  let linf = 0;
  for (let i = 0; i < h.length; i++) {
    const e = Math.abs(h[i]! - exact[i]!);
    l1 += e * dx;
    l2 += e * e * dx;
    linf = Math.max(linf, e);
  }
  return { l1, l2: Math.sqrt(l2), linf };
}

export interface Compare {
  /** Reads the cut and redraws (at most one read-back in flight). */
  update(): Promise<Comparison | null>;
  /** The last comparison (null when the preset has no analytic solution). */
  last(): Comparison | null;
  clear(): void;
}

export function createCompare(w: Scene, info: HTMLElement, core: Promise<Core>): Compare {
  const { ctx } = w;
  const plot: Plot = ctx.addPlot({
    title: {
      en: 'Cut at mid-height: depth η, simulated and exact (dam breaks, bowl)',
      fr: 'Coupe à mi-hauteur : hauteur η, simulée et exacte (ruptures de barrage, cuvette)',
    },
    xLabel: 'x [m]',
    yLabel: 'η [m]',
    mode: 'static',
    series: [
      { label: 'simulated', color: '#5fb3ff' },
      { label: 'exact', color: '#ffffff', dash: [5, 4] },
    ],
  });
  const line = document.createElement('p');
  line.className = 'analytic';
  info.appendChild(line);
  let pending = false;
  let latest: Comparison | null = null;

  const say = (t: Text) => {
    line.textContent = ctx.lang() === 'fr' ? t.fr : t.en;
  };

  async function update(): Promise<Comparison | null> {
    const c = analyticCase(String(ctx.params.preset), Number(ctx.params.gravity));
    if (!c || w.scenarioMode) {
      latest = null;
      plot.clear();
      say({
        en: 'Analytic comparison: choose a dam break (Stoker onto wet ground, Ritter onto a dry bed) or the bowl (Thacker).',
        fr: 'Comparaison analytique : choisir une rupture de barrage (Stoker sur fond mouillé, Ritter sur fond sec) ou la cuvette (Thacker).',
      });
      return null;
    }
    if (pending) return latest;
    pending = true;
    const sim = w.sim;
    try {
      const row = Math.floor(sim.ny / 2);
      const cut = await sim.readCut(row);
      if (sim !== w.sim) return latest; // rebuilt meanwhile
      const m = await core;
      const xs = Float64Array.from({ length: sim.nx }, (_, i) => (i + 0.5) * sim.dx);
      const json = JSON.stringify(c.params);
      const y = (row + 0.5) * sim.dx;
      const exact = m.waterAnalytic(c.name, json, xs, cut.time).map((h) => c.across(h, y));
      const validUntil = m.waterAnalyticValidUntil(c.name, json, sim.nx * sim.dx);
      const n = norms(cut.eta, exact, sim.dx);
      latest = { case: c.name, row, y, t: cut.time, validUntil, ...n };
      plot.set([Array.from(xs), Array.from(cut.eta), Array.from(exact)]);
      const f = (x: number) => x.toExponential(2);
      const valid = cut.time <= validUntil;
      const norm = `L1 = ${f(n.l1)} m², L2 = ${f(n.l2)} m^1.5, L∞ = ${f(n.linf)} m`;
      say({
        en: `Exact: ${c.label.en}, at t = ${cut.time.toFixed(3)} s on y = ${latest.y.toFixed(2)} m: ${norm}${valid ? '' : ` (past t = ${validUntil.toFixed(2)} s, when the first wave reached a wall of the ${SIDE} m box: the exact solution is that of an endless channel)`}.`,
        fr: `Exacte : ${c.label.fr}, à t = ${cut.time.toFixed(3)} s sur y = ${latest.y.toFixed(2)} m : ${norm}${valid ? '' : ` (après t = ${validUntil.toFixed(2)} s, quand la première onde a atteint un mur du bassin de ${SIDE} m : la solution exacte est celle d’un canal infini)`}.`,
      });
      return latest;
    } finally {
      pending = false;
    }
  }

  return {
    update,
    last: () => latest,
    clear() {
      latest = null;
      plot.clear();
    },
  };
}
