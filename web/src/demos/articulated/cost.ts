// "Cost against n": each method alone on chains of n links, its ms per step timed around
// step_run in the page (WASM), a point at a time with a yield to the event loop between points,
// and the least-squares slope of log(ms) against log(n) between n = 25 and 200.
import type { Core } from './state';

export const COST_NS = [1, 2, 5, 10, 25, 50, 100, 200];
export const COST_METHODS = ['aba', 'baraff', 'crba', 'rapier-multibody', 'rapier-impulse'];
/** The slope is fitted over n in [SLOPE_FROM, SLOPE_TO]. */
export const SLOPE_FROM = 25;
export const SLOPE_TO = 200;
/** Once a method's step takes longer than this (ms), its larger n are skipped. */
export const SKIP_ABOVE_MS = 200;

export interface CostOptions {
  joint?: 'hinge' | 'ball';
  ns?: number[];
  methods?: string[];
  /** Wall time spent timing one point (ms); the fastest of five batches is kept. */
  budgetMs?: number;
  /** Skip a method's larger n once one step takes longer than this (ms; default SKIP_ABOVE_MS). */
  skipAboveMs?: number;
  /** Parameters given to every lab (dt, integrator, …); links, joint and the method flags are the measurement's. */
  params?: Record<string, unknown>;
}

export interface CostRow {
  method: string;
  n: number;
  nv: number;
  /** null when skipped. */
  ms_per_step: number | null;
  steps: number;
  skipped?: string;
}

export interface CostResult {
  joint: string;
  ns: number[];
  methods: string[];
  rows: CostRow[];
  /** Slope of log(ms) against log(n) over [SLOPE_FROM, SLOPE_TO] (null with fewer than 2 points). */
  slopes: Record<string, number | null>;
  /** Methods cut short, and why. */
  skipped: string[];
}

/** Least-squares slope of log y against log x. */
export function logLogSlope(xs: number[], ys: number[]): number | null {
  const pts = xs.map((x, i) => [Math.log(x), Math.log(ys[i]!)] as const).filter(([a, b]) => isFinite(a) && isFinite(b));
  if (pts.length < 2) return null;
  const mx = pts.reduce((s, p) => s + p[0], 0) / pts.length;
  const my = pts.reduce((s, p) => s + p[1], 0) / pts.length;
  let sxy = 0;
  let sxx = 0;
  for (const [a, b] of pts) {
    sxy += (a - mx) * (b - my);
    sxx += (a - mx) * (a - mx);
  }
  return sxx > 0 ? sxy / sxx : null;
}

const nextTask = () => new Promise<void>((r) => setTimeout(r, 0));

/** Steps one lab takes before the timing moves to a fresh one (0.4 s at h = 1 ms: under symplectic
 * Euler a chain of 200 balls runs away after 0.5 s, one of 25 hinges after 35 s; the cost of a
 * step does not depend on the state for the in-house methods). */
const MAX_STEPS_PER_LAB = 400;

/**
 * Times one method on one chain: batches double until one lasts a millisecond (the page's clock
 * is coarse, 0.1 ms), then five batches of a fifth of the budget each; the fastest is kept.
 */
function timePoint(
  core: Core,
  method: string,
  n: number,
  o: CostOptions,
): { ms: number; steps: number; nv: number; failed: string } {
  const flags = Object.fromEntries(COST_METHODS.map((m) => [m.replace('-', '_'), m === method]));
  const json = JSON.stringify({
    ...(o.params ?? {}),
    mechanism: 'chain',
    links: n,
    joint: o.joint ?? 'hinge',
    ...flags,
  });
  let lab = new core.ArticulatedLabJs(json, '', '');
  let onLab = 0;
  let steps = 0;
  const timed = (k: number): number => {
    if (onLab + k > MAX_STEPS_PER_LAB) {
      lab.free();
      lab = new core.ArticulatedLabJs(json, '', '');
      lab.step_run(0, 1); // the first step allocates: not timed
      onLab = 1;
      steps += 1;
    }
    const t0 = performance.now();
    lab.step_run(0, k);
    const ms = performance.now() - t0;
    onLab += k;
    steps += k;
    return ms;
  };
  try {
    const budget = o.budgetMs ?? 60;
    const first = timed(1);
    if (first > (o.skipAboveMs ?? SKIP_ABOVE_MS)) return { ms: first, steps, nv: lab.nv(), failed: lab.failed(0) };
    let batch = 1;
    let ms = timed(batch);
    while (ms < 1 && batch < 256 && !lab.failed(0)) {
      batch *= 2;
      ms = timed(batch);
    }
    const perStep = Math.max(ms / batch, 1e-5);
    batch = Math.max(1, Math.min(MAX_STEPS_PER_LAB - 1, Math.round(budget / 5 / perStep)));
    // each of five repetitions sums batches until it holds at least 2 ms (and a fifth of the
    // budget): the page's clock ticks every 0.1 ms, so one short batch can read 0
    const perRep = Math.max(2, budget / 5);
    let best = Infinity;
    for (let rep = 0; rep < 5 && !lab.failed(0); rep++) {
      let ms = 0;
      let k = 0;
      while (ms < perRep && !lab.failed(0)) {
        ms += timed(batch);
        k += batch;
      }
      if (ms > 0) best = Math.min(best, ms / k);
    }
    return { ms: best, steps, nv: lab.nv(), failed: lab.failed(0) };
  } finally {
    lab.free();
  }
}

/** Measures every method against n; `progress` hears after each point (to update a plot). */
export async function measureCost(
  core: Core,
  o: CostOptions,
  progress: (r: CostResult) => void,
  cancelled: () => boolean,
): Promise<CostResult> {
  const ns = o.ns ?? COST_NS;
  const methods = o.methods ?? COST_METHODS;
  const res: CostResult = { joint: o.joint ?? 'hinge', ns, methods, rows: [], slopes: {}, skipped: [] };
  for (const m of methods) {
    // V8 compiles WASM in tiers: a short untimed run first, so the first points are not the baseline tier's
    if (cancelled()) return res;
    timePoint(core, m, 25, { ...o, budgetMs: 30 });
    await nextTask();
    let skip = '';
    for (const n of ns) {
      if (cancelled()) return res;
      if (skip) {
        res.rows.push({ method: m, n, nv: 0, ms_per_step: null, steps: 0, skipped: skip });
        continue;
      }
      const p = timePoint(core, m, n, o);
      res.rows.push({
        method: m,
        n,
        nv: p.nv,
        ms_per_step: p.failed ? null : p.ms,
        steps: p.steps,
        skipped: p.failed || undefined,
      });
      if (p.failed) {
        skip = p.failed;
        res.skipped.push(`${m}: ${p.failed}`);
      } else if (p.ms > (o.skipAboveMs ?? SKIP_ABOVE_MS)) {
        skip = `one step took ${p.ms.toFixed(0)} ms at n = ${n}`;
        res.skipped.push(`${m}: larger n skipped (${skip})`);
      }
      res.slopes = slopes(res);
      progress(res);
      await nextTask(); // the page stays responsive between points
    }
  }
  res.slopes = slopes(res);
  return res;
}

function slopes(r: CostResult): Record<string, number | null> {
  const out: Record<string, number | null> = {};
  for (const m of r.methods) {
    const pts = r.rows.filter((x) => x.method === m && x.ms_per_step !== null && x.n >= SLOPE_FROM && x.n <= SLOPE_TO);
    out[m] = logLogSlope(
      pts.map((x) => x.n),
      pts.map((x) => x.ms_per_step!),
    );
  }
  return out;
}
