// Building the solver and its height field, loading presets, polling and checking the GPU statistics.
import { PRESETS, SIDE, presetFields, type Preset } from './presets';
import type { Readouts } from './readouts';
import { unlessLost } from '../../gpu';
import { Pacer } from './pacing';
import { dtUsed, H_RUNAWAY, simParams, V_RUNAWAY, type Scene } from './scene';
import { maxGrid, WaterSim, type Fields, type SimParams, type Stats } from './sim';

/** A read-back of the whole state for a restart is taken at most this often (ms). */
const SNAPSHOT_MS = 1000;

/** The grid side the page asks for, cut to the adapter's limit with a notice. */
function gridSize(w: Scene): number {
  const { ctx, limit } = w;
  const want = Number(ctx.params.grid);
  if (want > limit.n) {
    const fallback = 2 ** Math.floor(Math.log2(limit.n));
    ctx.notice({
      en: `A ${want}² grid exceeds this adapter (${limit.why}, at most ${limit.n}² cells): using ${fallback}².`,
      fr: `Une grille ${want}² dépasse cet adaptateur (${limit.why}, au plus ${limit.n}² cellules) : ${fallback}² utilisée.`,
    });
    return fallback;
  }
  return want;
}

function checkExplosion(w: Scene, s: Stats) {
  if (s.nonFinite > 0 || s.vmax > V_RUNAWAY || s.hmax > H_RUNAWAY) {
    const what =
      s.nonFinite > 0
        ? `${s.nonFinite} non-finite values (NaN or inf)`
        : `|v|max = ${s.vmax.toPrecision(3)} m/s, hmax = ${s.hmax.toPrecision(3)} m`;
    const time = w.time;
    w.ctx.explode({
      en: `The water state blew up (${what}) at t = ${time.toFixed(3)} s. The step is too large for the waves (CFL = ${s.cfl.toFixed(2)}; keep it below about 1, or switch auto dt on), or the slides scheme lost positivity on dry terrain. Reset to start again.`,
      fr: `L’état de l’eau a divergé (${what}) à t = ${time.toFixed(3)} s. Le pas est trop grand pour les ondes (CFL = ${s.cfl.toFixed(2)} ; restez sous 1 environ, ou activez le dt auto), ou le schéma des diapos a perdu la positivité sur terrain sec. Réinitialisez.`,
    });
  }
}

export interface Setup {
  /** A new solver and height field for this grid, fields and parameters; frames the basin. */
  build(nx: number, ny: number, dx: number, fields: Partial<Fields>, params: SimParams): void;
  /** Builds the page's preset at the page's grid size. */
  loadPreset(): void;
  /** Reads the GPU statistics (one read at a time), plots them and checks for a blow-up. */
  pollStats(): Promise<Stats | null>;
  /** Runs the reductions now and reads them (and the kernels' clock into the page's time). */
  readStats(): Promise<Stats>;
  /** Statistics polled in the background: a device lost meanwhile is no error of its own. */
  poll(): void;
  /** Reads the whole state back when the last read-back is a second old and out of date
   * (Scene.snapshot), unless a benchmark switched the drawing off. */
  keepSnapshot(): void;
  /** After a device loss, on the device now in ctx.gpu: the solver, its height field and the
   * pacer made again, the state and the clock from the last read-back (or the preset without
   * one). Returns the simulated time it carries on from. */
  restore(): number;
}

