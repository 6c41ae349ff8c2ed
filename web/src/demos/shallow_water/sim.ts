// Browser side of the shallow-water solver: dispatches water.wgsl and stats.wgsl (the same files
// that naga validates, that `pantin shallow_water` runs natively and whose OpenCL twins in
// kernels-cl/shallow_water/ are the oracle). The state lives in GPU storage buffers only. What
// the kernels take (the uniform's fields, the bindings) and which passes make a step come from
// kernels.json, which the native runner and the oracle's host read too.
import waterSrc from './water.wgsl?raw';
import statsSrc from './stats.wgsl?raw';
import copySrc from './copy.wgsl?raw';
import kernelsJson from './kernels.json';
import type { StepTiming } from './pacing';

export type FieldName = 'eta' | 'g' | 'v1' | 'v2';
export const FIELD_NAMES: FieldName[] = ['eta', 'g', 'v1', 'v2'];

export interface Fields {
  eta: Float32Array;
  g: Float32Array;
  v1: Float32Array;
  v2: Float32Array;
}

export interface SimParams {
  /** 0 slides, 1 conservative */
  scheme: number;
  /** 0 walls (reflecting), 1 open (absorbing, water.wgsl open_face) */
  boundary: number;
  autoDt: boolean;
  /** time step, or the largest one with autoDt (s) */
  dt: number;
  /** gravity a (m/s²) */
  a: number;
  /** velocity damping (1/s) */
  damping: number;
  /** Courant number C of the auto dt */
  cfl: number;
}

/** kernels.json: the interface of water.wgsl and stats.wgsl (see its "about"). */
interface KernelEntry {
  name: string;
  /** 'grid' | 'records' | 'one' (kernels.json "about") */
  dispatch: string;
  workgroup_size: number[];
  rows: number;
  reads: string[];
  writes: string[];
  bytes_per_cell: number;
}
interface KernelModule {
  file: string;
  bindings: { name: string; kind: string; grid?: boolean }[];
  constants: { name: string; value: number }[];
  entries: KernelEntry[];
}
interface KernelInterface {
  params: { struct: string; bytes: number; fields: { name: string; type: string }[] };
  modules: { water: KernelModule; stats: KernelModule };
  schemes: { name: string; passes: string[] }[];
  auto_dt: { passes: string[] };
  stats: { values: { name: string }[] };
}
const KERNELS: KernelInterface = kernelsJson;

/** The entry points of both files by name. */
const ENTRIES = new Map([...KERNELS.modules.water.entries, ...KERNELS.modules.stats.entries].map((e) => [e.name, e]));

function entryOf(name: string): KernelEntry {
  const e = ENTRIES.get(name);
  if (!e) throw new Error(`kernels.json has no entry point ${name}`);
  return e;
}

function constantOf(m: KernelModule, name: string): number {
  const c = m.constants.find((x) => x.name === name);
  if (!c) throw new Error(`kernels.json: ${m.file} has no constant ${name}`);
  return c.value;
}

/** MAXT of stats.wgsl: the most threads (and partial records of REC values) of stats_partial. */
const STATS_MAX_THREADS = constantOf(KERNELS.modules.stats, 'MAXT');
const STATS_RECORD = constantOf(KERNELS.modules.stats, 'REC');

/**
 * The uniform block Params from name → value: walks the fields of kernels.json in order and
 * writes each value at its offset (4 bytes each, little-endian). Every field needs a value and
 * every value a field.
 */
export function packParams(values: Readonly<Record<string, number>>, out?: ArrayBuffer): ArrayBuffer {
  const { struct, bytes, fields } = KERNELS.params;
  const buf = out ?? new ArrayBuffer(bytes);
  if (4 * fields.length !== bytes || buf.byteLength !== bytes)
    throw new Error(
      `${struct}: ${fields.length} fields of 4 bytes in ${buf.byteLength} bytes, kernels.json says ${bytes}`,
    );
  const view = new DataView(buf);
  fields.forEach((f, k) => {
    const v = values[f.name];
    if (v === undefined) throw new Error(`${struct}.${f.name}: no value`);
    if (f.type === 'u32') view.setUint32(4 * k, v, true);
    else if (f.type === 'f32') view.setFloat32(4 * k, v, true);
    else throw new Error(`${struct}.${f.name}: unknown type ${f.type}`);
  });
  for (const name of Object.keys(values))
    if (!fields.some((f) => f.name === name)) throw new Error(`${struct} has no field ${name} in kernels.json`);
  return buf;
}

