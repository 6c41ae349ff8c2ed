// Drawing the clip: the ground, bones as capsules, joints as spheres, joint frames and trails.
import type { ParamValues } from '../../app/types';
import type { Renderer } from '../../gpu';
import type { Player } from './playback';

const BONE: [number, number, number, number] = [0.85, 0.78, 0.62, 1];
const AXES: [number, number, number, number][] = [
  [1, 0.3, 0.3, 1],
  [0.3, 1, 0.3, 1],
  [0.35, 0.55, 1, 1],
];

/** Draws the pose of `player` (and moves the camera target along when following). */
export function drawClip(r: Renderer, player: Player, P: ParamValues) {
  const num = (k: string) => Number(P[k]);
  const { clip, world } = player;
  r.ground({ size: 12, gridStep: 0.5 });
  if (!clip || world.length === 0) return;
  if (P.follow) {
    // keep the character in view as root motion carries it away (x, z only; orbit and zoom stay the user's)
    const cam = r.camera;
    cam.target = [
      cam.target[0] + 0.1 * (world[0]! - cam.target[0]),
      cam.target[1],
      cam.target[2] + 0.1 * (world[2]! - cam.target[2]),
    ];
  }
  const nj = clip.joint_count();
  const ne = clip.end_site_count();
  const parents = clip.parents();
  const endParents = clip.end_site_parents();
  const a: number[] = [];
  const b: number[] = [];
  const seg = (i: number, j: number) => {
    const d = Math.hypot(
      world[3 * i]! - world[3 * j]!,
      world[3 * i + 1]! - world[3 * j + 1]!,
      world[3 * i + 2]! - world[3 * j + 2]!,
    );
    if (d < 1e-6) return; // zero-length bone (e.g. a root at the hips)
    a.push(world[3 * i]!, world[3 * i + 1]!, world[3 * i + 2]!);
    b.push(world[3 * j]!, world[3 * j + 1]!, world[3 * j + 2]!);
  };
  for (let j = 0; j < nj; j++) if (parents[j]! >= 0) seg(parents[j]!, j);
  for (let e = 0; e < ne; e++) seg(endParents[e]!, nj + e);
  if (a.length) r.capsules(new Float32Array(a), new Float32Array(b), num('radius'), BONE);
  r.spheres(world.subarray(0, 3 * nj), num('radius') * 1.25, [0.95, 0.55, 0.3, 1]);
  if (P.frames) {
    const L = Math.max(0.05, 3 * num('radius'));
    const rot0 = 3 * (nj + ne);
    for (let k = 0; k < 3; k++) {
      const lines = new Float32Array(6 * nj);
      for (let j = 0; j < nj; j++) {
        const [x, y, z, w] = [
          world[rot0 + 4 * j]!,
          world[rot0 + 4 * j + 1]!,
          world[rot0 + 4 * j + 2]!,
          world[rot0 + 4 * j + 3]!,
        ];
        // column k of the rotation matrix of q = (x, y, z, w)
        const col =
          k === 0
            ? [1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)]
            : k === 1
              ? [2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)]
              : [2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)];
        for (let c = 0; c < 3; c++) {
          lines[6 * j + c] = world[3 * j + c]!;
          lines[6 * j + 3 + c] = world[3 * j + c]! + L * col[c]!;
        }
      }
      r.lines(lines, AXES[k]!);
    }
  }
  for (const tr of player.trails) if (tr.length >= 6) r.polyline(new Float32Array(tr), [0.4, 0.8, 1, 0.7]);
}
