// How many steps a displayed frame of the shallow-water page may submit: as many as real time
// needs (the shell asks for those) while the GPU finishes them, and never a queue that grows.
//
// The GPU time of a step, c, is measured from timestamp queries around the steps' compute pass
// where the adapter has 'timestamp-query'; elsewhere from completions: a frame's steps go in two
// submissions, and the time between their completions is the GPU's time on the second's steps
// alone (the queue runs them back to back, and both promises share the latency of a completion,
// which cancels). Neither is the latency of one submission, which counts the drawing queued
// before the steps and the wait for the promise.
// 1/c steps per GPU second is the solver's throughput. A frame may take SIM_SHARE of its wall
// interval in GPU time of steps, so the steps of a wall second never take more than two thirds
// of the GPU: where it keeps up, real time needs fewer steps than that and gets them all; where
// it cannot, the simulation runs at two thirds of its throughput and the drawing, whose frames
// then wait on the GPU, has the rest (a CPU WebGPU such as SwiftShader gets slower frames, not
// one step per frame). No frame queues more than MAX_SIM_MS of steps.
// Where completions come too coarsely to time a step (Chromium on SwiftShader delivers both of
// a pair in one go), and until the first measurement, the budget probes the throughput instead:
// it grows by half a frame while the GPU keeps up and shrinks when it falls behind or a
// frame takes longer than PROBE_FRAME_MS. Either way at most MAX_IN_FLIGHT step submissions wait
// on the GPU: when it is behind, a frame submits none (the shell counts the steps dropped).

/** The share of wall time the steps may take on the GPU. */
export const SIM_SHARE = 2 / 3;
/** No frame queues more than this GPU time (ms) of steps. */
export const MAX_SIM_MS = 500;
/** Step submissions allowed to wait on the GPU at once: Chromium runs up to three frames ahead
 * of the GPU, so three may still wait when a frame begins, and it may add a fourth. */
export const MAX_IN_FLIGHT = 4;
/** Weight of the older measurements at each new one (sums weighted by steps). */
const KEEP = 0.8;
/** While probing, frames longer than this (ms) take fewer steps. */
export const PROBE_FRAME_MS = 750;
/** Pairs of completions kept; a pair closer than RESOLVED_MS (ms) came in one go. */
const PAIRS = 16;
const RESOLVED_MS = 0.25;

export type PaceSource = 'timestamps' | 'completions';

/** What the page's pacing knows now (the `pacing` action; the readout table's GPU step). */
export interface PaceInfo {
  /** How the GPU time of a step is measured. */
  source: PaceSource;
  /** GPU time of one step (ms), NaN until measured or where completions are too coarse. */
  msPerStep: number;
  /** No step time: the budget probes the throughput (see the top of pacing.ts). */
  probing: boolean;
  /** Steps a frame may take while probing. */
  probe: number;
  /** GPU time (ms) of steps the last frame could take. */
  budgetMs: number;
  /** Step submissions the GPU has not finished. */
  inFlight: number;
  /** The most there were at once since the last reset. */
  peakInFlight: number;
}

/** Timestamps at the beginning and end of a compute pass, resolved and read back per submission. */
class PassTimer {
  private readonly set: GPUQuerySet;
  private readonly slots: { resolve: GPUBuffer; read: GPUBuffer; busy: boolean }[] = [];

  constructor(device: GPUDevice, count: number) {
    this.set = device.createQuerySet({ type: 'timestamp', count: 2 * count, label: 'water step timestamps' });
    for (let k = 0; k < count; k++)
      this.slots.push({
        resolve: device.createBuffer({ size: 16, usage: GPUBufferUsage.QUERY_RESOLVE | GPUBufferUsage.COPY_SRC }),
        read: device.createBuffer({ size: 16, usage: GPUBufferUsage.MAP_READ | GPUBufferUsage.COPY_DST }),
        busy: false,
      });
  }

