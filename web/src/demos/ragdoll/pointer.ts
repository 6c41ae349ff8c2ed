// Clicks on the canvas: throw a ball along the picking ray and select the joint of the body hit.
import { pointerClick } from '../../app/pointer';
import type { DemoContext } from '../../app/types';
import { closestPointIndex } from '../../gpu';
import { num, shown, type RagdollState } from './state';

const BALL_RADIUS = 0.08;

/** Selects the joint whose child is body b (the root has none: its first child joint). */
function selectBody(s: RagdollState, b: number) {
  const child = s.rags[0]!.joint_children();
  s.selected = child.indexOf(b);
  if (s.selected < 0 && child.length > 0) s.selected = 0;
}

/** In the mocap, selects the body nearest the ray; once limp, selects the body hit and throws a ball into both worlds. */
function throwAt(ctx: DemoContext, s: RagdollState, clientX: number, clientY: number) {
  const P = ctx.params;
  const ray = ctx.renderer.pickRay(clientX, clientY);
  const r = s.rags[shown(P)];
  if (!r) return;
  if (!r.limp()) {
    // in the mocap: select the body nearest the ray (capsule centres)
    const c = r.mocap_capsules(s.t);
    const centres = new Float32Array(c.length / 2);
    for (let b = 0; b < c.length / 6; b++)
      for (let k = 0; k < 3; k++) centres[3 * b + k] = (c[6 * b + k]! + c[6 * b + 3 + k]!) / 2;
    const b = closestPointIndex(ray.origin, ray.dir, centres, 0.15);
    if (b >= 0) selectBody(s, b);
    return;
  }
  const hit = r.pick(ray.origin[0], ray.origin[1], ray.origin[2], ray.dir[0], ray.dir[1], ray.dir[2]);
  s.lastPick = hit ?? { kind: 0, body: -1, distance: Infinity };
  if (s.lastPick.kind === 1) selectBody(s, s.lastPick.body);
  for (const x of s.rags)
    x.throw_ball(
      ray.origin[0],
      ray.origin[1],
      ray.origin[2],
      ray.dir[0],
      ray.dir[1],
      ray.dir[2],
      num(P, 'ball_speed'),
      BALL_RADIUS,
      num(P, 'ball_mass'),
    );
}

/** Listens for clicks without shift on the canvas; returns the function that stops listening. */
export function listenClicks(ctx: DemoContext, s: RagdollState): () => void {
  return pointerClick(
    ctx.canvas,
    (e) => !e.shiftKey,
    (e) => throwAt(ctx, s, e.clientX, e.clientY),
  );
}
