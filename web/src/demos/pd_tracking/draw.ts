// Drawing: the ground, the ragdoll's capsules, the camera following it and the mocap ghost.
import type { DemoContext } from '../../app/types';
import type { PdTrackerJs } from '../../pkg/pantin_core.js';
import type { PdState } from './state';

/** The mocap ghost walks this far (m) beside the ragdoll, along +z. */
const GHOST_OFFSET = 1.0;
const BODY: [number, number, number, number] = [0.93, 0.62, 0.3, 1];
const GHOST: [number, number, number, number] = [0.55, 0.75, 0.95, 1];

/** Frames the ragdoll and its ghost. */
export function fitCamera(ctx: DemoContext, tracker: PdTrackerJs) {
  const p = tracker.body_poses();
  ctx.renderer.camera.fit([p[0]!, 0.9, p[2]! + GHOST_OFFSET / 2], 2.2);
}

/** Draws the scene (DemoInstance.render); the camera's target eases towards the ragdoll. */
export function drawScene(ctx: DemoContext, s: PdState) {
  const r = ctx.renderer;
  r.ground({ size: 30, gridStep: 0.5 });
  const tracker = s.tracker;
  if (!tracker) return;
  const poses = tracker.body_poses();
  const radius = tracker.body_radius();
  const half = tracker.body_half_height();
  const nb = tracker.body_count();
  const a = new Float32Array(3 * nb);
  const b = new Float32Array(3 * nb);
  for (let i = 0; i < nb; i++) {
    const [x, y, z, qx, qy, qz, qw] = Array.from(poses.subarray(7 * i, 7 * i + 7));
    // the capsule axis is the body's +Y: column 1 of the rotation matrix
    const ax = 2 * (qx! * qy! - qw! * qz!);
    const ay = 1 - 2 * (qx! * qx! + qz! * qz!);
    const az = 2 * (qy! * qz! + qw! * qx!);
    const h = half[i]!;
    a.set([x! - h * ax, y! - h * ay, z! - h * az], 3 * i);
    b.set([x! + h * ax, y! + h * ay, z! + h * az], 3 * i);
  }
  r.capsules(a, b, radius, BODY);
  const cam = r.camera;
  cam.target = [
    cam.target[0] + 0.05 * (poses[0]! - cam.target[0]),
    cam.target[1],
    cam.target[2] + 0.05 * (poses[2]! + GHOST_OFFSET / 2 - cam.target[2]),
  ];
  if (!ctx.params.ghost) return;
  const w = tracker.ghost();
  const parents = tracker.parents();
  const ends = tracker.end_site_parents();
  const nj = parents.length;
  const ga: number[] = [];
  const gb: number[] = [];
  const seg = (i: number, j: number) => {
    const d = Math.hypot(w[3 * i]! - w[3 * j]!, w[3 * i + 1]! - w[3 * j + 1]!, w[3 * i + 2]! - w[3 * j + 2]!);
    if (d < 1e-6) return;
    ga.push(w[3 * i]!, w[3 * i + 1]!, w[3 * i + 2]! + GHOST_OFFSET);
    gb.push(w[3 * j]!, w[3 * j + 1]!, w[3 * j + 2]! + GHOST_OFFSET);
  };
  for (let j = 0; j < nj; j++) if (parents[j]! >= 0) seg(parents[j]!, j);
  for (let e = 0; e < ends.length; e++) seg(ends[e]!, nj + e);
  if (ga.length) r.capsules(new Float32Array(ga), new Float32Array(gb), 0.03, GHOST);
}
