// Cloth constants and the mapping from the page's parameters onto the core's, per cloth.
import type { ParamValues } from '../../app/types';
import { SOLVER_CODES } from './meta';

/** Horizontal distance (m) between the two cloths' centres, in units of the cloth size. */
export const GAP = 1.4;
/** Largest work of one step of one cloth (constraint projections); more is cut with a notice. */
export const MAX_WORK = 2e7;
/** Self-collision is on by default up to this many particles (64²). */
export const SELF_MAX = 64 * 64;
export const COLORS = ['#ff9f43', '#5fb3ff'];
export const MESH_COLORS: [number, number, number, number][] = [
  [0.95, 0.62, 0.26, 1],
  [0.37, 0.7, 1.0, 1],
];
export const SPHERE_R = 0.25;
export const CAPSULE_R = 0.1;
export const PIN_CODES: Record<string, number> = { none: 0, corners: 1, top_edge: 2 };

/** The solver key of cloth c (0: left, 1: right). */
export const solverOf = (P: ParamValues, c: number) => String(P[c === 0 ? 'solver_a' : 'solver_b']);
/** The core's solver code of cloth c. */
export const codeOf = (P: ParamValues, c: number) => SOLVER_CODES[solverOf(P, c)] ?? 6;
/** Whether cloth c runs PBD or XPBD (the solvers with a debug iteration). */
export const isPositionBased = (P: ParamValues, c: number) => codeOf(P, c) >= 5;

/** Values the core gets, by core parameter name (the demo's keys map onto them). */
export function coreParams(P: ParamValues, c: number): Record<string, number> {
  const num = (k: string) => Number(P[k]);
  const obs = String(P.obstacles);
  const [ox, oy, oz] = [num('obstacle_x'), num('obstacle_y'), num('obstacle_z')];
  const n = Math.round(num('nx')) * Math.round(num('ny'));
  return {
    solver: codeOf(P, c),
    dt: num('dt'),
    mass: num('mass'),
    bending: num('bending'),
    wind_x: num('wind'),
    air: num('air'),
    g: num('g'),
    k: num('k'),
    nu: num('nu'),
    iterations: Math.round(num('iterations')),
    stiffness: num('stiffness'),
    stiffness_correction: P.correction ? 1 : 0,
    compliance: num('compliance'),
    substeps: Math.round(num('substeps')),
    damping: num('damping'),
    response: P.response === 'penalty' ? 0 : 1,
    restitution: num('restitution'),
    friction: num('friction'),
    k_pen: num('k_pen'),
    sphere: obs === 'sphere' || obs === 'both' ? 1 : 0,
    sphere_x: ox,
    sphere_y: oy,
    sphere_z: oz,
    sphere_r: SPHERE_R,
    capsule: obs === 'capsule' || obs === 'both' ? 1 : 0,
    capsule_ax: ox - 0.4,
    capsule_ay: oy - 0.15,
    capsule_az: oz + 0.3,
    capsule_bx: ox + 0.4,
    capsule_by: oy - 0.15,
    capsule_bz: oz + 0.3,
    capsule_r: CAPSULE_R,
    self_collision: P.self_collision && n <= SELF_MAX ? 1 : 0,
  };
}
