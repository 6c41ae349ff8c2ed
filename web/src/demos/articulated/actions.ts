// The automation actions of the chapter (pantin.call(name, ...args)).
import type { DemoInstance } from '../../app/types';
import type { CostOptions, CostResult } from './cost';
import type { Loader } from './loading';
import type { Panel } from './panel';
import { readouts, type ArtState } from './state';

type Actions = NonNullable<DemoInstance['actions']>;

export interface CostRunner {
  /** Measures cost against n (drawn on the cost plot when `plot`); resolves with the result. */
  run(o: CostOptions, plot: boolean): Promise<CostResult>;
  last(): CostResult | null;
}

export function articulatedActions(
  s: ArtState,
  panel: Panel,
  cost: CostRunner,
  highlight: (k: number) => void,
  loader: Loader,
): Actions {
  /** A run by core method name or index (default: the solid one). */
  const run = (m: unknown): number => {
    if (m === undefined) return s.highlight;
    if (typeof m === 'number') return m;
    const k = s.methods.indexOf(String(m));
    if (k < 0) throw new Error(`no run '${String(m)}' (runs: ${s.methods.join(', ')})`);
    return k;
  };
  return {
    /** The runs, in order (core names: aba, baraff, crba, rapier-multibody, rapier-impulse). */
    methods: () => [...s.methods],
    /** Every run's read-out, with the page's ms/step and whether it was suspended. */
    readouts: () =>
      readouts(s).map((r, k) => ({ ...r, msPerStep: s.stepMs[k] ?? 0, suspended: s.suspended[k] ?? false })),
    /** FNV-1a hash of a run's (q, q̇), as `pantin articulated run --method M` prints it. */
    hash: (m: unknown) => s.lab?.hash(run(m)) ?? '',
    q: (m: unknown) => Array.from(s.lab?.q(run(m)) ?? []),
    qd: (m: unknown) => Array.from(s.lab?.qd(run(m)) ?? []),
    com: (m: unknown) => Array.from(s.lab?.com(run(m)) ?? []),
    /**
     * The mechanism: label, bodies, dof, body names; the last build error ('' if none); the name
     * of the student's file the skeleton comes from (null: a library clip, or not a skeleton).
     */
    info: () => ({
      label: s.lab?.label() ?? '',
      bodies: s.lab?.bodies() ?? 0,
      nv: s.lab?.nv() ?? 0,
      names: s.lab?.body_names() ?? [],
      buildError: s.buildError,
      file: s.labFile,
    }),
    /**
     * Builds the skeleton of BVH text as the student's own file named `name` (as a local file
     * would: the mechanism becomes skeleton, the file is not in the URL); false on error, with
     * the message (naming the BVH line) in info().buildError and the previous lab running on.
     */
    loadBvh: (text: unknown, name: unknown) => loader.loadText(String(text), String(name ?? 'clip.bvh')),
    /** Why each run stopped ('' while it runs). */
    failures: () => [...s.failed],
    /** Finite points drawn per plot (energy, drift, ms, cost) and method since the last reset. */
    plotPoints: () => panel.plotPoints(),
    /** Draws run m (name or index) solid, the others as ghosts. */
    highlight: (m: unknown) => {
      highlight(run(m));
      return s.methods[s.highlight];
    },
    /** "Measure cost against n" (the button): { joint?, ns?, methods?, budgetMs? } → rows and slopes. */
    measureCost: (o: unknown) => cost.run((o ?? {}) as CostOptions, true),
    lastCost: () => cost.last(),
    /** The same timing without touching the plot (benchmarks): rows { method, n, nv, ms_per_step }. */
    bench: (o: unknown) => cost.run((o ?? {}) as CostOptions, false),
  };
}
