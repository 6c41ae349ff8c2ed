// Parameter validation and URL state. Every parameter of a demo is a query parameter;
// values from a URL (or the automation API) are validated and clamped, and every change
// is reported so the user sees what was applied.
import type { ParamSpec, ParamValue, ParamValues } from './types';

export interface Coerced {
  value: ParamValue;
  /** Why the requested value was not taken as is (null when it was). */
  notice: string | null;
}

function fmt(x: number): string {
  return Number.isInteger(x) ? String(x) : String(Number(x.toPrecision(6)));
}

/** A value as a notice quotes it: at most 40 characters (a hostile link can be very long). */
function show(raw: unknown): string {
  const s = String(raw);
  return s.length > 40 ? `${s.slice(0, 40)}… (${s.length} characters)` : s;
}

/** Validate one raw value (string from a URL, or a JS value) against its spec. */
export function coerce(spec: ParamSpec, raw: unknown): Coerced {
  const def = spec.default;
  switch (spec.kind) {
    case 'bool': {
      if (typeof raw === 'boolean') return { value: raw, notice: null };
      const s = String(raw).toLowerCase();
      if (['1', 'true', 'on', 'yes'].includes(s)) return { value: true, notice: null };
      if (['0', 'false', 'off', 'no'].includes(s)) return { value: false, notice: null };
      return { value: def, notice: `${spec.key}=${show(raw)} is not a boolean; using ${String(def)}` };
    }
    case 'enum': {
      const s = String(raw);
      const opts = spec.options ?? [];
      if (opts.some((o) => o.value === s)) return { value: s, notice: null };
      const to = spec.aliases && Object.hasOwn(spec.aliases, s) ? spec.aliases[s] : undefined;
      if (to !== undefined && opts.some((o) => o.value === to)) {
        return { value: to, notice: `${spec.key}=${s} is now ${spec.key}=${to}` };
      }
      return {
        value: def,
        notice: `${spec.key}=${show(s)} is not one of ${opts.map((o) => o.value).join(', ')}; using ${String(def)}`,
      };
    }
    case 'int':
    case 'float': {
      const x = typeof raw === 'number' ? raw : Number(String(raw).trim());
      if (String(raw).trim() === '' || !Number.isFinite(x)) {
        return { value: def, notice: `${spec.key}=${show(raw)} is not a finite number; using ${String(def)}` };
      }
      let v = spec.kind === 'int' ? Math.round(x) : x;
      const lo = spec.min ?? -Infinity;
      const hi = spec.max ?? Infinity;
      if (v < lo || v > hi) {
        const c = Math.min(hi, Math.max(lo, v));
        return {
          value: c,
          notice: `${spec.key}=${fmt(x)} is outside [${fmt(lo)}, ${fmt(hi)}] ${spec.unit}; clamped to ${fmt(c)}`.trim(),
        };
      }
      if (spec.kind === 'int' && v !== x) {
        return { value: v, notice: `${spec.key}=${fmt(x)} must be an integer; rounded to ${v}` };
      }
      if (Object.is(v, -0)) v = 0;
      return { value: v, notice: null };
    }
  }
}

/** The default of `spec` given the other values (its defaultBy, if any, else its default). */
export function defaultOf(spec: ParamSpec, values: ParamValues): ParamValue {
  const by = spec.defaultBy;
  return (by && by.values[String(values[by.param])]) ?? spec.default;
}

export function defaults(specs: ParamSpec[]): ParamValues {
  const out: ParamValues = {};
  for (const s of specs) out[s.key] = s.default;
  for (const s of specs) out[s.key] = defaultOf(s, out);
  return out;
}

/** After `key` changed in `values`: sets the parameters whose default follows it to their
 * default for its new value; returns their keys. */
export function followDefaults(specs: ParamSpec[], values: ParamValues, key: string): string[] {
  const changed: string[] = [];
  for (const s of specs) {
    if (s.defaultBy?.param !== key) continue;
    const v = defaultOf(s, values);
    if (values[s.key] !== v) changed.push(s.key);
    values[s.key] = v;
  }
  return changed;
}

/** Read the demo parameters from a query string (or a plain object); unknown keys are reported. */
export function fromQuery(
  specs: ParamSpec[],
  query: URLSearchParams | Record<string, unknown>,
  reserved: string[] = ['demo', 'lang'],
): { values: ParamValues; notices: string[] } {
  const values = defaults(specs);
  const given = new Set<string>();
  const notices: string[] = [];
  const entries: [string, unknown][] = query instanceof URLSearchParams ? [...query.entries()] : Object.entries(query);
  const byKey = new Map(specs.map((s) => [s.key, s]));
  for (const [k, raw] of entries) {
    if (reserved.includes(k)) continue;
    const spec = byKey.get(k);
    if (!spec) {
      notices.push(`unknown parameter ${show(k)} ignored`);
      continue;
    }
    const c = coerce(spec, raw);
    values[k] = c.value;
    given.add(k);
    if (c.notice) notices.push(c.notice);
  }
  // a value that the link does not give, and whose default follows one it gives
  for (const s of specs) if (!given.has(s.key) && s.defaultBy) values[s.key] = defaultOf(s, values);
  return { values, notices };
}

/** Query string for a demo state: only values that differ from the defaults, so links stay short. */
export function toQuery(demo: string, specs: ParamSpec[], values: ParamValues, lang: string): string {
  const q = new URLSearchParams();
  q.set('demo', demo);
  for (const s of specs) {
    const v = values[s.key];
    if (v === undefined || v === defaultOf(s, values)) continue;
    q.set(s.key, typeof v === 'boolean' ? (v ? '1' : '0') : typeof v === 'number' ? String(v) : v); // String(): shortest exact round trip
  }
  if (lang !== 'en') q.set('lang', lang);
  return q.toString();
}
