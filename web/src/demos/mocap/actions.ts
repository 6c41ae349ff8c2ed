// The chapter's automation actions (pantin.call): loads, clip info, export, frame FK, parse bench.
import { library } from '../../app/motions';
import type { DemoInstance } from '../../app/types';
import type { Core } from './build';
import type { ClipLoader } from './load';
import type { Player } from './playback';

export function mocapActions(
  core: Core,
  player: Player,
  loader: ClipLoader,
  exportRange: (from: number, to: number) => string,
): NonNullable<DemoInstance['actions']> {
  return {
    /** Loads a library clip by name; resolves true when shown. */
    load: (name: unknown) => loader.loadLibrary(String(name)),
    /** Parses BVH text on the main thread; false (and the previous clip kept) on error. */
    loadText: (text: unknown, name: unknown = 'text') =>
      loader.loadText(String(text), { name: String(name), source: 'automation', licence: '—' }),
    /** Parses BVH text in the worker, as a dropped file would be. */
    loadFileText: (text: unknown, name: unknown = 'file.bvh') =>
      loader.loadFile(new Blob([String(text)]), String(name)),
    /** The last load error ("" when none). */
    error: () => loader.error(),
    info: () => {
      const { clip, info } = player;
      return (
        clip && {
          name: info.name,
          source: info.source,
          licence: info.licence,
          names: clip.names(),
          parents: Array.from(clip.parents()),
          frames: clip.frames(),
          frameTime: clip.frame_time(),
          unit: clip.unit(),
          up: clip.up(),
          detected: { ...player.detected },
          height: clip.height(),
          scale: clip.scale(),
          warnings: clip.warnings(),
        }
      );
    },
    /** BVH text of frames [from, to). */
    export: (from: unknown, to: unknown) => exportRange(Number(from), Number(to)),
    /** World pose of frame f: same layout as state().world. */
    frameWorld: (f: unknown) => (player.clip ? player.clip.frame_world(Number(f)) : new Float32Array(0)),
    /** Parse throughput of the WASM core on `text` for about `seconds`: { mb_per_s, parses }. */
    benchParse: (text: unknown, seconds: unknown) => {
      const s = String(text);
      const bytes = new TextEncoder().encode(s).length;
      core.bvh_parse_frames(s); // warm-up
      const t0 = performance.now();
      let parses = 0;
      while (performance.now() - t0 < 1000 * Number(seconds)) {
        core.bvh_parse_frames(s);
        parses++;
      }
      const dt = (performance.now() - t0) / 1000;
      return { mb_per_s: (bytes * parses) / dt / 1e6, parses };
    },
    library: async () =>
      (await library()).map((c) => ({
        name: c.name,
        frames: c.frames,
        fps: c.fps,
        licence: c.licence,
        source: c.source,
      })),
  };
}
