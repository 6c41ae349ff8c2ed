// Chapter 2: collisions. The physics runs in the Rust core (CollisionLab, WASM); this file
// assembles the page: the lanes' state (lanes.ts), the plots and rebound table against r²·h
// (readouts.ts), the blow-up check (stability.ts), the mouse grab (pointer.ts), the drawing
// (render.ts) and the automation actions (actions.ts).
import type { DemoContext, DemoInstance, DemoState } from '../../app/types';
import { loadCore } from '../../app/wasm';
import { collisionActions } from './actions';
import { Lanes, N } from './lanes';
import { grabBalls } from './pointer';
import { collisionReadouts } from './readouts';
import { drawLanes } from './render';
import { checkLanes } from './stability';

export async function create(ctx: DemoContext): Promise<DemoInstance> {
  const core = await loadCore();
  const P = ctx.params;
  const lanes = new Lanes(core, P);
  const cam = ctx.renderer.camera;
  // from above the ground lanes, so the wall lanes (z = 2, 3) do not hide them
  cam.yaw = -0.35;
  cam.pitch = 0.5;
  cam.fit([0, 0.9, 1.2], 3.8);

  const out = collisionReadouts(ctx, lanes);
  out.clear();
  const stopDrag = grabBalls(ctx, lanes);
  out.record();
  out.table();

  let frames = 0;
  const inst: DemoInstance = {
    dt: () => Number(P.dt),
    step(n) {
      const chunk = Math.max(1, Math.ceil(n / 200));
      for (let done = 0; done < n;) {
        const k = Math.min(chunk, n - done);
        lanes.lab.step(k);
        done += k;
        lanes.applyHold();
        lanes.trackApexes(); // chunks of ≤ n/200 steps: far shorter than an arc
        if (n <= 4000) out.record();
      }
      if (n > 4000) out.record();
      checkLanes(ctx, lanes);
    },
    reset() {
      lanes.rebuild();
      out.clear();
      lanes.apexes = [[], [], []];
      out.record();
      out.table();
    },
    paramChanged(key) {
      const spec = key === 'h0' || key === 'wall_u';
      if (spec) inst.reset();
      else if (key !== 'trails') lanes.lab.set_params(lanes.args());
      out.table();
    },
    frame() {
      if (++frames % 10 === 0) out.table();
    },
    render: () => drawLanes(ctx.renderer, lanes, P),
    time: () => lanes.lab.state()[6 * N + N]!,
    getState(): DemoState {
      const s = lanes.lab.state();
      return {
        position: s.slice(0, 3 * N),
        velocity: s.slice(3 * N, 6 * N),
        energy: s.slice(6 * N, 7 * N),
        t: s[7 * N]!,
        tunnelDiscrete: s[7 * N + 1]!,
        tunnelSwept: s[7 * N + 2]!,
        raw: s,
      };
    },
    setState(st) {
      const raw = st.raw;
      if (raw === undefined || typeof raw === 'number')
        throw new Error('setState expects { raw: Float64Array } as returned by state().raw');
      lanes.lab.set_state(Float64Array.from(raw));
      out.clear();
      out.record();
    },
    actions: collisionActions(ctx, lanes),
    dispose() {
      stopDrag();
      lanes.dispose();
    },
  };
  return inst;
}
