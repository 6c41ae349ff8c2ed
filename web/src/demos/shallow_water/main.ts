// Chapter 4: shallow water. The solver is WGSL compute (sim.ts → water.wgsl, stats.wgsl); the
// state never leaves the GPU except for the statistics (read once per frame) and on request.
import { pointerDrag } from '../../app/pointer';
import type { DemoContext, DemoInstance, DemoState, ParamValue } from '../../app/types';
import type { HeightField } from '../../gpu';
import { PRESETS, SIDE, presetFields, type Preset } from './presets';
import {
  FIELD_NAMES,
  WaterSim,
  copyBandwidth,
  fieldLength,
  maxGrid,
  type FieldName,
  type Fields,
  type SimParams,
  type Stats,
} from './sim';

/** A state is "runaway" past these: |v| (m/s) and depth (m) far beyond any preset. */
const V_RUNAWAY = 200;
const H_RUNAWAY = 1000;

export interface ScenarioInput {
  nx: number;
  ny: number;
  dx: number;
  dt: number;
  gravity?: number;
  damping?: number;
  scheme?: string | number;
  /** 'walls' (default) or 'open' */
  boundary?: string;
  auto_dt?: boolean;
  cfl?: number;
  fields: Partial<Record<FieldName, ArrayLike<number>>>;
}

