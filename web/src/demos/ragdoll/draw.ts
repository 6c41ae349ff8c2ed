// Drawing: ground, scenery boxes, the shown ragdoll (or its mocap), the balls and the joint limits.
import type { DemoContext } from '../../app/types';
import type { Vec3 } from '../../gpu';
import type { RagdollJs } from '../../pkg/pantin_core.js';
import { fromRotVec, qmul, rot } from './quat';
import { shown, type RagdollState, type RGBA } from './state';

const BODY: RGBA = [0.86, 0.72, 0.55, 1];
const MOCAP: RGBA = [0.6, 0.75, 0.9, 1];
const BALL: RGBA = [0.9, 0.3, 0.3, 1];
const BOX: RGBA = [0.55, 0.6, 0.65, 1];

/** Joint limits drawn as cones and arcs, with each joint's frame (all, the selected one or none). */
function drawLimits(ctx: DemoContext, s: RagdollState, r: RagdollJs) {
  const P = ctx.params;
  const f = r.joint_frames(s.t);
  const nj = f.length / 15;
  const which =
    P.limits === 'all' ? [...Array(nj).keys()] : P.limits === 'selected' && s.selected >= 0 ? [s.selected] : [];
  const L = 0.15;
  for (const j of which) {
    const o = 15 * j;
    const a: Vec3 = [f[o]!, f[o + 1]!, f[o + 2]!];
    const q = f.subarray(o + 3, o + 7);
    const yc: Vec3 = [f[o + 7]!, f[o + 8]!, f[o + 9]!];
    const kind = f[o + 10]!;
    const [l0, l1, l2, l3] = [f[o + 11]!, f[o + 12]!, f[o + 13]!, f[o + 14]!];
    const at = (v: Vec3, sc = L): number[] => [a[0] + sc * v[0], a[1] + sc * v[1], a[2] + sc * v[2]];
    const axes: [Vec3, RGBA][] = [
      [
        [1, 0, 0],
        [1, 0.3, 0.3, 1],
      ],
      [
        [0, 1, 0],
        [0.3, 1, 0.3, 1],
      ],
      [
        [0, 0, 1],
        [0.35, 0.55, 1, 1],
      ],
    ];
    for (const [v, c] of axes) ctx.renderer.lines(new Float32Array([...a, ...at(rot(q, v), 0.6 * L)]), c);
    const pts: number[] = [];
    if (kind === 0) {
      // swing cone: the bone axis y turned by the rotation vector (sx cos φ, 0, sz sin φ)
      for (let k = 0; k <= 48; k++) {
        const phi = (2 * Math.PI * k) / 48;
        const dq = fromRotVec([l0 * Math.cos(phi), 0, l1 * Math.sin(phi)]);
        pts.push(...at(rot(qmul(q, dq), [0, 1, 0])));
      }
      const spokes: number[] = [];
      for (let k = 0; k < 48; k += 6) spokes.push(...a, ...pts.slice(3 * k, 3 * k + 3));
      ctx.renderer.lines(new Float32Array(spokes), [1, 0.8, 0.3, 0.6]);
      // twist arc: x turned about y from lo to hi
      const arc: number[] = [];
      for (let k = 0; k <= 24; k++)
        arc.push(...at(rot(qmul(q, fromRotVec([0, l2 + ((l3 - l2) * k) / 24, 0])), [1, 0, 0]), 0.8 * L));
      ctx.renderer.polyline(new Float32Array(arc), [0.3, 1, 0.6, 1]);
    } else {
      // hinge: the bone axis turned about x from lo to hi
      for (let k = 0; k <= 32; k++)
        pts.push(...at(rot(qmul(q, fromRotVec([l0 + ((l1 - l0) * k) / 32, 0, 0])), [0, 1, 0])));
      ctx.renderer.lines(new Float32Array([...a, ...pts.slice(0, 3), ...a, ...pts.slice(-3)]), [1, 0.8, 0.3, 0.8]);
    }
    ctx.renderer.polyline(new Float32Array(pts), [1, 0.8, 0.3, 1]);
    ctx.renderer.lines(new Float32Array([...a, ...at(yc, 1.3 * L)]), [1, 1, 0.2, 1]);
  }
}

/** Draws the scene of the shown formulation (DemoInstance.render). */
export function drawScene(ctx: DemoContext, s: RagdollState) {
  const rd = ctx.renderer;
  rd.ground({ size: 12, gridStep: 0.5 });
  const r = s.rags[shown(ctx.params)];
  if (!r) return;
  const b = r.boxes();
  for (let k = 0; k < b.length; k += 6) rd.box([b[k]!, b[k + 1]!, b[k + 2]!], [b[k + 3]!, b[k + 4]!, b[k + 5]!], BOX);
  const caps = r.limp() ? r.capsules() : r.mocap_capsules(s.t);
  const n = caps.length / 6;
  if (n > 0) {
    const a = new Float32Array(3 * n);
    const e = new Float32Array(3 * n);
    for (let i = 0; i < n; i++) {
      a.set(caps.subarray(6 * i, 6 * i + 3), 3 * i);
      e.set(caps.subarray(6 * i + 3, 6 * i + 6), 3 * i);
    }
    rd.capsules(a, e, new Float32Array(r.radii()), r.limp() ? BODY : MOCAP);
  }
  const balls = r.balls();
  for (let k = 0; k < balls.length; k += 4) rd.spheres(balls.subarray(k, k + 3), balls[k + 3]!, BALL);
  drawLimits(ctx, s, r);
}
