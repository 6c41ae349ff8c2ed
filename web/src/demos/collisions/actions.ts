// The chapter's automation actions (pantin.call): rebounds, apex heights, grab and release, screen positions.
import type { DemoContext, DemoInstance } from '../../app/types';
import { RADIUS, type Lanes } from './lanes';

export function collisionActions(ctx: DemoContext, lanes: Lanes): NonNullable<DemoInstance['actions']> {
  return {
    /** Highest point of the last completed arc of each ground lane (m; NaN before two contacts). */
    rebounds: () => [0, 1, 2].map((i) => lanes.lab.last_rebound(i)),
    /** Apex heights of the completed arcs, per ground lane: h_{n+1}/h_n = r². */
    apexes: () => lanes.apexes.map((a) => a.slice()),
    /** Hold ground lane `lane` at (x, y) (m) as the mouse would; release() lets it fall. */
    grab: (lane: unknown, x: unknown, y: unknown) => {
      const l = Number(lane);
      if (!(l >= 0 && l < 3)) throw new Error('grab: lane must be 0, 1 or 2 (the ground lanes)');
      const s = lanes.lab.state();
      lanes.grab(l, [Number(x), Number(y), s[3 * l + 2]!]);
      return Array.from(lanes.lab.state().slice(3 * l, 3 * l + 3));
    },
    release: () => lanes.release(),
    /** Canvas pixel (CSS px from the top-left) of a particle's centre. */
    screenOf: (lane: unknown) => {
      const l = Number(lane);
      const s = lanes.lab.state();
      const c = ctx.canvas;
      const m = ctx.renderer.camera.viewProj(c.clientWidth / c.clientHeight);
      const p = [s[3 * l]!, s[3 * l + 1]! + (l < 3 ? RADIUS : 0), s[3 * l + 2]!, 1];
      const clip = [0, 1, 2, 3].map((r) => m[r]! * p[0]! + m[4 + r]! * p[1]! + m[8 + r]! * p[2]! + m[12 + r]! * p[3]!);
      return [((clip[0]! / clip[3]! + 1) / 2) * c.clientWidth, ((1 - clip[1]! / clip[3]!) / 2) * c.clientHeight];
    },
  };
}
