// The five lanes: their names, colours and sizes, and the page's state beside the core's CollisionLab.
import type { ParamValues } from '../../app/types';
import type { loadCore } from '../../app/wasm';
import type { CollisionLabJs } from '../../pkg/pantin_core.js';

export type Core = Awaited<ReturnType<typeof loadCore>>;

/** Lanes 0–2 fall on the ground (penalty, projection, time of impact); 3–4 fly at the wall. */
export const N = 5;
export const LANES = ['penalty', 'projection', 'time of impact', 'wall: discrete', 'wall: swept'];
export const LANES_FR = ['pénalité', 'projection', 'temps d’impact', 'mur : discret', 'mur : continu'];
export const COLORS = ['#ff6b6b', '#5fb3ff', '#5ad17a', '#f5a142', '#c38bff'];
export const RGBA = COLORS.map(
  (c) =>
    [parseInt(c.slice(1, 3), 16) / 255, parseInt(c.slice(3, 5), 16) / 255, parseInt(c.slice(5, 7), 16) / 255, 1] as [
      number,
      number,
      number,
      number,
    ],
);
export const RADIUS = 0.08;
export const WALL_X = 1.0;

/** The core's lab and what the page keeps beside it; the parameters are read live from `P`. */
export class Lanes {
  lab: CollisionLabJs;
  /** Recent positions of each lane (x, y, z, …), drawn when the trails are on. */
  trails: number[][] = [];
  /** Apex heights of completed arcs per ground lane (the core reports the last one; the
   * first value is the drop height): the measured ratio h_{n+1}/h_n should be r². */
  apexes: number[][] = [[], [], []];
  /** The ground-lane particle held by the mouse (or the `grab` action), where it is held. */
  held: { lane: number; p: [number, number, number] } | null = null;

  constructor(
    private readonly core: Core,
    private readonly P: ParamValues,
  ) {
    this.lab = new core.CollisionLabJs(this.args());
  }

  /** The parameters, in the order of the core's CollisionParams::NAMES. */
  args(): Float64Array {
    const num = (k: string) => Number(this.P[k]);
    return Float64Array.of(
      num('g'),
      num('dt'),
      num('r'),
      num('k_pen'),
      num('c_pen'),
      num('friction'),
      num('h0'),
      num('mass'),
      RADIUS,
      WALL_X,
      num('wall_w'),
      num('wall_u'),
    );
  }

  /** A new lab from the parameters (the old one freed). */
  rebuild() {
    this.lab.free();
    this.lab = new this.core.CollisionLabJs(this.args());
  }

  trackApexes() {
    for (let i = 0; i < 3; i++) {
      const h = this.lab.last_rebound(i);
      const a = this.apexes[i]!;
      // arcs under 1 mm are a particle coming to rest, not a bounce worth measuring
      if (Number.isFinite(h) && h > 1e-3 && (a.length === 0 || a[a.length - 1] !== h)) a.push(h);
    }
  }

  // A held ground-lane particle stays where the mouse puts it, then falls from where it is
  // released: the next rebounds follow h_{n+1} = r² h_n from the new height.
  applyHold() {
    const held = this.held;
    if (held) this.lab.hold(held.lane, held.p[0], held.p[1], held.p[2]);
  }
  grab(lane: number, p: [number, number, number]) {
    this.held = { lane, p };
    this.applyHold();
  }
  release() {
    if (!this.held) return;
    this.applyHold();
    this.apexes[this.held.lane] = []; // hold() restarted this lane's arc only
    this.held = null;
  }

  dispose() {
    this.lab.free();
  }
}
