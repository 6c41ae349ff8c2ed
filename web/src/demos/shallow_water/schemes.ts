// The solver's schemes by code (Params.scheme), as kernels.json declares them, for the page's
// controls and the scenario files.
import kernelsJson from './kernels.json';

/** Scheme names, indexed by code. */
export const SCHEME_NAMES: readonly string[] = kernelsJson.schemes.map((s) => s.name);

/** The code of a scheme given by its name, a name it had before, or its code; −1 if none. */
export function schemeCode(s: string | number): number {
  if (typeof s === 'number') return Number.isInteger(s) && s >= 0 && s < SCHEME_NAMES.length ? s : -1;
  return kernelsJson.schemes.findIndex((k) => k.name === s || k.old_names.includes(s));
}
