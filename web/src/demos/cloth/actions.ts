// The cloth page's automation actions (pantin.call): grab, trace hashes, core parameters, bench.
import type { DemoInstance } from '../../app/types';
import { grabAt, pick, project } from './grab';
import { isPositionBased } from './params';
import { offsetOf, type ClothJs, type Scene } from './scene';

export function clothActions(s: Scene): NonNullable<DemoInstance['actions']> {
  const { ctx, core, cloths } = s;
  const cam = ctx.renderer.camera;
  const paramsOf = (cl: ClothJs) => Object.fromEntries(core.cloth_param_names().map((n: string) => [n, cl.param(n)]));
  return {
    /** Grabs vertex i of both cloths and drags it toward the local point (x, y, z) (m). */
    grab: (i: unknown, x: unknown, y: unknown, z: unknown) => {
      grabAt(s, Number(i), [Number(x), Number(y), Number(z)]);
      return cloths.map((c) => c.grabbed());
    },
    /** Releases the grabbed vertex. */
    release: () => {
      for (const c of cloths) c.release();
      cam.enabled = true;
    },
    /** Grabs the vertex under the client point (px), as the mouse does; returns its index or -1. */
    grabAtPixel: (px: unknown, py: unknown) => {
      const hit = pick(s, Number(px), Number(py));
      if (!hit) return -1;
      const off = offsetOf(s, hit.c);
      grabAt(s, hit.i, [hit.point[0] - off, hit.point[1], hit.point[2]]);
      return hit.i;
    },
    /** Turns both trace hashes on (restarting them) or off. */
    trace: (on: unknown) => {
      for (const c of cloths) c.set_trace(Boolean(on));
    },
    /** The two trace hashes (16 hex digits). */
    hash: () => cloths.map((c) => c.trace_hash()),
    /** Core parameters of cloth 0 or 1, by core name (for `pantin cloth step --params`). */
    coreParams: (c: unknown) => paramsOf(cloths[Number(c) === 1 ? 1 : 0]!),
    /** One solver iteration of the position-based cloths (debug mode); returns their [substep, iteration]. */
    iterate: () => cloths.map((c, k) => (isPositionBased(ctx.params, k) ? Array.from(c.debug_iterate()) : [])),
    /** Times steps of the left cloth alone (after a 1.5 s warm-up): { ms_per_step, steps, params }. */
    bench: (seconds: unknown) => {
      const cl = cloths[0]!;
      const warm = performance.now() + 1500;
      while (performance.now() < warm) {
        cl.step(1);
        if (cl.exploded()) cl.reset();
      }
      cl.reset();
      let steps = 0;
      const t0 = performance.now();
      while (performance.now() - t0 < Number(seconds) * 1000) {
        cl.step(1);
        steps++;
      }
      const ms = (performance.now() - t0) / steps;
      const params = paramsOf(cl);
      cl.reset();
      return { ms_per_step: ms, steps, exploded: cl.exploded(), params };
    },
    /** Why each cloth exploded ('' when it runs). */
    exploded: () => cloths.map((c) => c.exploded()),
    /** Screen-space position (client px) of vertex i of cloth c, for pointer-driven tests. */
    project: (c: unknown, i: unknown) => project(s, Number(c), Number(i)),
  };
}
