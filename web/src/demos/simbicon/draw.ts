// Drawing, seen from the side: the terrain's profile, the biped's capsules (leg A in front, leg
// B behind, the stance leg darker), the target pose as ghost limbs, the centre of mass with the
// balance feedback's d and v as arrows, and the push on the trunk.
import type { DemoContext } from '../../app/types';
import type { SimbiconLab3dJs, SimbiconLabJs } from '../../pkg/pantin_core.js';
import type { View } from './view';

type RGBA = [number, number, number, number];
const TRUNK: RGBA = [0.93, 0.62, 0.3, 1];
const LEG: RGBA[] = [
  [0.98, 0.75, 0.45, 1],
  [0.55, 0.75, 0.95, 1],
];
const STANCE_DIM = 0.75;
const GHOST: RGBA = [1, 1, 1, 0.9];
const D_ARROW: RGBA = [0.96, 0.84, 0.36, 1];
const V_ARROW: RGBA = [0.37, 0.7, 1, 1];
const PUSH_ARROW: RGBA = [1, 0.35, 0.35, 1];
const TERRAIN: RGBA = [0.6, 0.62, 0.68, 1];
/** Leg A is drawn this far in front of the sagittal plane, leg B as far behind (m). */
const LEG_Z = 0.09;
/** The ghost is drawn in front of everything. */
const GHOST_Z = 0.2;
/** v is drawn as the distance covered in this long (s). */
const V_SCALE = 0.4;
/** A push is drawn this long per newton (m/N). */
const PUSH_SCALE = 0.0008;

/** Capsule k (0: trunk, 1–3: leg A's thigh, shank, foot, 4–6: leg B's) as its leg (−1: trunk). */
const legOf = (k: number) => (k === 0 ? -1 : k <= 3 ? 0 : 1);

/** Line segments of an arrow from (x0, y0) to (x1, y1) at depth z, with a head. */
function arrow(out: number[], x0: number, y0: number, x1: number, y1: number, z: number) {
  out.push(x0, y0, z, x1, y1, z);
  const len = Math.hypot(x1 - x0, y1 - y0);
  if (len < 1e-6) return;
  const [ux, uy] = [(x1 - x0) / len, (y1 - y0) / len];
  const h = Math.min(0.06, 0.4 * len);
  for (const s of [1, -1]) out.push(x1, y1, z, x1 - h * (ux - s * 0.5 * uy), y1 - h * (uy + s * 0.5 * ux), z);
}

/** The profile's height at x (the last point at or before x; the profile is piecewise linear). */
function heightAt(prof: Float64Array, x: number): number {
  for (let i = prof.length - 4; i >= 0; i -= 2) {
    const [xa, ya, xb, yb] = [prof[i]!, prof[i + 1]!, prof[i + 2]!, prof[i + 3]!];
    if (x >= xa) return xb > xa ? ya + ((Math.min(x, xb) - xa) / (xb - xa)) * (yb - ya) : yb;
  }
  return prof[1] ?? 0;
}

