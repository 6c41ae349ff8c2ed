// The Rust core, compiled to WASM by scripts/build-wasm.mjs (wasm-bindgen --target web into
// web/src/pkg, generated and git-ignored). Compiled and initialised once, on first use; the
// compiled module is kept so that a worker can have its own instance without compiling again
// (a WebAssembly.Module can be posted to a worker, which then only instantiates it).
import init, * as core from '../pkg/pantin_core.js';

const WASM_URL = new URL('../pkg/pantin_core_bg.wasm', import.meta.url);

let compiled: Promise<WebAssembly.Module> | null = null;
let ready: Promise<typeof core> | null = null;
let memory: WebAssembly.Memory | null = null;

/** The byte length of the core's linear memory (0 before it loads): it only grows. */
export function wasmMemoryBytes(): number {
  return memory?.buffer.byteLength ?? 0;
}

/** The compiled core (streaming compile; plain compile where the server's MIME type is not application/wasm). */
export function coreModule(): Promise<WebAssembly.Module> {
  compiled ??= fetch(WASM_URL).then(async (r) => {
    if (!r.ok) throw new Error(`failed to fetch the core (${r.status} ${r.statusText}): ${r.url}`);
    if (r.headers.get('Content-Type')?.startsWith('application/wasm')) return WebAssembly.compileStreaming(r);
    return WebAssembly.compile(await r.arrayBuffer());
  });
  return compiled;
}

export function loadCore(): Promise<typeof core> {
  ready ??= coreModule()
    .then((module) => init({ module_or_path: module }))
    .then((exports) => {
      memory = exports.memory;
      return core;
    });
  return ready;
}