export function createSetup(w: Scene, readouts: Readouts): Setup {
  const { ctx } = w;
  const P = ctx.params;

  async function pollStats(): Promise<Stats | null> {
    if (w.statsPending) return w.lastStats;
    w.statsPending = true;
    const mine = w.sim;
    try {
      const s = await readStats();
      if (mine !== w.sim) return w.lastStats; // rebuilt meanwhile
      if (w.v0 === 0) w.v0 = s.volume;
      readouts.push(s);
      checkExplosion(w, s);
      return s;
    } finally {
      w.statsPending = false;
    }
  }

  async function readStats(): Promise<Stats> {
    const mine = w.sim;
    const stepsBefore = w.steps; // the steps that the reductions see
    const s = await mine.readStats();
    if (mine === w.sim) {
      w.lastStats = s;
      // the kernels' clock, plus the steps submitted since (at the step now in use)
      w.time = s.time + (w.steps - stepsBefore) * dtUsed(w);
    }
    return s;
  }

  const poll = () => void unlessLost(w.device, pollStats());

  let snapshotPending = false;
  function keepSnapshot() {
    const snap = w.snapshot;
    const sim = w.sim;
    const now = performance.now();
    if (snapshotPending || !w.drawField || (snap && now - snap.at < SNAPSHOT_MS)) return;
    if (snap && snap.sim === sim && snap.edits === sim.edits && snap.steps === w.steps) return; // nothing new
    const steps = w.steps;
    const edits = sim.edits;
    snapshotPending = true;
    void unlessLost(w.device, sim.readSnapshot())
      .then((r) => {
        if (r && sim === w.sim) w.snapshot = { sim, fields: r.fields, time: r.time, steps, edits, at: now };
      })
      .finally(() => {
        snapshotPending = false;
      });
  }

  /** A new solver of `nx`×`ny` cells of side `dx` with these fields, and its height field. */
  function newSolver(nx: number, ny: number, dx: number, fields: Partial<Fields>, params: SimParams): WaterSim {
    w.field?.destroy();
    (w.sim as WaterSim | undefined)?.destroy();
    const sim = new WaterSim(w.device, nx, ny, dx, params);
    w.sim = sim;
    sim.upload(fields);
    w.field = ctx.renderer.createHeightField({
      nx,
      ny,
      dx,
      ground: sim.buffers.g,
      depth: sim.buffers.eta,
      origin: [-(nx - 1) * dx * 0.5, -(ny - 1) * dx * 0.5],
      heightRange: [0, 1.6],
      deepDepth: 1.2,
    });
    w.surface = null;
    return sim;
  }

  function restore(): number {
    const device = ctx.gpu.device;
    w.device = device;
    w.limit = maxGrid(device.limits);
    w.pacer.destroy();
    w.pacer = new Pacer(device);
    const snap = w.snapshot;
    const old = w.sim;
    if (!snap || snap.sim !== old) {
      // no read-back of this solver yet (lost within its first second)
      ctx.notice({
        en: 'The GPU was lost before the water had been read back: the preset starts again.',
        fr: 'Le GPU a été perdu avant toute relecture de l’eau : le préréglage recommence.',
      });
      loadPreset();
      return 0;
    }
    const sim = newSolver(old.nx, old.ny, old.dx, snap.fields, old.simParams);
    sim.setClock(snap.time);
    w.time = snap.time;
    w.steps = snap.steps;
    w.lastStats = null;
    w.snapshot = { ...snap, sim, edits: sim.edits };
    poll();
    return snap.time;
  }

  function build(nx: number, ny: number, dx: number, fields: Partial<Fields>, params: SimParams) {
    newSolver(nx, ny, dx, fields, params);
    w.time = 0;
    w.steps = 0;
    w.lastStats = null;
    readouts.clear();
    let v0 = 0;
    for (let k = 0; k < nx * ny; k++) v0 += fields.eta ? fields.eta[k]! : 0;
    w.v0 = v0 * dx * dx;
    const cam = ctx.renderer.camera;
    cam.pitch = 0.75;
    cam.yaw = 0.5;
    cam.fit([0, 0.3, 0], 0.62 * Math.max(nx, ny) * dx); // the whole basin in view

    poll();
  }

  function loadPreset() {
    w.scenarioMode = false;
    const n = gridSize(w);
    const preset = (PRESETS.includes(P.preset as Preset) ? P.preset : 'drop') as Preset;
    build(n, n, SIDE / n, presetFields(preset, n), simParams(P));
  }

  return { build, loadPreset, pollStats, readStats, poll, keepSnapshot, restore };
}
