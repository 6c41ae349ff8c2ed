// The contract between the shell and a demo. A demo folder web/src/demos/<id>/ holds
// meta.ts (exports `meta: DemoMeta`, no heavy imports) and, for ready demos, main.ts
// (exports `create(ctx): Promise<DemoInstance>`).
import type { Gpu, Renderer } from '../gpu';

export type Lang = 'en' | 'fr';
/** A string in both course languages. */
export interface Text {
  en: string;
  fr: string;
}

export type ParamValue = number | boolean | string;

/**
 * What a demo's meta.ts says about one of its parameters: the words only, in both languages.
 * Everything else (unit, kind, range, step, log scale, default, whether it resets) is the
 * core's, in the chapter's table `PARAMS` (core-rs/src/<id>/), read through wasm-bindgen.
 */
export interface ParamLabel {
  /** The core's name: the query-string key, also the key in ctx.params. */
  key: string;
  label: Text;
  /** Labels of the enum options, by the core's option value (an option without one shows its value). */
  options?: { value: string; label: Text }[];
  help?: Text;
  /** Folder in the panel. */
  group?: Text;
  /** The folder starts closed (many rows of detail: open it to edit them). */
  closed?: boolean;
}

/** A parameter as the shell uses it: the core's definition with the page's labels. */
export interface ParamSpec extends ParamLabel {
  /** SI unit shown next to the label ('' for none). */
  unit: string;
  kind: 'float' | 'int' | 'bool' | 'enum';
  min?: number;
  max?: number;
  step?: number;
  /** Slider on a log scale (float only). */
  log?: boolean;
  default: ParamValue;
  options?: { value: string; label: Text }[];
  /** Enum only: old values still accepted (old → current option value), so shared links keep
   * working; taking one gives a notice naming the new value. */
  aliases?: Record<string, string>;
  /** Changing it rebuilds the simulation (reset) instead of a live update. */
  resets?: boolean;
  /** The core's one-line description (English). */
  doc?: string;
  /** Enum only: a default that follows another enum parameter (`ParamDef::default_by` in the
   * core): values[its value] when listed, else `default`. Setting that parameter sets this one
   * to the default for its new value; a link that does not name this one gets that default. */
  defaultBy?: DefaultBy;
}

/** See ParamSpec.defaultBy. */
export interface DefaultBy {
  param: string;
  values: Record<string, string>;
}

export interface DemoMeta {
  id: string;
  /** Position in the course (the index is sorted by it). */
  chapter: number;
  /** Slides of the course this demo covers, e.g. "3–6, 11–13". */
  slides: string;
  title: Text;
  summary: Text;
  status: 'ready' | 'planned';
  /** Labels of the parameters of the chapter's core table (same names, both ways: checked on open). */
  params: ParamLabel[];
  /** Explanation panel: HTML with KaTeX between $...$ (inline) or $$...$$ (display). */
  explanation?: Text;
  /** WGSL compute kernels (file stem in the demo folder) that must have a kernels-cl/<id>/<stem>.cl port. */
  kernels?: string[];
}

/** A demo's meta with its parameters resolved against the core's table (what the shell runs). */
export interface ResolvedMeta extends Omit<DemoMeta, 'params'> {
  params: ParamSpec[];
}

export type ParamValues = Record<string, ParamValue>;

export interface PlotSeries {
  label: string;
  color: string;
  dash?: number[];
}

export interface PlotSpec {
  title: Text;
  xLabel: string;
  yLabel: string;
  series: PlotSeries[];
  /** 'time': x grows, keep the last `window` points; 'xy': scatter/phase; 'static': data replaced wholesale. */
  mode: 'time' | 'xy' | 'static';
  window?: number;
  logY?: boolean;
  logX?: boolean;
  /** Vertical marker (static/xy plots): x value or null. */
  marker?: boolean;
}

export interface Plot {
  /** time mode: one x and one y per series. */
  push(x: number, ys: number[]): void;
  /** static/xy mode: replace all data: xs shared by all series for static; for xy each series has [xs, ys]. */
  set(data: number[][] | [number[], number[]][]): void;
  setMarker(x: number | null): void;
  clear(): void;
}

export interface DemoContext {
  gpu: Gpu;
  renderer: Renderer;
  canvas: HTMLCanvasElement;
  /** Live, validated parameter values (the shell writes them before calling paramChanged). */
  params: ParamValues;
  lang(): Lang;
  addPlot(spec: PlotSpec): Plot;
  /** Area under the plots for tables and readouts; the demo owns its content. */
  info: HTMLElement;
  /** Pause the demo and explain why (non-finite or runaway state; `title`, if given, heads the
   * box instead of "the state blew up": a walker's fall); the panel offers reset. */
  explode(reason: Text, title?: Text): void;
  /** A transient notice. */
  notice(msg: Text | string): void;
}

export type StateValue = Float64Array | Float32Array | Uint32Array | number;
export type DemoState = Record<string, StateValue>;

export interface DemoInstance {
  /** Fixed simulation step (s). */
  dt(): number;
  /** Advance n fixed steps. */
  step(n: number): void;
  /**
   * The most steps the demo can take in this displayed frame, asked once a frame while playing
   * (frameMs: the interval since the last frame, capped as the shell caps it); the shell drops
   * the rest and counts them. A GPU demo answers from what its GPU finishes, so its queue never
   * grows. Without it only the shell's CPU budget applies. Steps asked for through pantin.step
   * are always taken.
   */
  stepBudget?(frameMs: number): number;
  reset(): void;
  paramChanged(key: string, value: ParamValue): void;
  /** Draw the current state; called between renderer.beginFrame() and endFrame(). */
  render(): void;
  /** Called once per displayed frame after stepping (plots, readouts). */
  frame(): void;
  time(): number;
  getState(): DemoState;
  setState(s: Record<string, ArrayLike<number> | number>): void;
  /** What the canvas shows now, in a sentence (its text alternative, kept current by the shell). */
  describe?(): Text;
  /**
   * After a device loss, on the new device (now ctx.gpu): make again the GPU resources the demo
   * made itself (compute pipelines and buffers, height fields) and carry the simulation on from
   * its state. The renderer has already made its own and the meshes of createMesh again. A demo
   * that draws only through the renderer needs none.
   */
  gpuRestored?(gpu: Gpu): void | Promise<void>;
  /** Demo-specific automation actions (pantin.call(name, ...args)). */
  actions?: Record<string, (...args: unknown[]) => unknown>;
  dispose(): void;
}

export interface DemoModule {
  create(ctx: DemoContext): Promise<DemoInstance>;
}