  /** A free slot: the pass's timestampWrites, the commands that resolve them (after the pass)
   * and the read (after the submission) of the pass's GPU time in ms; null when all are busy. */
  take(): {
    writes: GPUComputePassTimestampWrites;
    resolve(enc: GPUCommandEncoder): void;
    read(): Promise<number | null>;
  } | null {
    const k = this.slots.findIndex((s) => !s.busy);
    if (k < 0) return null;
    const slot = this.slots[k]!;
    slot.busy = true;
    return {
      writes: { querySet: this.set, beginningOfPassWriteIndex: 2 * k, endOfPassWriteIndex: 2 * k + 1 },
      resolve: (enc) => {
        enc.resolveQuerySet(this.set, 2 * k, 2, slot.resolve, 0);
        enc.copyBufferToBuffer(slot.resolve, 0, slot.read, 0, 16);
      },
      read: async () => {
        try {
          await slot.read.mapAsync(GPUMapMode.READ);
          const [begin, end] = new BigUint64Array(slot.read.getMappedRange().slice(0));
          slot.read.unmap();
          // a zero or backwards pair (some drivers, a reset counter) says nothing
          return begin! > 0n && end! >= begin! ? Number(end! - begin!) / 1e6 : null;
        } catch {
          return null; // destroyed meanwhile
        } finally {
          slot.busy = false;
        }
      },
    };
  }

  destroy(): void {
    this.set.destroy();
    for (const s of this.slots) {
      s.resolve.destroy();
      s.read.destroy();
    }
  }
}

/** Per-step GPU times from pairs of completions: the median of the pairs that came apart, or NaN
 * while most pairs come in one go (a completion clock too coarse for the steps). */
class CompletionPairs {
  private perStep: number[] = [];

  add(ms: number, steps: number): void {
    this.perStep.push(ms >= RESOLVED_MS ? ms / steps : NaN);
    if (this.perStep.length > PAIRS) this.perStep.shift();
  }

  msPerStep(): number {
    const ok = this.perStep.filter((x) => !Number.isNaN(x)).sort((a, b) => a - b);
    if (ok.length < 3 || 2 * ok.length < this.perStep.length) return NaN;
    return ok[ok.length >> 1]!;
  }

  clear(): void {
    this.perStep = [];
  }
}

/** A submission's timing hooks (WaterSim.step). */
export interface StepTiming {
  writes: GPUComputePassTimestampWrites;
  resolve(enc: GPUCommandEncoder): void;
}

export class Pacer {
  private readonly timer: PassTimer | null;
  private mode: PaceSource;
  private inFlight = 0;
  private peak = 0;
  /** Step-weighted sums of the GPU time (ms) that timestamps measured and of its steps. */
  private ms = 0;
  private count = 0;
  private readonly pairs = new CompletionPairs();
  /** Steps a frame may take while probing, and the steps of the last frame. */
  private probe = 2;
  private lastSteps = 0;
  private stepsThisFrame = 0;
  private budgetMs = 0;
  /** Steps the frames may still take (fractions carry over from frame to frame). */
  private credit = 0;
  /** Measurements of an earlier solver (another grid) are not this one's. */
  private generation = 0;
  private solver: object | null = null;

  constructor(private readonly device: GPUDevice) {
    this.timer = device.features.has('timestamp-query') ? new PassTimer(device, MAX_IN_FLIGHT + 2) : null;
    this.mode = this.timer ? 'timestamps' : 'completions';
  }

  /** Measure with timestamps (when the adapter has them) or with completions; returns the source used. */
  setSource(s: PaceSource): PaceSource {
    this.mode = s === 'timestamps' && this.timer ? 'timestamps' : 'completions';
    this.reset();
    return this.mode;
  }

  /** This pacer for `solver`: a solver other than the last one (another grid) forgets the
   * measurements. */
  of(solver: object): this {
    if (solver !== this.solver) {
      this.solver = solver;
      this.reset();
    }
    return this;
  }

