// Drawing: the ground, both cloth meshes, their obstacles, the grabbed vertex and the debug links.
import { CAPSULE_R, coreParams, isPositionBased, SPHERE_R } from './params';
import { world, type Scene } from './scene';

export function render(s: Scene) {
  const { ctx, cloths } = s;
  const P = ctx.params;
  const r = ctx.renderer;
  r.ground({ size: 8, gridStep: 0.25 });
  const size = Number(cloths[0]!.param('size'));
  for (let c = 0; c < 2; c++) {
    const x = world(s, c);
    s.meshes[c]!.update(x);
    r.mesh(s.meshes[c]!);
    const off = s.offsets[c]! * size;
    const p = coreParams(P, c);
    if (p.sphere)
      r.spheres(new Float32Array([p.sphere_x! + off, p.sphere_y!, p.sphere_z!]), SPHERE_R * 0.98, [0.8, 0.8, 0.85, 1]);
    if (p.capsule) {
      r.capsules(
        new Float32Array([p.capsule_ax! + off, p.capsule_ay!, p.capsule_az!]),
        new Float32Array([p.capsule_bx! + off, p.capsule_by!, p.capsule_bz!]),
        CAPSULE_R * 0.98,
        [0.7, 0.75, 0.8, 1],
      );
    }
    const g = cloths[c]!.grabbed();
    if (g >= 0) r.spheres(new Float32Array([x[3 * g]!, x[3 * g + 1]!, x[3 * g + 2]!]), 0.015, [1, 1, 0.2, 1]);
    if (P.debug && isPositionBased(P, c) && cloths[c]!.in_debug()) {
      // each link coloured by its last projection |Δp1| + |Δp2|
      s.debugPairs ??= new Uint32Array(cloths[c]!.link_pairs());
      const pairs = s.debugPairs;
      const dp = cloths[c]!.debug_projections();
      const pr = cloths[c]!.predicted();
      let max = 1e-12;
      for (const d of dp) max = Math.max(max, d);
      const pos = new Float32Array(6 * dp.length);
      const col = new Float32Array(4 * dp.length); // one rgba per segment
      for (let k = 0; k < dp.length; k++) {
        const i = pairs[2 * k]!;
        const j = pairs[2 * k + 1]!;
        pos.set(
          [pr[3 * i]! + off, pr[3 * i + 1]!, pr[3 * i + 2]!, pr[3 * j]! + off, pr[3 * j + 1]!, pr[3 * j + 2]!],
          6 * k,
        );
        const sc = Math.sqrt(dp[k]! / max);
        col.set([sc, 0.2, 1 - sc, 1], 4 * k);
      }
      if (dp.length) r.lines(pos, col);
    }
  }
}
