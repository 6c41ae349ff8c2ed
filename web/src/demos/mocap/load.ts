// Loading clips: library clips and BVH text on the main thread, local files in parse.worker.ts.
import { loadFailure } from '../../app/bvh-file';
import { libraryClip } from '../../app/motions';
import type { DemoContext } from '../../app/types';
import { coreModule } from '../../app/wasm';
import type { MocapClipJs } from '../../pkg/pantin_core.js';
import { buildClip, type Core } from './build';
import type { MocapPanel } from './panel';
import type { ClipInfo, Player } from './playback';
import type { WorkerReply, WorkerRequest } from './parse.worker';

/** Each load resolves true once its clip is shown; on failure the previous clip is kept and the
 * error goes to the status line and a notice. */
export interface ClipLoader {
  /** The last load error ("" when none). */
  error(): string;
  /** Parses BVH text on the main thread. */
  loadText(text: string, about: ClipInfo): boolean;
  /** A clip of the motion library, by name. */
  loadLibrary(name: string): Promise<boolean>;
  /** Parses a local file in a worker, with progress; a load that a newer one overtook drops its result. */
  loadFile(file: Blob, name: string): Promise<boolean>;
}

export function clipLoader(ctx: DemoContext, core: Core, player: Player, panel: MocapPanel): ClipLoader {
  let lastError = '';
  let loading = '';
  /** Counts local loads: a load that a newer one overtook drops its result. */
  let loadSeq = 0;
  const fr = () => ctx.lang() === 'fr';
  const progress = panel.progress;
  const status = () => panel.status(lastError, loading);

  /** Replaces the clip (the previous one is kept when loading fails: callers only get here on success). */
  function setClip(next: MocapClipJs, about: ClipInfo) {
    lastError = '';
    player.replace(next, about);
    panel.describe();
    status();
  }

  function fail(what: string, message: string) {
    lastError = loadFailure(what, message, player.clip !== null, ctx.lang());
    loading = '';
    status();
    ctx.notice(lastError);
  }

  function loadText(text: string, about: ClipInfo): boolean {
    try {
      setClip(core.MocapClipJs.parse(text), about);
      return true;
    } catch (e) {
      fail(about.name, e instanceof Error ? e.message : String(e));
      return false;
    }
  }

  async function loadLibrary(name: string): Promise<boolean> {
    try {
      const { entry, text } = await libraryClip(name);
      return loadText(text, { name: `${entry.title} (${entry.file})`, source: entry.source, licence: entry.licence });
    } catch (e) {
      fail(name, e instanceof Error ? e.message : String(e));
      return false;
    }
  }

  function loadFile(file: Blob, name: string): Promise<boolean> {
    const seq = ++loadSeq;
    const live = () => seq === loadSeq;
    return new Promise((resolve) => {
      const worker = new Worker(new URL('./parse.worker.ts', import.meta.url), { type: 'module' });
      loading = `${fr() ? 'lecture de' : 'reading'} ${name} …`;
      lastError = '';
      status();
      progress.hidden = false;
      progress.value = 0;
      const done = (ok: boolean) => {
        worker.terminate();
        if (live()) {
          progress.hidden = true;
          loading = '';
          status();
        }
        resolve(ok);
      };
      // an overtaken load reports nothing: the newer one owns the status line
      const failed = (message: string) => {
        if (live()) fail(name, message);
        done(false);
      };
      const show = (fraction: number, what: string) => {
        progress.value = fraction;
        loading = `${fr() ? 'construction du clip' : 'building the clip'} ${name}: ${what}`;
        status();
      };
      worker.onerror = (e) => failed(e.message || 'worker failed');
      worker.onmessage = (e: MessageEvent<WorkerReply>) => {
        const m = e.data;
        if (m.kind === 'progress') {
          if (!live()) return;
          progress.value = m.total > 0 ? m.bytes / m.total : 1;
          loading = `${fr() ? 'lecture de' : 'reading'} ${name}: ${(m.bytes / 1e6).toFixed(1)} / ${(m.total / 1e6).toFixed(1)} MB`;
          status();
        } else if (m.kind === 'error') {
          failed(m.message);
        } else {
          void buildClip(core, m, live, show, ctx.lang).then(
            (next) => {
              if (!live()) {
                next?.free(); // a newer load started meanwhile: it wins
                done(false);
              } else if (next) {
                setClip(next, {
                  name,
                  source: fr() ? 'fichier local' : 'local file',
                  licence: fr() ? 'celle du fichier' : 'that of the file',
                });
                done(true);
              } else done(false);
            },
            (err: unknown) => failed(err instanceof Error ? err.message : String(err)),
          );
        }
      };
      void coreModule().then(
        (module) => worker.postMessage({ file, module } satisfies WorkerRequest),
        (err: unknown) => failed(err instanceof Error ? err.message : String(err)),
      );
    });
  }

  return { error: () => lastError, loadText, loadLibrary, loadFile };
}
