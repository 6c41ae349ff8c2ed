// The automation actions of the chapter (pantin.call(name, ...args)).
import type { DemoContext, DemoInstance } from '../../app/types';
import type { Scene } from './scene';
import { clipText, DT, FORMULATIONS, num, shown, type Core, type RagdollState } from './state';

type Actions = NonNullable<DemoInstance['actions']>;

export function ragdollActions(ctx: DemoContext, core: Core, s: RagdollState, scene: Scene): Actions {
  const P = ctx.params;
  const canvas = ctx.canvas;
  return {
    /** Goes limp at mocap time t (default: now). */
    goLimp: (at: unknown) => {
      scene.goLimp(at === undefined ? s.t : Number(at));
      return true;
    },
    /** Drops the ragdoll from h m (default: the drop height slider). */
    drop: (h: unknown) => {
      scene.drop(h === undefined ? num(P, 'drop_height') : Number(h));
      return true;
    },
    /** Back to the mocap, automatic hand-over off. */
    play: () => {
      scene.play();
      return true;
    },
    /** FNV-1a hash of a formulation's world ('impulse' | 'multibody', default: the shown one). */
    hash: (f: unknown) =>
      s.rags[f === undefined ? shown(P) : FORMULATIONS.indexOf(String(f) as 'impulse')]?.hash() ?? '',
    /** The scene of `pantin ragdoll run --limp-at T --steps N --formulation F` with the page's parameters; returns its hash. */
    runScene: (limpAt: unknown, steps: unknown, f: unknown) => {
      const i = FORMULATIONS.indexOf(String(f ?? P.formulation) as 'impulse');
      const r = s.rags[i < 0 ? 0 : i]!;
      r.run_scene(Number(limpAt));
      const why = r.step(Number(steps));
      return { hash: r.hash(), exploded: why || null, drift: r.drift().max };
    },
    /** Body states of the mocap at t: 13 per body (position, quaternion, linear, angular velocity). */
    mocapBodies: (at: unknown) => new Float64Array(s.rags[shown(P)]!.mocap_bodies(Number(at ?? s.t))),
    /** Client (CSS px) coordinates of body b's centre in the current view. */
    screenOf: (b: unknown) => {
      const r = s.rags[shown(P)]!;
      const st = r.limp() ? r.bodies() : r.mocap_bodies(s.t);
      const i = 13 * Number(b);
      const p = [st[i]!, st[i + 1]!, st[i + 2]!, 1];
      const m = ctx.renderer.camera.viewProj(canvas.width / Math.max(1, canvas.height));
      const clip = [0, 1, 2, 3].map(
        (row) => m[row]! * p[0]! + m[4 + row]! * p[1]! + m[8 + row]! * p[2]! + m[12 + row]! * p[3]!,
      );
      const rect = canvas.getBoundingClientRect();
      return {
        x: rect.left + ((clip[0]! / clip[3]! + 1) / 2) * rect.width,
        y: rect.top + ((1 - clip[1]! / clip[3]!) / 2) * rect.height,
      };
    },
    /** What the last click's ray hit: kind 1 a ragdoll body, 2 the scenery, 0 nothing. */
    lastPick: () => s.lastPick,
    /** Bodies: names, segments, masses, radii, mass table. */
    info: () => {
      const r = s.rags[0]!;
      return {
        clip: s.clipName,
        names: r.names(),
        segments: r.segments(),
        masses: Array.from(r.masses()),
        radii: Array.from(r.radii()),
        massTable: r.mass_table(),
        totalMass: r.total_mass(),
        warnings: r.warnings(),
        joints: r.joint_count(),
        selected: s.selected,
      };
    },
    /** Step time in the page, rendering off: the grid scene of `pantin ragdoll bench`. */
    bench: async (opts: unknown) => {
      const o = (opts ?? {}) as {
        count?: number;
        seconds?: number;
        formulation?: string;
        iterations?: number;
        dt?: number;
        clip?: string;
      };
      const count = Math.round(o.count ?? 1);
      const seconds = o.seconds ?? 2;
      const formulation = o.formulation === 'multibody' ? 'multibody' : 'impulse';
      const iterations = Math.round(o.iterations ?? 8);
      const dt = o.dt ?? DT;
      const text = await clipText(o.clip ?? 'walk');
      const b = new core.RagdollBenchJs(text, count, formulation === 'multibody' ? 1 : 0, iterations, dt);
      try {
        const steps = Math.max(1, Math.round(seconds / dt));
        const t0 = performance.now();
        b.step(steps);
        const ms = (performance.now() - t0) / steps;
        return { ms_per_step: ms, count, bodies: b.bodies(), formulation, iterations, steps, hash: b.hash() };
      } finally {
        b.free();
      }
    },
  };
}