/** The values of stats.wgsl (kernels.json's stats.values). */
export interface Stats {
  volume: number;
  vmax: number;
  hmax: number;
  cfl: number;
  dtAuto: number;
  nonFinite: number;
  hmin: number;
  /** Simulated time (s) that the kernels keep: each step's last pass adds its dt. */
  time: number;
}

/** Index of a value in the stats buffer (kernels.json's stats.values). */
function statIndex(name: string): number {
  const k = KERNELS.stats.values.findIndex((v) => v.name === name);
  if (k < 0) throw new Error(`kernels.json: stats has no value ${name}`);
  return k;
}

/** Number of values of each field on an nx × ny grid. */
export function fieldLength(name: FieldName, nx: number, ny: number): number {
  return name === 'v1' ? (nx + 1) * ny : name === 'v2' ? nx * (ny + 1) : nx * ny;
}

/** The smallest workgroup side of the grid kernels (16: they run in 16 × 16 workgroups). */
const GRID_WG = Math.min(
  ...KERNELS.modules.water.entries.filter((e) => e.dispatch === 'grid').flatMap((e) => e.workgroup_size.slice(0, 2)),
);

/** Largest square grid side (cells) that the device's limits allow, and why. */
export function maxGrid(limits: GPUSupportedLimits): { n: number; why: string } {
  const byBinding = Math.floor(Math.sqrt(limits.maxStorageBufferBindingSize / 4)) - 1;
  const byBuffer = Math.floor(Math.sqrt(limits.maxBufferSize / 4)) - 1;
  const byGroups = limits.maxComputeWorkgroupsPerDimension * GRID_WG - 1;
  const n = Math.min(byBinding, byBuffer, byGroups);
  const why =
    n === byBinding
      ? `maxStorageBufferBindingSize = ${limits.maxStorageBufferBindingSize} bytes`
      : n === byBuffer
        ? `maxBufferSize = ${limits.maxBufferSize} bytes`
        : `maxComputeWorkgroupsPerDimension = ${limits.maxComputeWorkgroupsPerDimension}`;
  return { n, why };
}

/** The passes of a step of scheme `scheme` (SimParams.scheme; the first scheme's if unknown). */
function stepPasses(scheme: number): readonly string[] {
  return (KERNELS.schemes[scheme] ?? KERNELS.schemes[0]!).passes;
}

/** The bind group layout entry of each binding of a file, in binding order. */
function layoutEntries(m: KernelModule): GPUBindGroupLayoutEntry[] {
  return m.bindings.map((b, binding) => {
    if (b.kind !== 'uniform' && b.kind !== 'storage' && b.kind !== 'read-only-storage')
      throw new Error(`kernels.json: ${m.file} binding ${b.name} of unknown kind ${b.kind}`);
    return { binding, visibility: GPUShaderStage.COMPUTE, buffer: { type: b.kind } };
  });
}

export class WaterSim {
  readonly nx: number;
  readonly ny: number;
  readonly dx: number;
  readonly buffers: Record<FieldName | 'eta2' | 'v1b' | 'v2b', GPUBuffer>;
  private readonly device: GPUDevice;
  private readonly uniform: GPUBuffer;
  private readonly stats: GPUBuffer;
  private readonly partial: GPUBuffer;
  /** Every entry point of water.wgsl and stats.wgsl with its pipeline and its file's bind group. */
  private readonly kernels = new Map<
    string,
    { entry: KernelEntry; pipeline: GPUComputePipeline; group: GPUBindGroup }
  >();
  private readonly params = new ArrayBuffer(KERNELS.params.bytes);
  private p: SimParams;
  /** Changes of the state other than steps (uploads, brush strokes): a read-back older than
   * the last one is out of date. */
  edits = 0;

