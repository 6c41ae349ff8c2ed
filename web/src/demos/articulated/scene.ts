// The lab's life: build it from the parameters (and the clip, for a skeleton), step every run
// with its own stopwatch, and stop a run that failed or is too slow to run live.
import type { DemoContext } from '../../app/types';
import { fitCamera } from './draw';
import type { Panel } from './panel';
import { clipFor, LIVE_STEP_LIMIT_MS, methodInfo, paramsJson, STEP_WINDOW_MS, type ArtState, type Core } from './state';

/** How to build a lab other than from the parameters as they are. */
export interface BuildOptions {
  /** Builds this mechanism whatever the parameter says (a student's file is a skeleton). */
  mechanism?: 'skeleton';
  /** The text is the student's file (s.file), not a library clip. */
  file?: boolean;
  /** The message of a failed build, given the core's and whether a previous lab stays. */
  failure?: (message: string, kept: boolean) => string;
}

export interface Scene {
  /** Rebuilds the lab from the parameters (fetches the clip first for a skeleton, or takes the student's file). */
  rebuild(): Promise<boolean>;
  /** Builds the lab now from the given BVH text and clip name; false (the old lab kept) on error. */
  build(text: string, name?: string, o?: BuildOptions): boolean;
  /** Advances every running run n steps. */
  step(n: number): void;
}

export function createScene(
  ctx: DemoContext,
  core: Core,
  s: ArtState,
  panel: Panel,
  clip: { text: string; name: string },
): Scene {
  const P = ctx.params;
  const fr = () => ctx.lang() === 'fr';

  function build(text: string, name = String(P.clip), o: BuildOptions = {}): boolean {
    let lab;
    try {
      lab = new core.ArticulatedLabJs(paramsJson(P, o.mechanism ? { mechanism: o.mechanism } : {}), name, text);
    } catch (e) {
      const msg = e instanceof Error ? e.message : String(e);
      s.buildError = o.failure
        ? o.failure(msg, s.lab !== null)
        : s.lab
          ? `${msg} (${fr() ? 'le mécanisme précédent reste' : 'the previous mechanism stays'})`
          : msg;
      ctx.notice(s.buildError);
      panel.update();
      return false;
    }
    s.lab?.free();
    s.lab = lab;
    s.methods = lab.methods();
    s.stepMs = s.methods.map(() => 0);
    s.accMs = s.methods.map(() => 0);
    s.accSteps = s.methods.map(() => 0);
    s.windowStart = performance.now();
    s.failed = s.methods.map(() => '');
    s.announced = s.methods.map(() => false);
    s.suspended = s.methods.map(() => false);
    slow = s.methods.map(() => 0);
    s.highlight = Math.min(s.highlight, Math.max(0, s.methods.length - 1));
    s.buildError = '';
    clip.text = text;
    clip.name = name;
    s.labFile = o.file ? name : null;
    panel.clearPlots();
    panel.record();
    panel.failures();
    panel.legend();
    panel.update();
    fitCamera(ctx, s);
    return true;
  }

  async function rebuild(): Promise<boolean> {
    const seq = ++s.buildSeq;
    let c: { name: string; text: string; file: boolean };
    try {
      c = await clipFor(P, s);
    } catch (e) {
      s.buildError = e instanceof Error ? e.message : String(e);
      ctx.notice(s.buildError);
      panel.update();
      return false;
    }
    if (seq !== s.buildSeq) return false; // a newer rebuild started meanwhile: it wins
    return build(c.text, c.name, { file: c.file });
  }

  /** Announces runs that stopped since the last call; pauses the page when every run failed. */
  function check() {
    let changed = false;
    s.failed.forEach((why, k) => {
      if (!why || s.announced[k]) return;
      s.announced[k] = true;
      changed = true;
      ctx.notice(`${methodInfo(s.methods[k]!).label[ctx.lang()]}: ${why}`);
    });
    if (!changed) return;
    panel.failures();
    panel.legend();
    if (s.methods.length && s.failed.every((w, k) => w && !s.suspended[k])) {
      ctx.explode({
        en: `Every method failed (${s.failed.join('; ')}). Lower the time step h, β or the ground stiffness, then reset.`,
        fr: `Toutes les méthodes ont échoué (${s.failed.join(' ; ')}). Réduisez le pas h, β ou la raideur du sol, puis réinitialisez.`,
      });
    }
  }

  /** Consecutive chunks over the live limit, per run (one slow chunk may be a pause of the page). */
  let slow: number[] = [];

  /** Steps run i by k steps, timed; records the time and a failure; returns ms per step. */
  function timeSteps(lab: NonNullable<ArtState['lab']>, i: number, k: number): number {
    const t0 = performance.now();
    lab.step_run(i, k);
    const ms = (performance.now() - t0) / k;
    s.accMs[i]! += ms * k;
    s.accSteps[i]! += k;
    if (!s.stepMs[i]) s.stepMs[i] = ms; // the first estimate, until a window closes
    const why = lab.failed(i);
    if (why) s.failed[i] = why;
    return ms;
  }

  /** Takes run i out of the live view: too slow to step at the display rate. */
  function suspend(i: number, ms: number) {
    s.suspended[i] = true;
    s.failed[i] = fr()
      ? `${ms.toFixed(0)} ms par pas, trop lent pour tourner en direct (au-delà de ${LIVE_STEP_LIMIT_MS} ms) ; la mesure du coût le chronomètre`
      : `${ms.toFixed(0)} ms per step, too slow to run live (above ${LIVE_STEP_LIMIT_MS} ms); the cost measurement times it`;
  }

  function step(n: number) {
    const lab = s.lab;
    if (!lab) return;
    if (slow.length !== s.methods.length) slow = s.methods.map(() => 0);
    // a plot point about every 1/60 s simulated, whatever h is
    const every = Math.max(1, Math.round(1 / 60 / Number(P.dt)));
    let left = n;
    while (left > 0) {
      const k = Math.min(left, every);
      for (let i = 0; i < s.methods.length; i++) {
        if (s.failed[i]) continue;
        let todo = k;
        if (!s.stepMs[i]) {
          // a run's first step is timed alone: one that takes seconds a step (rapier's
          // multibody on 100+ ball links) is suspended before a whole chunk freezes the tab
          const ms1 = timeSteps(lab, i, 1);
          todo -= 1;
          if (!s.failed[i] && ms1 > 2 * LIVE_STEP_LIMIT_MS) {
            suspend(i, ms1);
            continue;
          }
        }
        if (todo <= 0 || s.failed[i]) continue;
        const ms = timeSteps(lab, i, todo);
        if (ms <= LIVE_STEP_LIMIT_MS) slow[i] = 0;
        if (!s.failed[i] && ms > LIVE_STEP_LIMIT_MS && ++slow[i]! >= 3) suspend(i, ms);
      }
      left -= k;
      const now = performance.now();
      if (now - s.windowStart >= STEP_WINDOW_MS) {
        s.methods.forEach((_, i) => {
          if (s.accSteps[i]! > 0) s.stepMs[i] = s.accMs[i]! / s.accSteps[i]!;
          s.accMs[i] = 0;
          s.accSteps[i] = 0;
        });
        s.windowStart = now;
      }
      panel.record();
    }
    check();
  }

  return { rebuild, build, step };
}
