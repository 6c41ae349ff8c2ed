// The motion library (web/public/motions/, written by scripts/motion-library.mjs): its index
// and its clips' BVH text, fetched once per page and shared by the mocap, ragdoll and PD
// tracking chapters. Everything is bundled; nothing leaves the page.

/** One clip of motions/index.json. */
export interface LibraryEntry {
  name: string;
  title: string;
  file: string;
  frames: number;
  fps: number;
  source: string;
  licence: string;
}

/** A library clip: its index entry and its BVH text. */
export interface LibraryClip {
  entry: LibraryEntry;
  text: string;
}

let index: Promise<LibraryEntry[]> | null = null;
const clips = new Map<string, Promise<LibraryClip>>();

/** The clips of the library (fetched once; a failed fetch is retried on the next call). */
export function library(): Promise<LibraryEntry[]> {
  index ??= fetch('motions/index.json').then(async (r) => {
    if (!r.ok)
      throw new Error(
        `motion library missing (motions/index.json: HTTP ${r.status}); run \`node scripts/motion-library.mjs\``,
      );
    return ((await r.json()) as { clips: LibraryEntry[] }).clips;
  });
  index.catch(() => (index = null));
  return index;
}

/** The library clip called `name`, with its BVH text (fetched once). */
export function libraryClip(name: string): Promise<LibraryClip> {
  let p = clips.get(name);
  if (!p) {
    p = library().then(async (entries) => {
      const entry = entries.find((c) => c.name === name);
      if (!entry) throw new Error(`no clip '${name}' in the library (${entries.map((c) => c.name).join(', ')})`);
      const r = await fetch(`motions/${entry.file}`);
      if (!r.ok) throw new Error(`motions/${entry.file}: HTTP ${r.status} (run \`node scripts/motion-library.mjs\`)`);
      return { entry, text: await r.text() };
    });
    clips.set(name, p);
    p.catch(() => clips.delete(name));
  }
  return p;
}