  constructor(device: GPUDevice, nx: number, ny: number, dx: number, p: SimParams) {
    if (!Number.isInteger(nx) || !Number.isInteger(ny) || nx < 2 || ny < 2)
      throw new Error(`grid ${nx}×${ny}: need integers ≥ 2`);
    if (!(dx > 0)) throw new Error(`dx = ${dx}: must be > 0`);
    this.device = device;
    this.nx = nx;
    this.ny = ny;
    this.dx = dx;
    this.p = { ...p };
    const S = GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC | GPUBufferUsage.COPY_DST;
    const mk = (label: string, n: number) => device.createBuffer({ label, size: 4 * Math.max(4, n), usage: S });
    const L = (f: FieldName) => fieldLength(f, nx, ny);
    this.buffers = {
      g: mk('g', L('g')),
      eta: mk('eta', L('eta')),
      v1: mk('v1', L('v1')),
      v2: mk('v2', L('v2')),
      eta2: mk('eta2', L('eta')),
      v1b: mk('v1b', L('v1')),
      v2b: mk('v2b', L('v2')),
    };
    this.uniform = device.createBuffer({
      label: 'water params',
      size: KERNELS.params.bytes,
      usage: GPUBufferUsage.UNIFORM | GPUBufferUsage.COPY_DST,
    });
    this.stats = mk('stats', KERNELS.stats.values.length);
    this.partial = mk('partial', STATS_MAX_THREADS * STATS_RECORD);

    // The buffer of each binding name (kernels.json names the bindings of each file).
    const named: Record<string, GPUBuffer> = {
      P: this.uniform,
      ...this.buffers,
      stats: this.stats,
      partial: this.partial,
    };
    const sources: Record<keyof KernelInterface['modules'], string> = { water: waterSrc, stats: statsSrc };
    for (const [key, m] of Object.entries(KERNELS.modules) as [keyof KernelInterface['modules'], KernelModule][]) {
      // Explicit layouts: every entry point of a file takes the same bind group.
      const layout = device.createBindGroupLayout({ label: m.file, entries: layoutEntries(m) });
      const module = device.createShaderModule({ code: sources[key], label: m.file });
      const pl = device.createPipelineLayout({ bindGroupLayouts: [layout] });
      const group = device.createBindGroup({
        layout,
        entries: m.bindings.map((bd, binding) => {
          const buffer = named[bd.name];
          if (!buffer) throw new Error(`kernels.json: no buffer for ${m.file} binding ${bd.name}`);
          return { binding, resource: { buffer } };
        }),
      });
      for (const entry of m.entries) {
        const pipeline = device.createComputePipeline({
          label: entry.name,
          layout: pl,
          compute: { module, entryPoint: entry.name },
        });
        this.kernels.set(entry.name, { entry, pipeline, group });
      }
    }
    this.writeParams();
  }

  /**
   * Bytes moved per cell per step, counted from the kernels: the bytes_per_cell of the scheme's
   * passes, and of the auto dt passes with autoDt, in kernels.json (as core-rs shallow_water::runner).
   */
  static bytesPerCellStep(scheme: number, autoDt: boolean): number {
    const passes = [...stepPasses(scheme), ...(autoDt ? KERNELS.auto_dt.passes : [])];
    return passes.reduce((sum, name) => sum + entryOf(name).bytes_per_cell, 0);
  }

  setParams(p: Partial<SimParams>): void {
    Object.assign(this.p, p);
    this.writeParams();
  }

  get simParams(): SimParams {
    return { ...this.p };
  }

  private writeParams(brush?: { mode: number; x: number; y: number; r: number; amount: number }, level = 0): void {
    packParams(
      {
        nx: this.nx,
        ny: this.ny,
        scheme: this.p.scheme,
        auto_dt: this.p.autoDt ? 1 : 0,
        dx: this.dx,
        dt: this.p.dt,
        a: this.p.a,
        damping: this.p.damping,
        cfl: this.p.cfl,
        level,
        brush_mode: brush?.mode ?? 0,
        boundary: this.p.boundary,
        brush_x: brush?.x ?? 0,
        brush_y: brush?.y ?? 0,
        brush_r: brush?.r ?? 1,
        brush_amount: brush?.amount ?? 0,
      },
      this.params,
    );
    this.device.queue.writeBuffer(this.uniform, 0, this.params);
  }

  /** Uploads fields (each of its exact length; the message names a wrong one). */
  upload(fields: Partial<Record<FieldName, ArrayLike<number>>>): void {
    for (const name of FIELD_NAMES) {
      const a = fields[name];
      if (a === undefined) continue;
      const n = fieldLength(name, this.nx, this.ny);
      if (a.length !== n)
        throw new Error(`setState: ${name} has ${a.length} values, expected ${n} for a ${this.nx}×${this.ny} grid`);
      const data = Float32Array.from(a);
      for (let k = 0; k < n; k++) {
        if (!Number.isFinite(data[k]!)) throw new Error(`setState: ${name}[${k}] = ${data[k]} is not finite`);
        if (name === 'eta' && data[k]! < 0) throw new Error(`setState: eta[${k}] = ${data[k]} is a negative depth`);
      }
      this.device.queue.writeBuffer(this.buffers[name], 0, data);
    }
    this.edits++;
  }

