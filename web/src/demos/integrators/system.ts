// The integrators, the system they run (spring or pendulum), the core lab and its analytic truth.
import type { DemoContext, ParamValues } from '../../app/types';
import type { loadCore } from '../../app/wasm';

export type Core = Awaited<ReturnType<typeof loadCore>>;
export type Lab = InstanceType<Core['IntegratorLabJs']>;

export const KEYS = ['euler', 'symplectic', 'verlet', 'rk2', 'rk4'] as const;
export const NAMES = ['explicit Euler', 'symplectic Euler', 'Verlet', 'RK2', 'RK4'];
export const SHORT = ['expl. Euler', 'sympl. Euler', 'Verlet', 'RK2', 'RK4'];
export const NAMES_FR = ['Euler explicite', 'Euler symplectique', 'Verlet', 'RK2', 'RK4'];
export const COLORS = ['#ff6b6b', '#5fb3ff', '#5ad17a', '#f5c542', '#c38bff'];
export const RGBA: [number, number, number, number][] = COLORS.map((c) => [
  parseInt(c.slice(1, 3), 16) / 255,
  parseInt(c.slice(3, 5), 16) / 255,
  parseInt(c.slice(5, 7), 16) / 255,
  1,
]);

/** The page's live objects: the context, the core and its current lab (rebuilt on reset). */
export interface Scene {
  ctx: DemoContext;
  core: Core;
  lab: Lab;
}

const num = (P: ParamValues, k: string) => Number(P[k]);
/** The core's system code: 0 spring, 1 pendulum. */
export const systemId = (P: ParamValues) => (P.system === 'pendulum' ? 1 : 0);
/** The system's natural angular frequency ω (rad/s). */
export const omega = (P: ParamValues) =>
  systemId(P) === 1 ? Math.sqrt(num(P, 'g') / num(P, 'l')) : Math.sqrt(num(P, 'k') / num(P, 'm'));

/** A new lab from the page's parameters. */
export function buildLab(core: Core, P: ParamValues): Lab {
  const n = (k: string) => num(P, k);
  return new core.IntegratorLabJs(systemId(P), n('k'), n('m'), n('c'), n('g'), n('l'), n('x0'), n('v0'), n('dt'));
}

export function placeCamera(ctx: DemoContext) {
  const cam = ctx.renderer.camera;
  if (systemId(ctx.params) === 1) {
    // pendulums side by side along x, swinging in the x–y plane: look along −z
    cam.yaw = 0;
    cam.pitch = 0.12;
    cam.fit([0, 1.4, 0], 6.5);
  } else {
    cam.yaw = 0.25;
    cam.pitch = 0.3;
    cam.fit([0, 0.9, 0], 2.6);
  }
}

/**
 * The analytic (or reference) state at the lab's time: asked for by record(), render() and
 * the readouts in the same frame, computed once per (lab, t). The RK4 reference restarts from
 * t = 0 on every call, so this matters.
 */
export function truthOf(s: Scene): () => number[] {
  let truthAt: { lab: Lab; t: number; dt: number; xv: number[] } | null = null;
  return () => {
    const lab = s.lab;
    const dt = num(s.ctx.params, 'dt');
    const t = lab.t();
    if (truthAt && truthAt.lab === lab && truthAt.t === t && truthAt.dt === dt) return truthAt.xv;
    const a = lab.analytic();
    const xv = a.length ? Array.from(a) : Array.from(lab.reference(dt / 64));
    truthAt = { lab, t, dt, xv };
    return xv;
  };
}
