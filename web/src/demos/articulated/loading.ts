// The student's own BVH as the skeleton: text (the automation action) or a local file (picker or
// drop on the canvas, read here with progress, never uploaded). A good file switches the mechanism
// to its skeleton; a malformed one is reported with its line and the previous lab keeps running.
import { loadFailure, readBvhFile } from '../../app/bvh-file';
import type { DemoContext } from '../../app/types';
import type { Panel } from './panel';
import type { Scene } from './scene';
import type { ArtState } from './state';

export interface Loader {
  /** Builds the skeleton of the BVH text named `name`; false (the previous lab kept) on error. */
  loadText(text: string, name: string): boolean;
  /** Reads a local file (never uploaded) with progress, then builds from it; true once built. */
  loadFile(file: Blob, name: string): Promise<boolean>;
  /** True while the loader itself sets the mechanism parameter to skeleton (the lab is built already). */
  switching(): boolean;
}

export function createLoader(ctx: DemoContext, s: ArtState, panel: Panel, scene: Scene): Loader {
  const fr = () => ctx.lang() === 'fr';
  let switching = false;

  /** The core names the clip in its BVH errors ("name: line 12, column 3: …"): said once. */
  function failure(name: string, message: string, kept: boolean): string {
    const why = message.startsWith(`${name}: `) ? message.slice(name.length + 2) : message;
    return (
      loadFailure(name, why, false, ctx.lang()) +
      (kept ? (fr() ? ' — le mécanisme précédent continue' : ' — the previous mechanism keeps running') : '')
    );
  }

  function fail(name: string, message: string) {
    s.buildError = failure(name, message, s.lab !== null);
    ctx.notice(s.buildError);
    panel.update();
  }

  function loadText(text: string, name: string): boolean {
    s.buildSeq++; // a library clip still being fetched is overtaken
    const ok = scene.build(text, name, {
      mechanism: 'skeleton',
      file: true,
      failure: (message, kept) => failure(name, message, kept),
    });
    if (!ok) return false;
    s.file = { name, text };
    if (ctx.params.mechanism !== 'skeleton') {
      // the parameter follows (panel, URL); the lab is built from the file already
      switching = true;
      try {
        window.pantin.set('mechanism', 'skeleton');
      } finally {
        switching = false;
      }
    }
    panel.update();
    return true;
  }

  async function loadFile(file: Blob, name: string): Promise<boolean> {
    const text = await readBvhFile(file, panel.picker.progress, ctx.lang(), (m) => fail(name, m));
    if (text === null || !s.lab) return false; // refused, failed, overtaken by a newer load, or the page went
    try {
      return loadText(text, name);
    } catch (e) {
      fail(name, e instanceof Error ? e.message : String(e));
      return false;
    }
  }

  return { loadText, loadFile, switching: () => switching };
}