  /** Records one dispatch of entry point `name` (its workgroups as kernels.json's dispatch says). */
  private encode(pass: GPUComputePassEncoder, name: string): void {
    const k = this.kernels.get(name);
    if (!k) throw new Error(`kernels.json has no entry point ${name}`);
    pass.setPipeline(k.pipeline);
    pass.setBindGroup(0, k.group);
    const [x = 1, y = 1] = k.entry.workgroup_size;
    if (k.entry.dispatch === 'grid') {
      pass.dispatchWorkgroups(Math.ceil((this.nx + 1) / x), Math.ceil((this.ny + 1) / (y * k.entry.rows)));
    } else if (k.entry.dispatch === 'records') {
      // threads() of stats.wgsl: one per value, at most STATS_MAX_THREADS, in groups of x
      const n = Math.max((this.nx + 1) * this.ny, this.nx * (this.ny + 1));
      pass.dispatchWorkgroups(Math.min(STATS_MAX_THREADS, Math.ceil(n / x) * x) / x);
    } else if (k.entry.dispatch === 'one') {
      pass.dispatchWorkgroups(1);
    } else {
      throw new Error(`kernels.json: ${name} has an unknown dispatch ${k.entry.dispatch}`);
    }
  }

  /** The reductions of stats.wgsl (the auto dt passes). */
  private statsPasses(pass: GPUComputePassEncoder): void {
    for (const e of KERNELS.auto_dt.passes) this.encode(pass, e);
  }

  /** Records n steps in one compute pass and submits them; with `timing`, the pass writes its
   * timestamps and the submission resolves them (pacing.ts). */
  step(n: number, timing?: StepTiming): void {
    if (n <= 0) return;
    const enc = this.device.createCommandEncoder({ label: 'water step' });
    const pass = enc.beginComputePass(timing ? { timestampWrites: timing.writes } : undefined);
    const passes = stepPasses(this.p.scheme);
    for (let k = 0; k < n; k++) {
      if (this.p.autoDt) this.statsPasses(pass);
      for (const e of passes) this.encode(pass, e);
    }
    pass.end();
    timing?.resolve(enc);
    this.device.queue.submit([enc.finish()]);
  }

  /** Still water up to `level` (m) over the current ground, v = 0. */
  init(level: number): void {
    this.writeParams(undefined, level);
    this.single('init');
    this.writeParams();
  }

  /** Adds amount·max(0, 1 − d²/r²) around (x, y) (m, grid frame) to η (mode 0) or g (mode 1). */
  brush(mode: number, x: number, y: number, r: number, amount: number): void {
    if (!(r > 0) || ![x, y, amount].every(Number.isFinite) || (mode !== 0 && mode !== 1)) {
      throw new Error(
        `brush: mode ${mode}, (${x}, ${y}), r ${r}, amount ${amount}: need mode 0|1, r > 0, finite values`,
      );
    }
    this.writeParams({ mode, x, y, r, amount });
    this.single('brush');
    this.writeParams();
    this.edits++;
  }

  private single(e: string): void {
    const enc = this.device.createCommandEncoder();
    const pass = enc.beginComputePass();
    this.encode(pass, e);
    pass.end();
    this.device.queue.submit([enc.finish()]);
  }

  private async readBuffers(list: GPUBuffer[]): Promise<Float32Array[]> {
    const total = list.reduce((s, b) => s + b.size, 0);
    const staging = this.device.createBuffer({ size: total, usage: GPUBufferUsage.MAP_READ | GPUBufferUsage.COPY_DST });
    const enc = this.device.createCommandEncoder();
    let off = 0;
    for (const b of list) {
      enc.copyBufferToBuffer(b, 0, staging, off, b.size);
      off += b.size;
    }
    this.device.queue.submit([enc.finish()]);
    await staging.mapAsync(GPUMapMode.READ);
    const all = new Float32Array(staging.getMappedRange().slice(0));
    staging.unmap();
    staging.destroy();
    const out: Float32Array[] = [];
    off = 0;
    for (const b of list) {
      out.push(all.subarray(off / 4, (off + b.size) / 4));
      off += b.size;
    }
    return out;
  }

  /** Reads the four fields back. */
  async read(): Promise<Fields> {
    const b = this.buffers;
    const [eta, g, v1, v2] = await this.readBuffers([b.eta, b.g, b.v1, b.v2]);
    const cut = (a: Float32Array, name: FieldName) => a.slice(0, fieldLength(name, this.nx, this.ny));
    return { eta: cut(eta!, 'eta'), g: cut(g!, 'g'), v1: cut(v1!, 'v1'), v2: cut(v2!, 'v2') };
  }

