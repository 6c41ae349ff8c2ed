// Chapter 5: motion capture. BVH parsing, forward kinematics and slerp sampling run in the
// Rust core (MocapClipJs, WASM); local files are parsed in a worker (parse.worker.ts) with
// progress. This file assembles the page: the player (playback.ts), the panel (panel.ts), the
// loads (load.ts, build.ts), export (export.ts), drawing (render.ts) and automation (actions.ts).
import type { DemoContext, DemoInstance, ParamValue } from '../../app/types';
import { loadCore } from '../../app/wasm';
import { mocapActions } from './actions';
import type { Core } from './build';
import { clipExport } from './export';
import { clipLoader } from './load';
import { mocapPanel } from './panel';
import { DT, Player } from './playback';
import { drawClip } from './render';

export async function create(ctx: DemoContext): Promise<DemoInstance> {
  const core: Core = await loadCore();
  const P = ctx.params;

  const player = new Player(P, ctx.renderer.camera);
  const panel = mocapPanel(ctx, player, (f, name) => void loader.loadFile(f, name));
  const loader = clipLoader(ctx, core, player, panel);
  const exportRange = clipExport(ctx, player, panel);

  panel.labels();
  ctx.renderer.camera.yaw = 0.6;
  ctx.renderer.camera.pitch = 0.2;
  await loader.loadLibrary(String(P.clip));
  if (!player.clip) throw new Error(loader.error() || 'the default clip did not load');
  panel.readouts();

  let frames = 0;
  const inst: DemoInstance = {
    dt: () => DT,
    step: (n) => player.advance(n),
    reset() {
      player.t = 0;
      player.resetTrails();
      player.pose();
      panel.readouts();
    },
    paramChanged(key: string, value: ParamValue) {
      if (key === 'clip') {
        void loader.loadLibrary(String(value));
        return;
      }
      if (key === 'unit' || key === 'up') {
        player.applyUnits();
        player.resetTrails();
        player.pose();
        player.fitCamera();
        panel.describe();
      }
      if (key === 'trails') player.resetTrails();
      if (key === 'loop' || key === 'interpolate') player.pose();
    },
    frame() {
      if (++frames % 6 === 0) panel.readouts();
    },
    render: () => drawClip(ctx.renderer, player, P),
    time: () => player.t,
    getState: () => player.state(),
    setState(s) {
      if (typeof s.t !== 'number') throw new Error('setState expects { t: seconds }');
      player.t = s.t;
      player.pose();
      panel.readouts();
    },
    actions: mocapActions(core, player, loader, exportRange),
    dispose() {
      panel.dispose();
      player.dispose();
    },
  };
  return inst;
}
