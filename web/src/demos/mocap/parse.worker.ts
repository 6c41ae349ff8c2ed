// Parses a local BVH file off the main thread: the file is read as a stream of text chunks
// fed to the core's streaming parser (its own WASM instance of the page's compiled module), with progress
// messages. The result goes back as the hierarchy text plus the motion values (transferred); the
// page builds the clip from them in slices (MocapClipBuilderJs) so that it keeps drawing.
import { streamText } from '../../app/bvh-file';
import init, { BvhStreamJs } from '../../pkg/pantin_core.js';

/** The file, and the core as the page compiled it (instantiated here, not compiled again). */
export type WorkerRequest = { file: Blob; module: WebAssembly.Module };
export type WorkerReply =
  | { kind: 'progress'; bytes: number; total: number }
  | { kind: 'done'; header: string; motion: Float64Array; warnings: string[] }
  | { kind: 'error'; message: string };

const scope = self as unknown as {
  onmessage: ((e: MessageEvent<WorkerRequest>) => void) | null;
  postMessage(msg: WorkerReply, transfer?: Transferable[]): void;
};

scope.onmessage = async (e) => {
  const { file, module } = e.data;
  let parser: BvhStreamJs | null = null;
  try {
    await init({ module_or_path: module });
    parser = new BvhStreamJs();
    const p = parser;
    await streamText(
      file,
      (text) => p.push(text),
      (bytes, total) => scope.postMessage({ kind: 'progress', bytes, total }),
    );
    // the clip itself is built by the page, a slice of frames per animation frame
    const parts = parser.finish_parts();
    parser.free();
    parser = null;
    const motion = parts.take_motion();
    const reply: WorkerReply = { kind: 'done', header: parts.header_text(), motion, warnings: parts.warnings() };
    parts.free();
    scope.postMessage(reply, [motion.buffer]);
  } catch (err) {
    parser?.free();
    scope.postMessage({ kind: 'error', message: err instanceof Error ? err.message : String(err) });
  }
};