  /** The four fields and the kernels' clock (s), read back together (the page's copy for a
   * restart after a device loss). */
  async readSnapshot(): Promise<{ fields: Fields; time: number }> {
    const b = this.buffers;
    const [eta, g, v1, v2, stats] = await this.readBuffers([b.eta, b.g, b.v1, b.v2, this.stats]);
    const cut = (a: Float32Array, name: FieldName) => a.slice(0, fieldLength(name, this.nx, this.ny));
    return {
      fields: { eta: cut(eta!, 'eta'), g: cut(g!, 'g'), v1: cut(v1!, 'v1'), v2: cut(v2!, 'v2') },
      time: stats![statIndex('time')]!,
    };
  }

  /** Sets the kernels' clock (s): a state restored at the time it was read. */
  setClock(t: number): void {
    this.device.queue.writeBuffer(this.stats, 4 * statIndex('time'), new Float32Array([t]));
  }

  /** Row j of η (nx values along x) and the kernels' clock (s), read back together: the
   * depth of that row at that simulated time. */
  async readCut(j: number): Promise<{ eta: Float32Array; time: number }> {
    const row = this.nx * 4;
    const staging = this.device.createBuffer({
      size: row + 4,
      usage: GPUBufferUsage.MAP_READ | GPUBufferUsage.COPY_DST,
    });
    const enc = this.device.createCommandEncoder();
    enc.copyBufferToBuffer(this.buffers.eta, j * row, staging, 0, row);
    enc.copyBufferToBuffer(this.stats, 4 * statIndex('time'), staging, row, 4);
    this.device.queue.submit([enc.finish()]);
    await staging.mapAsync(GPUMapMode.READ);
    const all = new Float32Array(staging.getMappedRange().slice(0));
    staging.unmap();
    staging.destroy();
    return { eta: all.subarray(0, this.nx), time: all[this.nx]! };
  }

  /** Runs the GPU reductions on the current state and reads them. */
  async readStats(): Promise<Stats> {
    const enc = this.device.createCommandEncoder();
    const pass = enc.beginComputePass();
    this.statsPasses(pass);
    pass.end();
    this.device.queue.submit([enc.finish()]);
    const [s] = await this.readBuffers([this.stats]);
    const at = (name: string) => s![statIndex(name)]!;
    return {
      volume: at('volume'),
      vmax: at('vmax'),
      hmax: at('hmax'),
      cfl: at('cfl'),
      dtAuto: at('dt_auto'),
      nonFinite: at('non_finite'),
      hmin: at('hmin'),
      time: at('time'),
    };
  }

  destroy(): void {
    for (const b of Object.values(this.buffers)) b.destroy();
    this.uniform.destroy();
    this.stats.destroy();
    this.partial.destroy();
  }
}

/** Read + write bandwidth (bytes/s) of copy.wgsl moving `bytes` bytes, best of `reps` runs. */
export async function copyBandwidth(device: GPUDevice, bytes: number, reps = 5): Promise<number> {
  const n = Math.max(1, Math.floor(bytes / 16));
  const S = GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_DST;
  const src = device.createBuffer({ size: 16 * n, usage: S });
  const dst = device.createBuffer({ size: 16 * n, usage: S });
  const pipe = device.createComputePipeline({
    layout: 'auto',
    compute: { module: device.createShaderModule({ code: copySrc }), entryPoint: 'copy' },
  });
  const group = device.createBindGroup({
    layout: pipe.getBindGroupLayout(0),
    entries: [src, dst].map((buffer, binding) => ({ binding, resource: { buffer } })),
  });
  const groups = Math.ceil(n / 256);
  const gx = Math.min(groups, 65535);
  const gy = Math.ceil(groups / gx);
  const run = async (times: number) => {
    const enc = device.createCommandEncoder();
    const pass = enc.beginComputePass();
    pass.setPipeline(pipe);
    pass.setBindGroup(0, group);
    for (let k = 0; k < times; k++) pass.dispatchWorkgroups(gx, gy);
    pass.end();
    const t0 = performance.now();
    device.queue.submit([enc.finish()]);
    await device.queue.onSubmittedWorkDone();
    return (performance.now() - t0) / 1000 / times;
  };
  await run(1);
  let best = Infinity;
  for (let r = 0; r < reps; r++) best = Math.min(best, await run(4));
  src.destroy();
  dst.destroy();
  return (2 * 16 * n) / best;
}
