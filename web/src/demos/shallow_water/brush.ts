// The brush: Ctrl + drag adds water or raises/lowers the ground where the picking ray meets the surface.
import { pointerDrag } from '../../app/pointer';
import { unlessLost } from '../../gpu';
import { SIDE } from './presets';
import type { Scene } from './scene';

/** Reads the surface back for picking; false when the device was lost meanwhile. */
async function refreshSurface(w: Scene): Promise<boolean> {
  const f = await unlessLost(w.device, w.sim.read());
  if (f) w.surface = { g: f.g, eta: f.eta };
  return f !== null;
}

/** Grid-frame point (m) under the cursor, or null when the ray misses the basin. */
function pick(w: Scene, e: PointerEvent): [number, number] | null {
  const { origin, dir } = w.ctx.renderer.pickRay(e.clientX, e.clientY);
  const { nx, ny, dx } = w.sim;
  const surface = w.surface;
  const x0 = -(nx - 1) * dx * 0.5;
  const z0 = -(ny - 1) * dx * 0.5;
  const heightAt = (x: number, z: number): number | null => {
    const i = Math.round((x - x0) / dx);
    const j = Math.round((z - z0) / dx);
    if (i < 0 || j < 0 || i >= nx || j >= ny) return null;
    const k = j * nx + i;
    return surface ? surface.g[k]! + surface.eta[k]! : 0;
  };
  const stepLen = dx * 0.5;
  const far = 4 * SIDE + 50;
  for (let t = 0; t < far; t += stepLen) {
    const x = origin[0] + t * dir[0];
    const y = origin[1] + t * dir[1];
    const z = origin[2] + t * dir[2];
    const h = heightAt(x, z);
    if (h !== null && y <= h) return [x - x0 + 0.5 * dx, z - z0 + 0.5 * dx];
  }
  return null;
}

function dab(w: Scene, e: PointerEvent) {
  const p = pick(w, e);
  if (!p) return; // outside the grid: ignored
  const P = w.ctx.params;
  const tool = P.brush;
  const amount = Number(P.brush_amount) * (tool === 'lower' ? -1 : 1);
  w.sim.brush(tool === 'water' ? 0 : 1, p[0], p[1], Number(P.brush_radius), amount);
  void refreshSurface(w);
}

/** Attaches the brush to the canvas; returns the function that detaches it. */
export function attachBrush(w: Scene): () => void {
  let brushing = false;
  return pointerDrag(w.ctx.canvas, w.ctx.renderer.camera, {
    start(e) {
      if (!e.ctrlKey) return false;
      brushing = true;
      void refreshSurface(w).then((ok) => ok && brushing && dab(w, e));
      return true;
    },
    move: (e) => dab(w, e),
    end() {
      brushing = false;
    },
    capture: false,
  });
}
