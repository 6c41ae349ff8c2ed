// The demo registry: every web/src/demos/<id>/meta.ts is found by import.meta.glob, so adding
// a demo edits no shared file. main.ts modules are loaded lazily when a demo opens.
import type { DemoMeta, DemoModule } from './types';

const metas = import.meta.glob<{ meta: DemoMeta }>('../demos/*/meta.ts', { eager: true });
const mains = import.meta.glob<DemoModule>('../demos/*/main.ts');

function idOf(path: string): string {
  return path.split('/').slice(-2, -1)[0]!;
}

export const demos: DemoMeta[] = Object.entries(metas)
  .map(([path, m]) => {
    if (m.meta.id !== idOf(path)) throw new Error(`demo folder ${idOf(path)} declares id ${m.meta.id}`);
    return m.meta;
  })
  .sort((a, b) => a.chapter - b.chapter);

export function findDemo(id: string): DemoMeta | undefined {
  return demos.find((d) => d.id === id);
}

export async function loadDemo(id: string): Promise<DemoModule | null> {
  const key = `../demos/${id}/main.ts`;
  const f = mains[key];
  return f ? f() : null;
}
