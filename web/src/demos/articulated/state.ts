// The chapter's shared state (the lab and what the page measures of each run) and its constants.
import { libraryClip } from '../../app/motions';
import type { ParamValues, Text } from '../../app/types';
import type { loadCore } from '../../app/wasm';
import type { ArticulatedLabJs, ArticulatedReadout } from '../../pkg/pantin_core.js';

export type Core = Awaited<ReturnType<typeof loadCore>>;
export type RGBA = [number, number, number, number];

/** A method of the chapter: its core name (`methods()`), its flag parameter, its colour and label. */
export interface MethodInfo {
  name: string;
  flag: string;
  color: string;
  rgba: RGBA;
  label: Text;
}

const rgb = (hex: string): RGBA => [
  parseInt(hex.slice(1, 3), 16) / 255,
  parseInt(hex.slice(3, 5), 16) / 255,
  parseInt(hex.slice(5, 7), 16) / 255,
  1,
];
const method = (name: string, color: string, en: string, fr: string): MethodInfo => ({
  name,
  flag: name.replace('-', '_'),
  color,
  rgba: rgb(color),
  label: { en, fr },
});

/** The methods in the core's order (Okabe–Ito colours, told apart with most colour blindnesses). */
export const METHODS: MethodInfo[] = [
  method('aba', '#e69f00', 'ABA (Featherstone)', 'ABA (Featherstone)'),
  method('baraff', '#3d9df0', 'Baraff (multipliers)', 'Baraff (multiplicateurs)'),
  method('crba', '#2bb38a', 'dense CRBA + Cholesky', 'dense CRBA + Cholesky'),
  method('rapier-multibody', '#d46fb0', 'rapier multibody', 'rapier multicorps'),
  method('rapier-impulse', '#f0e442', 'rapier impulse', 'rapier impulsions'),
];

export function methodInfo(name: string): MethodInfo {
  return METHODS.find((m) => m.name === name) ?? method(name, '#cccccc', name, name);
}

/** ms per step is averaged over windows of this much wall time (ms). */
export const STEP_WINDOW_MS = 250;
/** A run is stepped live only while one of its steps takes less than this (ms); slower ones are suspended. */
export const LIVE_STEP_LIMIT_MS = 100;

export interface ArtState {
  lab: ArticulatedLabJs | null;
  /** The lab's runs (core method names, in order). */
  methods: string[];
  /** Wall time of one step per run (ms), measured around step_run over the last STEP_WINDOW_MS. */
  stepMs: number[];
  /** Per run: wall ms and steps summed since the window opened (performance.now() is coarse: 0.1 ms). */
  accMs: number[];
  accSteps: number[];
  windowStart: number;
  /** Why a run stopped ('' while it runs): the core's failure, or the page's suspension. */
  failed: string[];
  /** Failures already announced by a notice. */
  announced: boolean[];
  /** Suspended (too slow to run live), not failed. */
  suspended: boolean[];
  /** The run drawn solid; the others are ghosts. */
  highlight: number;
  /** Why the last build failed ('' after a good one). */
  buildError: string;
  /** Counts builds: a build that a newer one overtook drops its result. */
  buildSeq: number;
  /**
   * The student's own BVH (read locally, never uploaded): the skeleton mechanism's clip while
   * set, until a library clip is chosen. Not in the URL: a link reproduces the library clip.
   */
  file: { name: string; text: string } | null;
  /** The name of the student's file the current lab was built from (null: not from a file). */
  labFile: string | null;
}

export function initialState(): ArtState {
  return {
    lab: null,
    methods: [],
    stepMs: [],
    accMs: [],
    accSteps: [],
    windowStart: 0,
    failed: [],
    announced: [],
    suspended: [],
    highlight: 0,
    buildError: '',
    buildSeq: 0,
    file: null,
    labFile: null,
  };
}

/** The parameter values as the core's constructor takes them (a JSON object by name). */
export function paramsJson(P: ParamValues, over: Record<string, unknown> = {}): string {
  return JSON.stringify({ ...P, ...over });
}

/** The clip of a skeleton (name, BVH text): the student's file if loaded, else the library clip; text '' otherwise. */
export async function clipFor(P: ParamValues, s: ArtState): Promise<{ name: string; text: string; file: boolean }> {
  if (P.mechanism !== 'skeleton') return { name: String(P.clip), text: '', file: false };
  if (s.file) return { ...s.file, file: true };
  return { name: String(P.clip), text: (await libraryClip(String(P.clip))).text, file: false };
}

/** Every run's read-out. */
export function readouts(s: ArtState): ArticulatedReadout[] {
  return s.lab ? s.methods.map((_, k) => s.lab!.readout(k)) : [];
}