export function drawScene(ctx: DemoContext, lab: SimbiconLabJs | null, r: View | null) {
  const rd = ctx.renderer;
  const cam = rd.camera;
  const x = r ? r.com[0]! : 0;
  // the side view follows the walker (an eased camera lags far behind when frames are slow)
  cam.target = [x, cam.target[1], cam.target[2]];
  const P = ctx.params;
  const flat = Number(P.slope) === 0 && Number(P.step_height) === 0;
  if (flat) rd.ground({ size: 200, gridStep: 0.5 });
  if (!lab || !r) return;
  // the terrain's profile, across the walkway, with cross lines every 0.25 m
  const prof = lab.terrain(x - 6, x + 6);
  const tl: number[] = [];
  for (let i = 0; i + 3 < prof.length; i += 2)
    for (const z of [-0.4, 0.4]) tl.push(prof[i]!, prof[i + 1]!, z, prof[i + 2]!, prof[i + 3]!, z);
  if (!flat) {
    for (let i = 0; i + 3 < prof.length; i += 2) {
      const [xa, ya, xb, yb] = [prof[i]!, prof[i + 1]!, prof[i + 2]!, prof[i + 3]!];
      if (xb - xa < 1e-6) continue;
      for (let u = Math.ceil(xa / 0.25) * 0.25; u < xb; u += 0.25) {
        const y = ya + ((u - xa) / (xb - xa)) * (yb - ya);
        tl.push(u, y, -0.4, u, y, 0.4);
      }
    }
  }
  rd.lines(new Float32Array(tl), TERRAIN);

  const caps = lab.capsules();
  const n = caps.length / 7;
  const a = new Float32Array(3 * n);
  const b = new Float32Array(3 * n);
  const rad = new Float32Array(n);
  const col = new Float32Array(4 * n);
  for (let k = 0; k < n; k++) {
    const l = legOf(k);
    const z = l < 0 ? 0 : l === 0 ? LEG_Z : -LEG_Z;
    a.set([caps[7 * k]!, caps[7 * k + 1]!, z], 3 * k);
    b.set([caps[7 * k + 3]!, caps[7 * k + 4]!, z], 3 * k);
    rad[k] = caps[7 * k + 6]!;
    const c = l < 0 ? TRUNK : LEG[l]!;
    const dim = l === r.stance ? STANCE_DIM : 1;
    col.set([c[0] * dim, c[1] * dim, c[2] * dim, c[3]], 4 * k);
  }
  rd.capsules(a, b, rad, col);

  // the ghost: the targets, from the hip
  if (r.fallTime < 0 && !r.stopped) {
    const g = lab.ghost();
    const gl: number[] = [];
    for (let k = 0; k < g.length / 7; k++)
      gl.push(g[7 * k]!, g[7 * k + 1]!, GHOST_Z, g[7 * k + 3]!, g[7 * k + 4]!, GHOST_Z);
    rd.lines(new Float32Array(gl), GHOST);
  }

  // centre of mass, d (stance ankle → COM, on the ground) and v (from the COM)
  const [cx, cy, vx] = [r.com[0]!, r.com[1]!, r.com[3]!];
  rd.spheres(new Float32Array([cx, cy, 0.25]), 0.035, [1, 1, 1, 1]);
  const ar: number[] = [];
  const ankleX = cx - r.d[0]!;
  const gy = heightAt(prof, ankleX) + 0.02;
  arrow(ar, ankleX, gy, cx, gy, 0.25);
  ar.push(cx, gy, 0.25, cx, cy, 0.25); // the COM's vertical, down to the d arrow
  rd.lines(new Float32Array(ar), D_ARROW);
  const vr: number[] = [];
  arrow(vr, cx, cy, cx + V_SCALE * vx, cy, 0.25);
  rd.lines(new Float32Array(vr), V_ARROW);
  if (r.push !== 0) {
    const [tx, ty] = lab.trunk_centre();
    const pr: number[] = [];
    const len = PUSH_SCALE * r.push;
    arrow(pr, tx! - len, ty!, tx!, ty!, 0.25);
    rd.lines(new Float32Array(pr), PUSH_ARROW);
  }
}

/** The 3D scene: the ground, the ragdoll's capsules (the stance leg darker), the sole corners
 * in contact, the centre of mass with d and v in the ground plane, the push on the chest. */
export function drawScene3d(ctx: DemoContext, lab: SimbiconLab3dJs, r: View) {
  const rd = ctx.renderer;
  const cam = rd.camera;
  const [cx, cy, cz, vx, , vz] = r.com as [number, number, number, number, number, number];
  cam.target = [cx, cam.target[1], cz];
  rd.ground({ size: 200, gridStep: 0.5 });
  const caps = lab.capsules();
  const n = caps.length / 7;
  const a = new Float32Array(3 * n);
  const b = new Float32Array(3 * n);
  const rad = new Float32Array(n);
  const col = new Float32Array(4 * n);
  // bodies after the pelvis, chest and neck: the arms (2 each), then the legs (3 each: right, left)
  const legOf = (k: number) => (k >= n - 6 ? (k >= n - 3 ? 1 : 0) : -1);
  for (let k = 0; k < n; k++) {
    a.set([caps[7 * k]!, caps[7 * k + 1]!, caps[7 * k + 2]!], 3 * k);
    b.set([caps[7 * k + 3]!, caps[7 * k + 4]!, caps[7 * k + 5]!], 3 * k);
    rad[k] = caps[7 * k + 6]!;
    const l = legOf(k);
    const c = l < 0 ? TRUNK : LEG[l]!;
    const dim = l === r.stance ? STANCE_DIM : 1;
    col.set([c[0] * dim, c[1] * dim, c[2] * dim, c[3]], 4 * k);
  }
  rd.capsules(a, b, rad, col);
  const soles = lab.soles();
  rd.spheres(new Float32Array(soles), 0.012, [0.9, 0.9, 0.9, 1]);
  rd.spheres(new Float32Array([cx, cy, cz]), 0.035, [1, 1, 1, 1]);
  // v: the centre of mass's horizontal velocity, drawn on the ground under it
  const vr: number[] = [];
  const y = 0.01;
  vr.push(cx, y, cz, cx + V_SCALE * vx, y, cz + V_SCALE * vz);
  vr.push(cx, y, cz, cx, cy, cz);
  rd.lines(new Float32Array(vr), V_ARROW);
  if (r.push !== 0 || r.pushLat !== 0) {
    const [px, py, pz] = lab.chest();
    // forward is +x at heading 0; right is +z (the 3D walker's frame)
    const fx = PUSH_SCALE * r.push;
    const fz = PUSH_SCALE * r.pushLat;
    rd.lines(new Float32Array([px! - fx, py!, pz! - fz, px!, py!, pz!]), PUSH_ARROW);
  }
}
