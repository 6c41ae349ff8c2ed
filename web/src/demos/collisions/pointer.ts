// Grabbing a ground-lane ball with the mouse (picking ray) and dragging it in its lane's plane.
import { pointerDrag } from '../../app/pointer';
import type { DemoContext } from '../../app/types';
import { rayPlane, raySphere } from '../../gpu';
import { RADIUS, type Lanes } from './lanes';

/** Drags on the canvas (shift leaves the press to the camera); returns what removes the listeners. */
export function grabBalls(ctx: DemoContext, lanes: Lanes): () => void {
  return pointerDrag(ctx.canvas, ctx.renderer.camera, {
    start(e) {
      if (e.shiftKey) return false;
      const { origin, dir } = ctx.renderer.pickRay(e.clientX, e.clientY);
      const s = lanes.lab.readout().positions;
      let best = -1;
      let bestT = Infinity;
      for (let i = 0; i < 3; i++) {
        const t = raySphere(origin, dir, [s[3 * i]!, s[3 * i + 1]! + RADIUS, s[3 * i + 2]!], 2.5 * RADIUS);
        if (t !== null && t < bestT) {
          bestT = t;
          best = i;
        }
      }
      if (best < 0) return false;
      lanes.grab(best, [s[3 * best]!, s[3 * best + 1]!, s[3 * best + 2]!]);
      return true;
    },
    move(e) {
      const held = lanes.held;
      if (!held) return;
      const { origin, dir } = ctx.renderer.pickRay(e.clientX, e.clientY);
      // drag in the vertical plane of the lane (z = const), facing the camera
      const t = rayPlane(origin, dir, [0, 0, held.p[2]], [0, 0, 1]);
      if (t === null) return;
      const y = Math.min(8, Math.max(0, origin[1] + t * dir[1] - RADIUS));
      const x = Math.min(5, Math.max(-5, origin[0] + t * dir[0]));
      held.p = [x, y, held.p[2]];
      lanes.applyHold();
    },
    end: () => lanes.release(),
  });
}
