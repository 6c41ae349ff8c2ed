// How many steps a displayed frame of the shallow-water page may submit: as many as real time
// needs (the shell asks for those) while the GPU finishes them, and never a queue that grows.
//
// The GPU time of a step, c, is measured from timestamp queries around the steps' compute pass
// where the adapter has 'timestamp-query'; elsewhere from completions: the wall time between the
// moment the work queued before a step submission is done and the moment that submission is done
// (the GPU's time on those steps alone: the queue runs in order, and both promises share the
// latency of a completion, which cancels). Neither is the latency of one submission, which
// counts the drawing queued before the steps and the wait for the promise.
// 1/c steps per GPU second is the solver's throughput. A frame may take SIM_SHARE of its wall
// interval in GPU time of steps, so the steps of a wall second never take more than two thirds
// of the GPU: where it keeps up, real time needs fewer steps than that and gets them all; where
// it cannot, the simulation runs at two thirds of its throughput and the drawing, whose frames
// then wait on the GPU, has the rest (a CPU WebGPU such as SwiftShader gets slower frames, not
// one step per frame). No frame queues more than MAX_SIM_MS of steps, and at most MAX_IN_FLIGHT
// step submissions wait on the GPU: when it is behind, a frame submits none (the shell counts
// the steps dropped).

/** The share of wall time the steps may take on the GPU. */
export const SIM_SHARE = 2 / 3;
/** No frame queues more than this GPU time (ms) of steps. */
export const MAX_SIM_MS = 500;
/** Step submissions allowed to wait on the GPU at once: Chromium runs up to three frames ahead
 * of the GPU, so three may still wait when a frame begins, and it may add a fourth. */
export const MAX_IN_FLIGHT = 4;
/** Weight of the older measurements at each new one (sums weighted by steps). */
const KEEP = 0.8;

export type PaceSource = 'timestamps' | 'completions';

/** What the page's pacing knows now (the `pacing` action; the readout table's GPU step). */
export interface PaceInfo {
  /** How the GPU time of a step is measured. */
  source: PaceSource;
  /** GPU time of one step (ms), NaN until measured. */
  msPerStep: number;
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
  /** Step-weighted sums of the measured GPU time (ms) and of the steps they cover. */
  private ms = 0;
  private count = 0;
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
    this.credit = 0;
    this.budgetMs = 0;
    this.peak = this.inFlight;
  }

  msPerStep(): number {
    return this.count > 0 ? this.ms / this.count : NaN;
  }

  info(): PaceInfo {
    return {
      source: this.mode,
      msPerStep: this.msPerStep(),
      budgetMs: this.budgetMs,
      inFlight: this.inFlight,
      peakInFlight: this.peak,
    };
  }

  /** Steps this frame may take (DemoInstance.stepBudget), frameMs the interval since the last. */
  budget(frameMs: number): number {
    if (this.inFlight >= MAX_IN_FLIGHT) return 0; // the GPU is behind: let it catch up
    const c = this.msPerStep();
    if (!(c > 0)) return 1; // one step a frame until measured
    this.budgetMs = Math.min(MAX_SIM_MS, SIM_SHARE * frameMs);
    const perFrame = this.budgetMs / c;
    // fractions carry over: a step dearer than a frame's share runs every few frames
    this.credit = Math.min(Math.max(0, this.credit) + perFrame, perFrame + 1);
    return Math.floor(this.credit);
  }

  /**
   * Submits n steps through `run` (which records them, with the timing hooks when given, and
   * submits), counts the submission in flight until the GPU is done and measures it.
   */
  submit(n: number, run: (timing?: StepTiming) => void): void {
    if (n <= 0) return;
    const gen = this.generation;
    const q = this.device.queue;
    const slot = this.mode === 'timestamps' ? (this.timer?.take() ?? null) : null;
    const before = this.mode === 'completions' ? q.onSubmittedWorkDone().then(() => performance.now()) : null;
    run(slot ? { writes: slot.writes, resolve: slot.resolve } : undefined);
    this.credit -= n;
    this.inFlight++;
    this.peak = Math.max(this.peak, this.inFlight);
    const done = q.onSubmittedWorkDone().then(() => performance.now());
    const landed = () => {
      this.inFlight--;
    };
    done.then(landed, landed);
    const measured: Promise<number | null> = slot
      ? slot.read()
      : before
        ? Promise.all([before, done]).then(([a, b]) => b - a)
        : Promise.resolve(null);
    measured.then(
      (ms) => {
        if (ms === null || gen !== this.generation) return;
        this.ms = KEEP * this.ms + ms;
        this.count = KEEP * this.count + n;
      },
      () => undefined,
    );
  }

  destroy(): void {
    this.timer?.destroy();
  }
}
