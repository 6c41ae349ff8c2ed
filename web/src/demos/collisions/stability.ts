// Detecting a lane that blew up or ran away, and explaining it by the penalty spring's dt limit.
import type { DemoContext } from '../../app/types';
import { LANES, N, type Lanes } from './lanes';

/** Pauses the page through ctx.explode when a lane's state is broken, non-finite or runaway. */
export function checkLanes(ctx: DemoContext, lanes: Lanes) {
  const lab = lanes.lab;
  for (let i = 0; i < N; i++) {
    const b = lab.broken(i);
    if (b.length)
      return explode(
        ctx,
        `lane ${LANES[i]} blew up at t = ${b[0]!.toFixed(3)} s (non-finite state, |v| > 1e4 m/s or energy above 100× its start)`,
      );
  }
  const s = lab.state();
  for (let i = 0; i < s.length; i++) {
    if (!Number.isFinite(s[i]!)) return explode(ctx, 'non-finite state');
  }
  const { positions: p, velocities: v } = lab.readout();
  for (let i = 0; i < N; i++) {
    const speed = Math.hypot(v[3 * i]!, v[3 * i + 1]!, v[3 * i + 2]!);
    if (speed > 1e4 || Math.abs(p[3 * i + 1]!) > 1e4)
      return explode(ctx, `runaway state in lane ${LANES[i]} (|v| = ${speed.toExponential(2)} m/s)`);
  }
}

function explode(ctx: DemoContext, why: string) {
  const num = (k: string) => Number(ctx.params[k]);
  const lim = 2 * Math.sqrt(num('mass') / num('k_pen'));
  ctx.explode({
    en: `${why}. The penalty spring k = ${num('k_pen')} N/m with m = ${num('mass')} kg is stable only for dt < 2·√(m/k) = ${lim.toPrecision(3)} s; dt is ${num('dt').toPrecision(3)} s. Lower dt or k, then reset.`,
    fr: `${why}. Le ressort de pénalité k = ${num('k_pen')} N/m avec m = ${num('mass')} kg n’est stable que pour dt < 2·√(m/k) = ${lim.toPrecision(3)} s ; dt vaut ${num('dt').toPrecision(3)} s. Réduisez dt ou k, puis réinitialisez.`,
  });
}