  /** Forgets the measurements (a new grid or scheme costs something else). */
  reset(): void {
    this.generation++;
    this.ms = 0;
    this.count = 0;
    this.pairs.clear();
    this.probe = 2;
    this.stepsThisFrame = 0;
    this.credit = 0;
    this.budgetMs = 0;
    this.peak = this.inFlight;
  }

  msPerStep(): number {
    if (this.mode === 'completions') return this.pairs.msPerStep();
    return this.count > 0 ? this.ms / this.count : NaN;
  }

  info(): PaceInfo {
    return {
      source: this.mode,
      msPerStep: this.msPerStep(),
      probing: !(this.msPerStep() > 0),
      probe: this.probe,
      budgetMs: this.budgetMs,
      inFlight: this.inFlight,
      peakInFlight: this.peak,
    };
  }

  /** Steps this frame may take (DemoInstance.stepBudget), frameMs the interval since the last. */
  budget(frameMs: number): number {
    this.lastSteps = this.stepsThisFrame;
    this.stepsThisFrame = 0;
    const c = this.msPerStep();
    if (!(c > 0)) return this.probeBudget(frameMs);
    if (this.inFlight >= MAX_IN_FLIGHT) return 0; // the GPU is behind: let it catch up
    this.budgetMs = Math.min(MAX_SIM_MS, SIM_SHARE * frameMs);
    const perFrame = this.budgetMs / c;
    // fractions carry over: a step dearer than a frame's share runs every few frames
    this.credit = Math.min(Math.max(0, this.credit) + perFrame, perFrame + 1);
    return Math.floor(this.credit);
  }

  /** Without a step time: more steps while the GPU keeps up, fewer when it does not (at least
   * two, so that completions can time the second submission of a pair). */
  private probeBudget(frameMs: number): number {
    const behind = this.inFlight >= MAX_IN_FLIGHT;
    if (behind || frameMs > PROBE_FRAME_MS) this.probe = Math.max(2, 0.7 * this.probe);
    else this.probe = Math.min(1.5 * this.probe, 2 * this.lastSteps + 2); // not past what frames take
    return behind ? 0 : Math.floor(this.probe);
  }

  /**
   * Submits n steps through `run` (which records `count` steps, with the timing hooks when
   * given, and submits them), counts them in flight until the GPU is done and measures them.
   */
  submit(n: number, run: (count: number, timing?: StepTiming) => void): void {
    if (n <= 0) return;
    const gen = this.generation;
    const q = this.device.queue;
    const now = () => performance.now();
    const slot = this.mode === 'timestamps' ? (this.timer?.take() ?? null) : null;
    if (slot) {
      run(n, { writes: slot.writes, resolve: slot.resolve });
      void slot.read().then((ms) => {
        if (ms === null || gen !== this.generation) return;
        this.ms = KEEP * this.ms + ms;
        this.count = KEEP * this.count + n;
      });
    } else if (this.mode === 'completions' && n >= 2) {
      // Two submissions: the second's steps run right after the first's, so the time between
      // their completions is theirs alone. (Timed from the completion of the work queued
      // before, every submission on SwiftShader took about 90 ms, whether 1 or 8 steps of
      // 3–6 ms: that counts what ran or waited in between.)
      const second = Math.max(1, Math.floor(n / 2));
      run(n - second);
      const mid = q.onSubmittedWorkDone().then(now);
      run(second);
      void Promise.all([mid, q.onSubmittedWorkDone().then(now)]).then(([a, b]) => {
        if (gen === this.generation) this.pairs.add(b - a, second);
      });
    } else run(n);
    this.credit -= n;
    this.stepsThisFrame += n;
    this.inFlight++;
    this.peak = Math.max(this.peak, this.inFlight);
    const landed = () => {
      this.inFlight--;
    };
    q.onSubmittedWorkDone().then(landed, landed);
  }

  destroy(): void {
    this.timer?.destroy();
  }
}
