// A chapter's parameters are defined once, in the Rust core (`PARAMS` in core-rs/src/<id>/,
// served by `chapterParams(id)` through wasm-bindgen); the demo's meta.ts only labels them.
// resolveParams() joins the two and refuses any difference, in either direction, so a name,
// a range or an option cannot be spelled twice.
import type { DefaultBy, DemoMeta, ParamLabel, ParamSpec, ResolvedMeta } from './types';
import { loadCore } from './wasm';

/** One row of the core's table (`ParamDef::json` in core-rs/src/common/params.rs). */
export interface CoreParam {
  name: string;
  unit: string;
  kind: 'float' | 'int' | 'bool' | 'enum';
  min?: number;
  max?: number;
  step?: number;
  log?: boolean;
  options?: string[];
  /** Enums: old option names still accepted (old → current). */
  aliases?: Record<string, string>;
  default: number | boolean | string;
  /** Enums: a default that follows another enum parameter (see ParamSpec.defaultBy). */
  default_by?: DefaultBy;
  resets: boolean;
  doc: string;
}

/** The core's parameter table of chapter `id`. */
export async function coreTable(id: string): Promise<CoreParam[]> {
  const core = await loadCore();
  return (JSON.parse(core.chapterParams(id)) as { params: CoreParam[] }).params;
}

/** Joins the core's table and the page's labels; throws, naming every difference. */
export function resolveParams(id: string, labels: ParamLabel[], table: CoreParam[]): ParamSpec[] {
  const byKey = new Map(labels.map((l) => [l.key, l]));
  const problems: string[] = [];
  for (const c of table) if (!byKey.has(c.name)) problems.push(`meta.ts has no label for the core's ${c.name}`);
  const core = new Set(table.map((c) => c.name));
  for (const l of labels) if (!core.has(l.key)) problems.push(`meta.ts labels ${l.key}, which the core does not have`);
  const specs: ParamSpec[] = [];
  for (const c of table) {
    const l = byKey.get(c.name);
    if (!l) continue;
    let options: ParamSpec['options'];
    if (c.kind === 'enum') {
      const values = c.options ?? [];
      const labelled = new Map((l.options ?? []).map((o) => [o.value, o.label]));
      for (const v of labelled.keys())
        if (!values.includes(v)) problems.push(`meta.ts labels option ${c.name}=${v}, which the core does not have`);
      options = values.map((v) => {
        const text = v.replace(/_/g, ' ');
        return { value: v, label: labelled.get(v) ?? { en: text, fr: text } };
      });
    } else if (l.options) problems.push(`meta.ts gives options to ${c.name}, a ${c.kind} in the core`);
    specs.push({
      key: c.name,
      label: l.label,
      help: l.help,
      group: l.group,
      closed: l.closed,
      aliases: c.aliases,
      unit: c.unit,
      kind: c.kind,
      min: c.min,
      max: c.max,
      step: c.step,
      log: c.log,
      default: c.default,
      options,
      resets: c.resets,
      doc: c.doc,
      defaultBy: c.default_by,
    });
  }
  // the panel keeps the page's order (its folders), which the labels give
  const order = new Map(labels.map((l, i) => [l.key, i]));
  specs.sort((a, b) => order.get(a.key)! - order.get(b.key)!);
  if (problems.length)
    throw new Error(`${id}: the page's labels and the core's parameter table differ: ${problems.join('; ')}`);
  return specs;
}

const resolved = new Map<string, Promise<ResolvedMeta>>();

/** `meta` with its parameters resolved against the core (once per chapter). */
export function resolveMeta(meta: DemoMeta): Promise<ResolvedMeta> {
  let r = resolved.get(meta.id);
  if (!r) {
    r =
      meta.params.length === 0
        ? Promise.resolve({ ...meta, params: [] })
        : coreTable(meta.id).then((t) => ({ ...meta, params: resolveParams(meta.id, meta.params, t) }));
    r.catch(() => resolved.delete(meta.id));
    resolved.set(meta.id, r);
  }
  return r;
}
