// window.pantin: the automation API. Tests and benchmarks drive demos only through it;
// it is documented in README.md ("Automation API").
import type { OfflineInfo } from './offline';
import type { DemoPage, Timings } from './shell';
import type { DemoState, Lang, ParamSpec, ParamValue, ParamValues } from './types';

export interface DemoSummary {
  id: string;
  chapter: number;
  title: string;
  status: 'ready' | 'planned';
  slides: string;
}

export interface OpenResult {
  id: string;
  params: ParamValues;
  /** What was clamped or ignored while reading the parameters. */
  notices: string[];
}

export interface PixelStats {
  width: number;
  height: number;
  /** Distinct colours among sampled pixels (a blank canvas has 1). */
  distinctColors: number;
  /** Fraction of pixels that differ from the top-left pixel. */
  nonBackground: number;
}

export interface PantinApi {
  version: string;
  /** Resolves once the page (index or demo) is mounted. */
  ready(): Promise<void>;
  demos(): DemoSummary[];
  /** Open a demo with parameters (validated and clamped exactly as from a URL). */
  open(id: string, params?: Record<string, ParamValue>): Promise<OpenResult>;
  /** Back to the course index. */
  index(): void;
  current(): string | null;
  params(): ParamValues;
  /** The open demo's parameter definitions: the core's table (unit, kind, range, default) with the page's labels. */
  paramSpecs(): ParamSpec[];
  /** Set one parameter as its slider would; returns the applied (possibly clamped) value. */
  set(key: string, value: ParamValue): ParamValue;
  play(): void;
  pause(): void;
  playing(): boolean;
  /** Advance exactly n fixed steps, synchronously; returns the number of steps taken (0 when exploded). */
  step(n?: number): number;
  reset(): void;
  time(): number;
  dt(): number;
  state(): DemoState;
  setState(s: Record<string, ArrayLike<number> | number>): void;
  timings(): Timings;
  /** Demo-specific actions, e.g. pantin.call('sweep') in the integrators chapter. */
  call(name: string, ...args: unknown[]): Promise<unknown>;
  actions(): string[];
  /** Draw frames or not (benchmarks switch it off); returns the new setting. */
  rendering(on?: boolean): boolean;
  /** Read back the canvas after the next frame. */
  pixels(): Promise<PixelStats>;
  /** Errors shown in banners since load. */
  errors(): string[];
  /** Destroys the open chapter's GPU device, as a driver reset would (the recovery's test):
   * resolves once the loss was seen; the page then shows the loss banner with "restart". */
  loseGpu(): Promise<void>;
  /** What the loss banner's "restart" does: a new device, and the chapter carries on. */
  restartGpu(): Promise<void>;
  /** The device loss the open chapter waits to restart from ({ reason, message }), or null. */
  gpuLost(): { reason: string; message: string } | null;
  /** Notices (clamped parameters...) of the current demo. */
  notices(): string[];
  /** Why the demo paused itself (non-finite or runaway state), or null. */
  exploded(): string | null;
  /** Memory now: the core's WASM linear memory (bytes; it only grows) and the GPU buffers alive
   * (created, not destroyed, not collected). The JS heap is read by the tests through CDP. */
  memory(): { wasmBytes: number; gpuBuffers: number };
  /** Once the offline cache's service worker is active (built site): what it caches; null without one (dev server). */
  offline(): Promise<OfflineInfo | null>;
  lang(l?: Lang): Lang;
  url(): string;
  /** Deliberately trigger an error path, to check that it reaches the banner: 'gpu-validation' issues an invalid WebGPU call. */
  selfTest(kind: 'gpu-validation'): Promise<void>;
}

declare global {
  interface Window {
    pantin: PantinApi;
  }
}

export function requirePage(p: DemoPage | null): DemoPage {
  if (!p) throw new Error('no demo is open: call pantin.open(id) first');
  return p;
}

export async function pixelStats(page: DemoPage): Promise<PixelStats> {
  const img = await page.renderer.capturePixels();
  const { width, height, data } = img;
  const seen = new Set<number>();
  const bg = (data[0]! << 16) | (data[1]! << 8) | data[2]!;
  let diff = 0;
  let n = 0;
  const stride = Math.max(1, Math.floor((width * height) / 20000));
  for (let i = 0; i < width * height; i += stride) {
    const c = (data[4 * i]! << 16) | (data[4 * i + 1]! << 8) | data[4 * i + 2]!;
    seen.add(c);
    if (c !== bg) diff++;
    n++;
  }
  return { width, height, distinctColors: seen.size, nonBackground: diff / Math.max(1, n) };
}
