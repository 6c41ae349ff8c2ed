// The automation actions of the chapter (pantin.call(name, ...args)).
import type { DemoInstance } from '../../app/types';
import type { Loader } from './loading';
import type { Core, PdState } from './state';

type Actions = NonNullable<DemoInstance['actions']>;

export function pdActions(core: Core, s: PdState, loader: Loader): Actions {
  return {
    /** Loads a library clip by name; resolves true when built. */
    load: (name: unknown) => loader.loadLibrary(String(name)),
    /** Builds from BVH text; false (the previous ragdoll kept) on error. */
    loadText: (text: unknown) => loader.build(String(text), null, 'clip'),
    /** The clip being tracked: { name, source, licence } (null for text given to loadText). */
    clip: () => s.about && { ...s.about },
    error: () => s.lastError,
    /** The same JSON as `pantin pd_tracking track` prints (errors per group, root heights, hash). */
    summary: () => (s.tracker ? JSON.parse(s.tracker.summary_json()) : null),
    /** FNV-1a hash of the body states after every step (equal to the native CLI's). */
    hash: () => s.tracker?.hash() ?? '',
    /** Core parameters, ready for `pantin pd_tracking track --params`. */
    coreParams: () =>
      s.tracker ? Object.fromEntries(core.pd_param_names().map((n: string) => [n, s.tracker!.param(n)])) : {},
    gains: () => (s.tracker ? JSON.parse(s.tracker.gains_json()) : []),
    groups: () => s.tracker?.groups() ?? [],
    clipText: () => s.clipText,
    exploded: () => s.tracker?.exploded() ?? '',
  };
}
