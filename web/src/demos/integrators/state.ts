// Typed reads of the lab: the core's named readout (IntegratorReadout); the flat state only as pantin.state().raw.
import type { IntegratorLabJs } from '../../pkg/pantin_core.js';

/** Number of integrators (methods) the lab runs side by side. */
export const M = 5;

export interface LabState {
  /** The core's flat state [x0..x4, v0..v4, E0..E4, t, E_initial] (pantin.state().raw). */
  readonly raw: Float64Array;
  /** Time (s). */
  t(): number;
  /** Energy at t = 0 (J), the reference of every E/E0. */
  e0(): number;
  /** Position of method m (θ for the pendulum). */
  x(m: number): number;
  /** Velocity of method m. */
  v(m: number): number;
  /** Energy of method m (J). */
  energy(m: number): number;
  /** Positions of all methods (a copy). */
  xs(): Float64Array;
  /** Velocities of all methods (a copy). */
  vs(): Float64Array;
  /** Energies of all methods (a copy). */
  energies(): Float64Array;
}

export function labState(lab: IntegratorLabJs): LabState {
  const r = lab.readout();
  return {
    get raw() {
      return lab.state();
    },
    t: () => r.t,
    e0: () => r.e0,
    x: (m) => r.x[m]!,
    v: (m) => r.v[m]!,
    energy: (m) => r.energy[m]!,
    xs: () => r.x.slice(),
    vs: () => r.v.slice(),
    energies: () => r.energy.slice(),
  };
}
