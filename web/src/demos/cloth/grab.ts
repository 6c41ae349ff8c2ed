// Pointer interaction: picking a cloth vertex, dragging it, and projecting vertices to the screen.
import { pointerDrag } from '../../app/pointer';
import { closestPointIndex, rayPlane, type Vec3 } from '../../gpu';
import { offsetOf, world, type Scene } from './scene';

/** The vertex (of either cloth) nearest to the picking ray through a client point, in world space. */
export function pick(s: Scene, clientX: number, clientY: number): { i: number; c: number; point: Vec3 } | null {
  const ray = s.ctx.renderer.pickRay(clientX, clientY);
  let best: { i: number; c: number; point: Vec3; d: number } | null = null;
  for (let c = 0; c < 2; c++) {
    const x = world(s, c);
    const i = closestPointIndex(ray.origin, ray.dir, x, 0.05);
    if (i < 0) continue;
    const p: Vec3 = [x[3 * i]!, x[3 * i + 1]!, x[3 * i + 2]!];
    const d = Math.hypot(p[0] - ray.origin[0], p[1] - ray.origin[1], p[2] - ray.origin[2]);
    if (!best || d < best.d) best = { i, c, point: p, d };
  }
  return best;
}

/** Both cloths hold vertex i at the same local target. */
export function grabAt(s: Scene, i: number, local: Vec3) {
  for (const cl of s.cloths) cl.grab(i, local[0], local[1], local[2]);
}

/**
 * Grab and drag: the nearest vertex to the picking ray (of either cloth) is held by both
 * cloths at the same local target, on the plane through it facing the camera. Returns the
 * function that detaches the handlers.
 */
export function attachDrag(s: Scene): () => void {
  const { ctx, cloths } = s;
  return pointerDrag(ctx.canvas, ctx.renderer.camera, {
    start(e) {
      if (e.shiftKey) return false;
      const hit = pick(s, e.clientX, e.clientY);
      if (!hit) return false;
      const d = ctx.renderer.pickRay(e.clientX, e.clientY).dir;
      const off = offsetOf(s, hit.c);
      s.grabbed = {
        i: hit.i,
        c: hit.c,
        point: [hit.point[0] - off, hit.point[1], hit.point[2]],
        normal: [-d[0], -d[1], -d[2]],
      };
      grabAt(s, hit.i, s.grabbed.point);
      return true;
    },
    move(e) {
      const grabbed = s.grabbed;
      if (!grabbed) return;
      const ray = ctx.renderer.pickRay(e.clientX, e.clientY);
      // the ray in the grabbed cloth's local frame, cut by the plane through the vertex facing the camera
      const off = offsetOf(s, grabbed.c);
      const o: Vec3 = [ray.origin[0] - off, ray.origin[1], ray.origin[2]];
      const t = rayPlane(o, ray.dir, grabbed.point, grabbed.normal);
      if (t === null || !Number.isFinite(t)) return;
      grabAt(s, grabbed.i, [o[0] + t * ray.dir[0], o[1] + t * ray.dir[1], o[2] + t * ray.dir[2]]);
    },
    end() {
      if (!s.grabbed) return;
      s.grabbed = null;
      for (const cl of cloths) cl.release();
    },
  });
}

/** Screen-space position (client px) of vertex i of cloth c. */
export function project(s: Scene, c: number, i: number): number[] {
  const canvas = s.ctx.canvas;
  const x = world(s, c);
  const k = 3 * i;
  const vp = s.ctx.renderer.camera.viewProj(canvas.width / Math.max(1, canvas.height));
  const p = [x[k]!, x[k + 1]!, x[k + 2]!, 1];
  const clip = [0, 1, 2, 3].map((r) => vp[r]! * p[0]! + vp[4 + r]! * p[1]! + vp[8 + r]! * p[2]! + vp[12 + r]! * p[3]!);
  const rect = canvas.getBoundingClientRect();
  return [
    rect.left + ((clip[0]! / clip[3]! + 1) / 2) * rect.width,
    rect.top + ((1 - clip[1]! / clip[3]!) / 2) * rect.height,
  ];
}