export async function create(ctx: DemoContext): Promise<DemoInstance> {
  const P = ctx.params;
  const num = (k: string) => Number(P[k]);
  const device = ctx.gpu.device;
  const limit = maxGrid(device.limits);

  const simParams = (): SimParams => ({
    scheme: P.scheme === 'slides' ? 0 : 1,
    boundary: P.boundary === 'open' ? 1 : 0,
    autoDt: Boolean(P.auto_dt),
    dt: num('dt'),
    a: num('gravity'),
    damping: num('damping'),
    cfl: num('cfl'),
  });

  let sim!: WaterSim;
  let field: HeightField | null = null;
  let time = 0;
  let steps = 0;
  let v0 = 0;
  let lastStats: Stats | null = null;
  let statsPending = false;
  let gpuMsPerStep = 1;
  let pending = 0;
  let scenarioMode = false;
  /** Off while benchmarking: the height field's draw shares the GPU queue with the solver. */
  let drawField = true;
  /** CPU copy of the surface h = g + η for picking, refreshed while brushing. */
  let surface: { g: Float32Array; eta: Float32Array } | null = null;

  const volumePlot = ctx.addPlot({
    title: { en: 'Volume drift (V − V0)/V0 (GPU reduction)', fr: 'Dérive du volume (V − V0)/V0 (réduction GPU)' },
    xLabel: 't [s]',
    yLabel: 'ΔV/V0',
    mode: 'time',
    window: 600,
    series: [{ label: 'volume', color: '#5fb3ff' }],
  });
  const cflPlot = ctx.addPlot({
    title: { en: 'CFL number Δt·(|v|max + √(a·hmax))/dx', fr: 'Nombre CFL Δt·(|v|max + √(a·hmax))/dx' },
    xLabel: 't [s]',
    yLabel: 'CFL',
    mode: 'time',
    window: 600,
    series: [
      { label: 'CFL', color: '#f5c542' },
      { label: 'C', color: '#ffffff', dash: [5, 4] },
    ],
  });
  const table = document.createElement('table');
  ctx.info.appendChild(table);

  function gridSize(): number {
    const want = num('grid');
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

  function build(nx: number, ny: number, dx: number, fields: Partial<Fields>, params: SimParams) {
    field?.destroy();
    sim?.destroy();
    sim = new WaterSim(device, nx, ny, dx, params);
    sim.upload(fields);
    field = ctx.renderer.createHeightField({
      nx,
      ny,
      dx,
      ground: sim.buffers.g,
      depth: sim.buffers.eta,
      origin: [-(nx - 1) * dx * 0.5, -(ny - 1) * dx * 0.5],
      heightRange: [0, 1.6],
      deepDepth: 1.2,
    });
    time = 0;
    steps = 0;
    lastStats = null;
    surface = null;
    volumePlot.clear();
    cflPlot.clear();
    v0 = 0;
    for (let k = 0; k < nx * ny; k++) v0 += fields.eta ? fields.eta[k]! : 0;
    v0 *= dx * dx;
    const cam = ctx.renderer.camera;
    cam.pitch = 0.75;
    cam.yaw = 0.5;
    cam.fit([0, 0.3, 0], 0.62 * Math.max(nx, ny) * dx); // the whole basin in view

    void pollStats();
  }

  function loadPreset() {
    scenarioMode = false;
    const n = gridSize();
    const preset = (PRESETS.includes(P.preset as Preset) ? P.preset : 'drop') as Preset;
    build(n, n, SIDE / n, presetFields(preset, n), simParams());
  }

  async function pollStats(): Promise<Stats | null> {
    if (statsPending) return lastStats;
    statsPending = true;
    const mine = sim;
    try {
      const s = await mine.readStats();
      if (mine !== sim) return lastStats; // rebuilt meanwhile
      lastStats = s;
      if (v0 === 0) v0 = s.volume;
      volumePlot.push(time, [v0 > 0 ? s.volume / v0 - 1 : 0]);
      cflPlot.push(time, [s.cfl, num('cfl')]);
      checkExplosion(s);
      return s;
    } finally {
      statsPending = false;
    }
  }

  function checkExplosion(s: Stats) {
    if (s.nonFinite > 0 || s.vmax > V_RUNAWAY || s.hmax > H_RUNAWAY) {
      const what =
        s.nonFinite > 0
          ? `${s.nonFinite} non-finite values (NaN or inf)`
          : `|v|max = ${s.vmax.toPrecision(3)} m/s, hmax = ${s.hmax.toPrecision(3)} m`;
      ctx.explode({
        en: `The water state blew up (${what}) at t = ${time.toFixed(3)} s. The step is too large for the waves (CFL = ${s.cfl.toFixed(2)}; keep it below about 1, or switch auto dt on), or the slides scheme lost positivity on dry terrain. Reset to start again.`,
        fr: `L’état de l’eau a divergé (${what}) à t = ${time.toFixed(3)} s. Le pas est trop grand pour les ondes (CFL = ${s.cfl.toFixed(2)} ; restez sous 1 environ, ou activez le dt auto), ou le schéma des diapos a perdu la positivité sur terrain sec. Réinitialisez.`,
      });
    }
  }

  function readouts() {
    const s = lastStats;
    const L = ctx.lang();
    const fr = L === 'fr';
    const bytes = WaterSim.bytesPerCellStep(sim.simParams.scheme, sim.simParams.autoDt);
    const row = (k: string, v: string) => `<tr><td>${k}</td><td>${v}</td></tr>`;
    table.innerHTML =
      row(
        fr ? 'grille' : 'grid',
        `${sim.nx} × ${sim.ny}, dx = ${sim.dx.toPrecision(3)} m${scenarioMode ? (fr ? ' (scénario)' : ' (scenario)') : ''}`,
      ) +
      row(fr ? 'limite de l’adaptateur' : 'adapter limit', `${limit.n}² (${limit.why})`) +
      (s
        ? row(
            'volume',
            `${s.volume.toPrecision(7)} m³ (${v0 > 0 ? ((s.volume / v0 - 1) * 100).toExponential(2) : '0'} %)`,
          ) +
          row('|v|max', `${s.vmax.toPrecision(4)} m/s`) +
          row(fr ? 'profondeur max' : 'max depth', `${s.hmax.toPrecision(4)} m`) +
          row('CFL', s.cfl.toFixed(3)) +
          row(
            'dt',
            `${(sim.simParams.autoDt ? s.dtAuto : num('dt')).toPrecision(3)} s${sim.simParams.autoDt ? ' (auto)' : ''}`,
          )
        : '') +
      row(fr ? 'octets/cellule/pas' : 'bytes/cell/step', `${bytes}`) +
      row(fr ? 'pas GPU' : 'GPU step', `${gpuMsPerStep.toPrecision(3)} ms`);
  }

  // --- brush: Ctrl + drag, picking ray marched onto the height field ----------------------
  const canvas = ctx.canvas;
  let brushing = false;
  async function refreshSurface() {
    const f = await sim.read();
    surface = { g: f.g, eta: f.eta };
  }
  /** Grid-frame point (m) under the cursor, or null when the ray misses the basin. */
  function pick(e: PointerEvent): [number, number] | null {
    const { origin, dir } = ctx.renderer.pickRay(e.clientX, e.clientY);
    const { nx, ny, dx } = sim;
    const x0 = -(nx - 1) * dx * 0.5;
    const z0 = -(ny - 1) * dx * 0.5;
    const heightAt = (x: number, z: number): number | null => {
      const i = Math.round((x - x0) / dx);
      const j = Math.round((z - z0) / dx);
      if (i < 0 || j < 0 || i >= nx || j >= ny) return null;
      const k = j * nx + i;
      return surface ? surface.g[k]! + surface.eta[k]! : 0;
    };
    const stepLen = dx * 0.5;
    const far = 4 * SIDE + 50;
    for (let t = 0; t < far; t += stepLen) {
      const x = origin[0] + t * dir[0];
      const y = origin[1] + t * dir[1];
      const z = origin[2] + t * dir[2];
      const h = heightAt(x, z);
      if (h !== null && y <= h) return [x - x0 + 0.5 * dx, z - z0 + 0.5 * dx];
    }
    return null;
  }
  function dab(e: PointerEvent) {
    const p = pick(e);
    if (!p) return; // outside the grid: ignored
    const tool = P.brush;
    const amount = num('brush_amount') * (tool === 'lower' ? -1 : 1);
    sim.brush(tool === 'water' ? 0 : 1, p[0], p[1], num('brush_radius'), amount);
    void refreshSurface();
  }
  const stopDrag = pointerDrag(canvas, ctx.renderer.camera, {
    start(e) {
      if (!e.ctrlKey) return false;
      brushing = true;
      void refreshSurface().then(() => brushing && dab(e));
      return true;
    },
    move: (e) => dab(e),
    end() {
      brushing = false;
    },
    capture: false,
  });

  loadPreset();

  function stepN(n: number) {
    // While playing, never queue more GPU work than about one frame's worth; steps asked for
    // through the API (paused) are always taken exactly.
    if (window.pantin?.playing?.()) n = Math.min(n, Math.max(1, Math.floor(16 / gpuMsPerStep)));
    const t0 = performance.now();
    sim.step(n);
    pending++;
    void device.queue.onSubmittedWorkDone().then(() => {
      pending--;
      gpuMsPerStep = 0.8 * gpuMsPerStep + (0.2 * (performance.now() - t0)) / n;
    });
    const dtUsed = sim.simParams.autoDt ? (lastStats?.dtAuto ?? num('dt')) : num('dt');
    time += n * dtUsed;
    steps += n;
  }

  let frames = 0;
  const inst: DemoInstance = {
    // While the GPU is behind, ask the shell for no steps this frame.
    dt: () => (pending > 1 ? Infinity : sim.simParams.autoDt ? (lastStats?.dtAuto ?? num('dt')) : num('dt')),
    step(n) {
      stepN(n);
    },
    reset() {
      loadPreset();
    },
    paramChanged(key: string, _v: ParamValue) {
      if (['scheme', 'boundary', 'auto_dt', 'dt', 'cfl', 'gravity', 'damping'].includes(key))
        sim.setParams(simParams());
      else if (key === 'grid' || key === 'preset') loadPreset();
      readouts();
    },
    frame() {
      if (++frames % 2 === 0) void pollStats();
      if (frames % 15 === 0) readouts();
    },
    render() {
      if (field && drawField) ctx.renderer.heightField(field);
    },
    time: () => time,
    getState(): DemoState {
      const s = lastStats;
      return {
        nx: sim.nx,
        ny: sim.ny,
        dx: sim.dx,
        t: time,
        steps,
        volume: s?.volume ?? NaN,
        vmax: s?.vmax ?? NaN,
        hmax: s?.hmax ?? NaN,
        hmin: s?.hmin ?? NaN,
        cfl: s?.cfl ?? NaN,
        dt_auto: s?.dtAuto ?? NaN,
        non_finite: s?.nonFinite ?? NaN,
        max_grid: limit.n,
      };
    },
    setState(s) {
      const fields: Partial<Record<FieldName, ArrayLike<number>>> = {};
      for (const [k, v] of Object.entries(s)) {
        if (!FIELD_NAMES.includes(k as FieldName))
          throw new Error(`setState: unknown key ${k} (expected eta, g, v1, v2)`);
        if (typeof v === 'number')
          throw new Error(`setState: ${k} must be an array of ${fieldLength(k as FieldName, sim.nx, sim.ny)} values`);
        fields[k as FieldName] = v;
      }
      sim.upload(fields);
      surface = null;
      void pollStats();
    },
    actions: {
      /** All four fields, read back from the GPU: { eta, g, v1, v2 } as plain arrays. */
      fields: async () => {
        const f = await sim.read();
        return {
          nx: sim.nx,
          ny: sim.ny,
          eta: Array.from(f.eta),
          g: Array.from(f.g),
          v1: Array.from(f.v1),
          v2: Array.from(f.v2),
        };
      },
      /** The GPU reductions of the current state. */
      stats: async () => {
        const s = await sim.readStats();
        lastStats = s;
        return s;
      },
      /** Any grid and fields (README "Scenario files"): the browser runner of the format. */
      loadScenario: (raw: unknown) => {
        const s = raw as ScenarioInput;
        if (!s || typeof s !== 'object' || !s.fields)
          throw new Error('loadScenario: expected { nx, ny, dx, dt, fields: { eta, g?, v1?, v2? }, ... }');
        for (const k of ['nx', 'ny'] as const) {
          if (!Number.isInteger(s[k]) || s[k] < 2)
            throw new Error(`loadScenario: ${k} = ${String(s[k])} must be an integer ≥ 2`);
          if (s[k] > limit.n)
            throw new Error(`loadScenario: ${k} = ${s[k]} exceeds this adapter (${limit.why}, at most ${limit.n})`);
        }
        for (const k of ['dx', 'dt'] as const)
          if (!(Number(s[k]) > 0)) throw new Error(`loadScenario: ${k} = ${String(s[k])} must be > 0`);
        // a scenario without a scheme is the slides' one, as the native runner and the oracle read it
        const scheme =
          s.scheme === 'slides' || s.scheme === 'course' || s.scheme === 0 || s.scheme === undefined
            ? 0
            : s.scheme === 'conservative' || s.scheme === 1
              ? 1
              : -1;
        if (scheme < 0) throw new Error(`loadScenario: scheme = ${String(s.scheme)} is not slides or conservative`);
        const boundary = s.boundary === undefined || s.boundary === 'walls' ? 0 : s.boundary === 'open' ? 1 : -1;
        if (boundary < 0) throw new Error(`loadScenario: boundary = ${String(s.boundary)} is not walls or open`);
        if (!s.fields.eta) throw new Error('loadScenario: fields.eta is missing (the depth field is required)');
        const params: SimParams = {
          scheme,
          boundary,
          autoDt: Boolean(s.auto_dt),
          dt: Number(s.dt),
          a: s.gravity ?? 9.81,
          damping: s.damping ?? 0,
          cfl: s.cfl ?? 0.5,
        };
        const zeros = (name: FieldName) => new Float32Array(fieldLength(name, s.nx, s.ny));
        const fields = {
          eta: s.fields.eta,
          g: s.fields.g ?? zeros('g'),
          v1: s.fields.v1 ?? zeros('v1'),
          v2: s.fields.v2 ?? zeros('v2'),
        };
        build(s.nx, s.ny, Number(s.dx), zeros('eta') as Partial<Fields>, params);
        try {
          sim.upload(fields);
        } catch (e) {
          loadPreset();
          throw new Error(String(e).replace('setState', 'loadScenario'));
        }
        scenarioMode = true;
        v0 = 0;
        void pollStats();
        return { nx: sim.nx, ny: sim.ny };
      },
      /** Brush in grid coordinates (m): mode 'water' | 'raise' | 'lower'. */
      brush: (mode: unknown, x: unknown, y: unknown, r: unknown, amount: unknown) => {
        const m = String(mode);
        if (!['water', 'raise', 'lower'].includes(m)) throw new Error(`brush: mode ${m} is not water, raise or lower`);
        sim.brush(m === 'water' ? 0 : 1, Number(x), Number(y), Number(r), Number(amount) * (m === 'lower' ? -1 : 1));
        return true;
      },
      limits: () => ({ maxGrid: limit.n, why: limit.why }),
      /** The drawn mesh: grid points per drawn cell and vertices per pass (renderer.ts MAX_DRAWN_CELLS). */
      drawn: () => ({ stride: field?.stride ?? 0, vertices: field?.vertexCount ?? 0 }),
      /** Draw the height field (true, default) or not (benchmarks). */
      draw: (on: unknown) => {
        drawField = Boolean(on);
        return drawField;
      },
      /** Benchmark: n steps submitted at once, timed until the GPU is done (s per step). */
      timeSteps: async (n: unknown) => {
        const k = Math.max(1, Math.floor(Number(n)));
        await device.queue.onSubmittedWorkDone();
        const t0 = performance.now();
        sim.step(k);
        await device.queue.onSubmittedWorkDone();
        steps += k;
        return (performance.now() - t0) / 1000 / k;
      },
      /** Benchmark: copy.wgsl bandwidth (bytes/s, read + write) for `bytes` bytes. */
      copyBandwidth: (bytes: unknown) => copyBandwidth(device, Number(bytes)),
      bytesPerCellStep: () => WaterSim.bytesPerCellStep(sim.simParams.scheme, sim.simParams.autoDt),
      /** Wait until the GPU has finished all submitted work. */
      sync: async () => {
        await device.queue.onSubmittedWorkDone();
        return steps;
      },
    },
    dispose() {
      stopDrag();
      field?.destroy();
      sim.destroy();
    },
  };
  readouts();
  return inst;
}
