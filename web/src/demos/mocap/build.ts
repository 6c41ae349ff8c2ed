// Building a clip from the parse worker's parts in the core, in slices between animation frames.
import type { Lang } from '../../app/types';
import type { loadCore } from '../../app/wasm';
import type { MocapClipJs } from '../../pkg/pantin_core.js';
import type { WorkerReply } from './parse.worker';

export type Core = Awaited<ReturnType<typeof loadCore>>;

/** Building a clip from a worker's parts: at most about this long between two animation frames
 * (ms), the time checked after every piece of work, */
const BUILD_SLICE_MS = 8;
/** … the frames built this many at a time (~0.5 ms), */
const BUILD_STEP_FRAMES = 128;
/** … after copying the values into the core (and checking them) this many at a time (1 MB, ~1 ms). */
const BUILD_COPY_VALUES = 1 << 17;

/** One slice per displayed frame, right after it is painted (or after 100 ms where no frame
 * comes, e.g. in a hidden tab): back-to-back timer slices would leave a loaded machine's
 * compositor no CPU to paint with. */
function pause(): Promise<void> {
  return new Promise<void>((r) => {
    let go = 0;
    const next = () => {
      clearTimeout(go);
      go = window.setTimeout(r, 0);
    };
    const frame = requestAnimationFrame(next);
    go = window.setTimeout(() => {
      cancelAnimationFrame(frame);
      r();
    }, 100);
  });
}

/** The clip from the worker's parts, built in slices of about BUILD_SLICE_MS between frames;
 * null once `live()` turns false (a newer load overtook this one). `show(done, what)` reports
 * the fraction done and what is being done. */
export async function buildClip(
  core: Core,
  m: Extract<WorkerReply, { kind: 'done' }>,
  live: () => boolean,
  show: (done: number, what: string) => void,
  lang: () => Lang,
): Promise<MocapClipJs | null> {
  const b = new core.MocapClipBuilderJs(m.header, m.motion.length, m.warnings);
  try {
    // every call below is a piece of about a millisecond; a slice runs pieces until
    // BUILD_SLICE_MS have passed (wall time, so a loaded machine gets shorter slices)
    await pause(); // the builder's reservation (the whole motion) gets a frame of its own
    const n = m.motion.length;
    // the values, in chunks (a copy into the core's memory, checked finite there) …
    for (let i = 0; i < n && live();) {
      const t0 = performance.now();
      for (; i < n && performance.now() - t0 < BUILD_SLICE_MS; i += BUILD_COPY_VALUES)
        b.push_values(m.motion.subarray(i, i + BUILD_COPY_VALUES));
      show(i / n, `${Math.round((100 * Math.min(i, n)) / n)} %`);
      await pause();
    }
    if (live()) b.seal();
    // … then the frames
    const total = b.frames();
    for (let finished = false; !finished && live();) {
      await pause();
      const t0 = performance.now();
      while (!finished && performance.now() - t0 < BUILD_SLICE_MS) finished = b.step(BUILD_STEP_FRAMES);
      show(total > 0 ? b.built() / total : 1, `${b.built()} / ${total} ${lang() === 'fr' ? 'trames' : 'frames'}`);
    }
  } catch (e) {
    b.free();
    throw e;
  }
  if (!live()) {
    b.free();
    return null;
  }
  return b.finish();
}
