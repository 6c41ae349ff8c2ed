// Stepping the tracker: a plot point about every 1/60 s simulated, then the explosion check.
import type { DemoContext } from '../../app/types';
import type { PdTrackerJs } from '../../pkg/pantin_core.js';
import type { Panel } from './panel';
import type { PdState } from './state';

/** Pauses the page (ctx.explode) with the tracker's reason and hint if it blew up. */
function check(ctx: DemoContext, tracker: PdTrackerJs) {
  const P = ctx.params;
  const why = tracker.exploded();
  if (!why) return;
  const mode = P.mode === 'motors' ? 'motors' : 'explicit PD';
  ctx.explode({
    en: `${why} (${mode}, dt = ${(1000 * Number(P.dt)).toFixed(3)} ms). ${tracker.stability_hint()} Lower dt, lower kp or kd, or switch to rapier motors, then reset.`,
    fr: `${why} (${mode}, dt = ${(1000 * Number(P.dt)).toFixed(3)} ms). ${tracker.stability_hint()} Réduisez dt, kp ou kd, ou passez aux moteurs rapier, puis réinitialisez.`,
  });
}

/** Advances the tracker n steps (DemoInstance.step). */
export function stepTracker(ctx: DemoContext, s: PdState, panel: Panel, n: number) {
  const tracker = s.tracker;
  if (!tracker) return;
  // record about 60 plot points per simulated second whatever dt is
  const every = Math.max(1, Math.round(1 / 60 / Number(ctx.params.dt)));
  let left = n;
  while (left > 0) {
    const k = Math.min(left, every);
    const done = tracker.step(k);
    left -= k;
    panel.record();
    if (done < k) break;
  }
  check(ctx, tracker);
}
