// Drawing: one spring (mass on a zig-zag from a wall) or pendulum per shown method, and the truth.
import { labState, M } from './state';
import { KEYS, RGBA, systemId, type Scene } from './system';

export function render(s: Scene, truth: () => number[]) {
  const { ctx } = s;
  const P = ctx.params;
  const r = ctx.renderer;
  r.ground({ size: 12, gridStep: 0.5 });
  const st = labState(s.lab);
  const tr_ = truth();
  const pend = systemId(P) === 1;
  for (let i = 0; i < M; i++) {
    if (!P[KEYS[i]!]) continue;
    const z = (i - 2) * 0.7;
    const x = st.x(i);
    if (pend) {
      const L = 1.5;
      const piv: [number, number, number] = [(i - 2) * 3.4, 2.6, 0];
      const b = [piv[0] + L * Math.sin(x), piv[1] - L * Math.cos(x), 0];
      r.lines(new Float32Array([...piv, ...b]), [0.25, 0.25, 0.3, 1]);
      r.spheres(new Float32Array(piv), 0.04, [0.3, 0.3, 0.35, 1]);
      r.spheres(new Float32Array(b), 0.16, RGBA[i]!);
      const ta = tr_[0] ?? NaN;
      if (Number.isFinite(ta))
        r.spheres(new Float32Array([piv[0] + L * Math.sin(ta), piv[1] - L * Math.cos(ta), 0.2]), 0.07, [1, 1, 1, 1]);
    } else {
      const wallX = -2.5;
      const xs = Math.max(-6, Math.min(6, x)); // clamp the drawing, not the physics
      const mx = xs * 1.0;
      // a zig-zag spring from the wall to the mass
      const pts: number[] = [];
      const N = 14;
      for (let j = 0; j <= N; j++) {
        const u = j / N;
        const px = wallX + u * (mx - wallX - 0.15);
        const py = 0.35 + (j > 0 && j < N ? (j % 2 ? 0.1 : -0.1) : 0);
        pts.push(px, py, z);
      }
      r.polyline(new Float32Array(pts), [0.75, 0.75, 0.8, 1]);
      r.spheres(new Float32Array([mx, 0.35, z]), 0.15, RGBA[i]!);
      const ta = tr_[0] ?? NaN;
      if (Number.isFinite(ta))
        r.spheres(new Float32Array([Math.max(-6, Math.min(6, ta)), 0.62, z]), 0.06, [1, 1, 1, 1]);
    }
  }
  if (!pend) r.box([-2.6, 0.4, 0], [0.05, 0.4, 1.8], [0.45, 0.47, 0.52, 1]);
}
