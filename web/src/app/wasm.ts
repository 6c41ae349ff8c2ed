// The Rust core, compiled to WASM by scripts/build-wasm.mjs (wasm-bindgen --target web into
// web/src/pkg, generated and git-ignored). Initialised once, on first use.
import init, * as core from '../pkg/pantin_core.js';

let ready: Promise<typeof core> | null = null;

export function loadCore(): Promise<typeof core> {
  ready ??= init().then(() => core);
  return ready;
}
