// Typed reads of the lab's flat state [x0..x4, v0..v4, E0..E4, t, E_initial]: the offsets live here only.
/** Number of integrators (methods) the lab runs side by side. */
export const M = 5;

export interface LabState {
  /** The flat array itself, as the core returns it. */
  raw: Float64Array;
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

export function labState(raw: Float64Array): LabState {
  return {
    raw,
    t: () => raw[3 * M]!,
    e0: () => raw[3 * M + 1]!,
    x: (m) => raw[m]!,
    v: (m) => raw[M + m]!,
    energy: (m) => raw[2 * M + m]!,
    xs: () => raw.slice(0, M),
    vs: () => raw.slice(M, 2 * M),
    energies: () => raw.slice(2 * M, 3 * M),
  };
}
