// Scenario files (README "Scenario files"): their shape and the checks before the page runs one.
import { SCHEME_NAMES, schemeCode } from './schemes';
import { fieldLength, type FieldName, type SimParams } from './sim';

export interface ScenarioInput {
  nx: number;
  ny: number;
  dx: number;
  dt: number;
  gravity?: number;
  damping?: number;
  scheme?: string | number;
  /** 'walls' (default) or 'open' */
  boundary?: string;
  auto_dt?: boolean;
  cfl?: number;
  fields: Partial<Record<FieldName, ArrayLike<number>>>;
}

/** A checked scenario: its solver parameters and all four fields (absent ones are zeros). */
export interface Scenario {
  params: SimParams;
  fields: Record<FieldName, ArrayLike<number>>;
}

/** Checks a scenario against the format and this adapter's largest grid; throws on the first fault. */
export function parseScenario(s: ScenarioInput, limit: { n: number; why: string }): Scenario {
  if (!s || typeof s !== 'object' || !s.fields)
    throw new Error('loadScenario: expected { nx, ny, dx, dt, fields: { eta, g?, v1?, v2? }, ... }');
  for (const k of ['nx', 'ny'] as const) {
    if (!Number.isInteger(s[k]) || s[k] < 2)
      throw new Error(`loadScenario: ${k} = ${String(s[k])} must be an integer ≥ 2`);
    if (s[k] > limit.n)
      throw new Error(`loadScenario: ${k} = ${s[k]} exceeds this adapter (${limit.why}, at most ${limit.n})`);
  }
  for (const k of ['dx', 'dt'] as const)
    if (!(Number(s[k]) > 0)) throw new Error(`loadScenario: ${k} = ${String(s[k])} must be > 0`);
  // a scenario without a scheme is the slides' one, as the native runner and the oracle read it
  const scheme = schemeCode(s.scheme ?? 0);
  if (scheme < 0)
    throw new Error(`loadScenario: scheme = ${String(s.scheme)} is not one of ${SCHEME_NAMES.join(', ')}`);
  const boundary = s.boundary === undefined || s.boundary === 'walls' ? 0 : s.boundary === 'open' ? 1 : -1;
  if (boundary < 0) throw new Error(`loadScenario: boundary = ${String(s.boundary)} is not walls or open`);
  if (!s.fields.eta) throw new Error('loadScenario: fields.eta is missing (the depth field is required)');
  const params: SimParams = {
    scheme,
    boundary,
    autoDt: Boolean(s.auto_dt),
    dt: Number(s.dt),
    a: s.gravity ?? 9.81,
    damping: s.damping ?? 0,
    cfl: s.cfl ?? 0.5,
  };
  const zeros = (name: FieldName) => new Float32Array(fieldLength(name, s.nx, s.ny));
  const fields = {
    eta: s.fields.eta,
    g: s.fields.g ?? zeros('g'),
    v1: s.fields.v1 ?? zeros('v1'),
    v2: s.fields.v2 ?? zeros('v2'),
  };
  return { params, fields };
}
