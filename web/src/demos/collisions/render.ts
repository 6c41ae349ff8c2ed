// Drawing the lanes: the balls, the r²·h target marks, the thin wall, the launchers and the trails.
import type { ParamValues } from '../../app/types';
import type { Renderer } from '../../gpu';
import { N, RADIUS, RGBA, WALL_X, type Lanes } from './lanes';

export function drawLanes(r: Renderer, lanes: Lanes, P: ParamValues) {
  const num = (k: string) => Number(P[k]);
  r.ground({ size: 12, gridStep: 0.5 });
  const s = lanes.lab.readout().positions;
  const centers = new Float32Array(3 * N);
  for (let i = 0; i < 3 * N; i++) centers[i] = s[i]!;
  // draw spheres resting on the ground at their centre height + radius for the ground lanes
  for (let i = 0; i < 3; i++) centers[3 * i + 1] = s[3 * i + 1]! + RADIUS;
  r.spheres(centers, RADIUS, new Float32Array(RGBA.flat()));
  // the r²h target marks
  const want = num('r') ** 2 * num('h0');
  const marks: number[] = [];
  for (let i = 0; i < 3; i++) marks.push(s[3 * i]! - 0.25, want + RADIUS, 0, s[3 * i]! + 0.25, want + RADIUS, 0);
  r.lines(new Float32Array(marks), [1, 1, 1, 0.8]);
  // the thin wall and the far wall
  r.box([WALL_X + num('wall_w') / 2, 1, 2.5], [num('wall_w') / 2, 0.6, 0.9], [0.75, 0.75, 0.8, 1]);
  // the launchers that send the wall particles back (x = −4 and x = wall + w + 3)
  r.box([-4.05, 1, 2.5], [0.05, 0.6, 0.9], [0.45, 0.47, 0.52, 1]);
  r.box([WALL_X + num('wall_w') + 3.05, 1, 2.5], [0.05, 0.6, 0.9], [0.45, 0.47, 0.52, 1]);
  if (P.trails)
    for (let i = 0; i < N; i++)
      if (lanes.trails[i]!.length >= 6)
        r.polyline(new Float32Array(lanes.trails[i]!), [...RGBA[i]!.slice(0, 3), 0.6] as [
          number,
          number,
          number,
          number,
        ]);
}
