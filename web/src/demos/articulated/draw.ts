// Drawing: the ground, the chosen run's capsules solid in its colour, the other runs as thin
// capsules and translucent lines in theirs (a run that agrees with the solid one hides inside it).
import type { DemoContext } from '../../app/types';
import { methodInfo, type ArtState } from './state';

const GHOST_RADIUS = 0.35;
const GHOST_ALPHA = 0.75;

/** Splits 7-per-body capsules (a xyz, b xyz, r) into ends and radii; null if not finite. */
function split(c: Float64Array) {
  const n = c.length / 7;
  const a = new Float32Array(3 * n);
  const b = new Float32Array(3 * n);
  const r = new Float32Array(n);
  for (let i = 0; i < n; i++) {
    for (let k = 0; k < 3; k++) {
      a[3 * i + k] = c[7 * i + k]!;
      b[3 * i + k] = c[7 * i + 3 + k]!;
    }
    r[i] = c[7 * i + 6]!;
  }
  for (const x of c) if (!Number.isFinite(x)) return null;
  return { n, a, b, r };
}

/** Frames run 0's mechanism and its swing about the root (mirrored in x). */
export function fitCamera(ctx: DemoContext, s: ArtState) {
  const lab = s.lab;
  if (!lab || !s.methods.length) return;
  const c = lab.capsules(0);
  if (c.length < 7) return;
  const px = c[0]!;
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < c.length; i += 7)
    for (const o of [0, 3])
      for (const mirror of [false, true]) {
        const p = [mirror ? 2 * px - c[i + o]! : c[i + o]!, c[i + o + 1]!, c[i + o + 2]!];
        for (let k = 0; k < 3; k++) {
          lo[k] = Math.min(lo[k]!, p[k]!);
          hi[k] = Math.max(hi[k]!, p[k]!);
        }
      }
  const centre: [number, number, number] = [0, 1, 2].map((k) => (lo[k]! + hi[k]!) / 2) as [number, number, number];
  const r = 0.5 * Math.hypot(hi[0]! - lo[0]!, hi[1]! - lo[1]!, hi[2]! - lo[2]!);
  ctx.renderer.camera.fit(centre, Math.max(0.5, 0.75 * r));
}

export function drawScene(ctx: DemoContext, s: ArtState) {
  const rd = ctx.renderer;
  const P = ctx.params;
  rd.ground({ size: 10, gridStep: 0.25, y: P.ground ? Number(P.ground_height) : 0 });
  const lab = s.lab;
  if (!lab) return;
  const k0 = Math.min(s.highlight, s.methods.length - 1);
  s.methods.forEach((name, k) => {
    if (k === k0) return;
    const c = split(lab.capsules(k));
    if (!c) return;
    const m = methodInfo(name);
    const thin = c.r.map((x) => GHOST_RADIUS * x);
    rd.capsules(c.a, c.b, thin, m.rgba);
    const seg = new Float32Array(6 * c.n);
    for (let i = 0; i < c.n; i++) {
      seg.set(c.a.subarray(3 * i, 3 * i + 3), 6 * i);
      seg.set(c.b.subarray(3 * i, 3 * i + 3), 6 * i + 3);
    }
    rd.lines(seg, [m.rgba[0], m.rgba[1], m.rgba[2], GHOST_ALPHA]);
  });
  if (k0 >= 0) {
    const c = split(lab.capsules(k0));
    if (c) rd.capsules(c.a, c.b, c.r, methodInfo(s.methods[k0]!).rgba);
  }
}
