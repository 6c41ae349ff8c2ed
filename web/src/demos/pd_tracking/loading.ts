// Loading a clip (library name, BVH text or local file) into a new tracker; failures keep the old.
import { loadFailure, readBvhFile } from '../../app/bvh-file';
import { libraryClip } from '../../app/motions';
import type { DemoContext } from '../../app/types';
import { fitCamera } from './draw';
import type { Panel } from './panel';
import { applyParams, type ClipInfo, type Core, type PdState } from './state';

export interface Loader {
  /** Builds the ragdoll and its controller for the BVH text; the previous one stays on failure. */
  build(text: string, info: ClipInfo | null, what: string): boolean;
  /** Loads a library clip by name; true once built. */
  loadLibrary(name: string): Promise<boolean>;
  /** Reads a local file (never uploaded) with progress, then builds from it; true once built. */
  loadFile(file: Blob, name: string): Promise<boolean>;
}

export function createLoader(ctx: DemoContext, core: Core, s: PdState, panel: Panel): Loader {
  const fr = () => ctx.lang() === 'fr';

  function fail(what: string, message: string) {
    s.lastError = loadFailure(what, message, s.tracker !== null, ctx.lang());
    ctx.notice(s.lastError);
    panel.describe();
  }

  function build(text: string, info: ClipInfo | null, what: string): boolean {
    try {
      const next = new core.PdTrackerJs(text);
      applyParams(ctx, next);
      next.reset();
      s.tracker?.free();
      s.tracker = next;
      s.clipText = text;
      s.about = info;
      s.lastError = '';
      for (const w of next.warnings()) ctx.notice(w);
      panel.clearPlots();
      panel.record();
      panel.describe();
      fitCamera(ctx, next);
      return true;
    } catch (e) {
      fail(what, e instanceof Error ? e.message : String(e));
      return false;
    }
  }

  async function loadLibrary(name: string): Promise<boolean> {
    try {
      const { entry, text } = await libraryClip(name);
      return build(
        text,
        { name: `${entry.title} (${entry.file})`, source: entry.source, licence: entry.licence },
        entry.name,
      );
    } catch (e) {
      fail(name, e instanceof Error ? e.message : String(e));
      return false;
    }
  }

  async function loadFile(file: Blob, name: string): Promise<boolean> {
    const text = await readBvhFile(file, panel.picker.progress, ctx.lang(), (m) => fail(name, m));
    if (text === null) return false; // refused, failed, or overtaken by a newer load (it wins)
    try {
      return build(
        text,
        {
          name,
          source: fr() ? 'fichier local' : 'local file',
          licence: fr() ? 'celle du fichier' : 'that of the file',
        },
        name,
      );
    } catch (e) {
      fail(name, e instanceof Error ? e.message : String(e));
      return false;
    }
  }

  return { build, loadLibrary, loadFile };
}
