// Opening a local BVH file, shared by the chapters that take one (mocap, pd_tracking): a file
// picker with a progress bar, drag-and-drop onto the canvas, and reading the file as a stream
// of text chunks with progress. The file never leaves the page.
import type { Lang } from './types';

/** Where the bytes of a file being read have got to. */
export type ReadProgress = (bytes: number, total: number) => void;

/** Feeds `file` to `chunk` as decoded text, reporting progress at most every 50 ms and at the end. */
export async function streamText(file: Blob, chunk: (text: string) => void, progress: ReadProgress): Promise<void> {
  const reader = file.stream().pipeThrough(new TextDecoderStream()).getReader();
  let bytes = 0;
  let last = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    chunk(value);
    bytes += value.length;
    const now = performance.now();
    if (now - last > 50) {
      last = now;
      progress(Math.min(bytes, file.size), file.size);
    }
  }
  progress(file.size, file.size);
}

/** The whole text of `file`, read with progress. */
export async function readText(file: Blob, progress: ReadProgress): Promise<string> {
  const parts: string[] = [];
  await streamText(file, (t) => parts.push(t), progress);
  return parts.join('');
}

/** How a failed load reads: what, why, and whether the previous clip stays. */
export function loadFailure(what: string, message: string, kept: boolean, lang: Lang): string {
  return `${what}: ${message}${kept ? (lang === 'fr' ? ' — le clip précédent est conservé' : ' — the previous clip is kept') : ''}`;
}

/** Largest BVH file a chapter that builds a ragdoll from it reads (the mocap chapter streams more). */
export const MAX_BVH_BYTES = 32e6;

/** The number of the newest read on each progress bar (a chapter's picker has its own). */
const newest = new WeakMap<HTMLProgressElement, number>();

/**
 * Reads a picked or dropped BVH file into text for a chapter that builds from it: a file over
 * {@link MAX_BVH_BYTES} is refused (pointing to the mocap chapter), reading shows on `progress`,
 * and `null` comes back, with nothing reported, when a newer read on the same `progress` started
 * meanwhile (it wins). A refusal or a read failure goes to `fail` and gives `null`.
 */
export async function readBvhFile(
  file: Blob,
  progress: HTMLProgressElement,
  lang: Lang,
  fail: (message: string) => void,
): Promise<string | null> {
  const seq = (newest.get(progress) ?? 0) + 1;
  newest.set(progress, seq);
  const current = () => newest.get(progress);
  if (file.size > MAX_BVH_BYTES) {
    fail(
      lang === 'fr'
        ? `${(file.size / 1e6).toFixed(0)} Mo : au-delà de ${MAX_BVH_BYTES / 1e6} Mo, ouvrez-le au chapitre mocap`
        : `${(file.size / 1e6).toFixed(0)} MB: above ${MAX_BVH_BYTES / 1e6} MB, open it in the mocap chapter`,
    );
    return null;
  }
  progress.hidden = false;
  progress.value = 0;
  try {
    const text = await readText(file, (bytes, total) => {
      if (seq === current()) progress.value = total > 0 ? bytes / total : 1;
    });
    return seq === current() ? text : null;
  } catch (e) {
    if (seq === current()) fail(e instanceof Error ? e.message : String(e));
    return null;
  } finally {
    if (seq === current()) progress.hidden = true;
  }
}

export interface BvhPicker {
  /** The picker's rows (label, file input, progress bar), to put in the chapter's panel. */
  element: HTMLElement;
  input: HTMLInputElement;
  progress: HTMLProgressElement;
  /** Rewrites the label in the current language. */
  labels(): void;
  /** Removes the canvas's drop listeners. */
  dispose(): void;
}

/** A BVH picker: choosing a file or dropping one on `canvas` calls `open(file, name)`. */
export function bvhPicker(
  canvas: HTMLCanvasElement,
  lang: () => Lang,
  open: (file: Blob, name: string) => void,
): BvhPicker {
  const element = document.createElement('div');
  element.innerHTML = `<div><label><span></span> <input type="file" accept=".bvh,.BVH,text/plain"></label></div>
    <div><progress max="1" value="0" hidden></progress></div>`;
  const label = element.querySelector('span') as HTMLSpanElement;
  const input = element.querySelector('input') as HTMLInputElement;
  const progress = element.querySelector('progress') as HTMLProgressElement;
  input.addEventListener('change', () => {
    const f = input.files?.[0];
    if (f) open(f, f.name);
  });
  const onDragOver = (e: DragEvent) => e.preventDefault();
  const onDrop = (e: DragEvent) => {
    e.preventDefault();
    const f = e.dataTransfer?.files?.[0];
    if (f) open(f, f.name);
  };
  canvas.addEventListener('dragover', onDragOver);
  canvas.addEventListener('drop', onDrop);
  const labels = () => {
    label.textContent =
      lang() === 'fr' ? 'Ouvrir un BVH (local, jamais envoyé) :' : 'Open a BVH (local, never uploaded):';
  };
  labels();
  return {
    element,
    input,
    progress,
    labels,
    dispose() {
      canvas.removeEventListener('dragover', onDragOver);
      canvas.removeEventListener('drop', onDrop);
    },
  };
}
