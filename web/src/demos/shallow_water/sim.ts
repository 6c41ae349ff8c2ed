// Browser side of the shallow-water solver: dispatches water.wgsl and stats.wgsl (the same files
// that naga validates, that `pantin shallow_water` runs natively and whose OpenCL twins in
// kernels-cl/shallow_water/ are the oracle). The state lives in GPU storage buffers only.
import waterSrc from './water.wgsl?raw';
import statsSrc from './stats.wgsl?raw';
import copySrc from './copy.wgsl?raw';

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

/** MAXT of stats.wgsl: the most threads (and partial records of 5 values) of stats_partial. */
const STATS_MAX_THREADS = 16384;
/** The 8 values of stats.wgsl. */
export interface Stats {
  volume: number;
  vmax: number;
  hmax: number;
  cfl: number;
  dtAuto: number;
  nonFinite: number;
  hmin: number;
}

/** Number of values of each field on an nx × ny grid. */
export function fieldLength(name: FieldName, nx: number, ny: number): number {
  return name === 'v1' ? (nx + 1) * ny : name === 'v2' ? nx * (ny + 1) : nx * ny;
}

/** Largest square grid side (cells) that the device's limits allow, and why. */
export function maxGrid(limits: GPUSupportedLimits): { n: number; why: string } {
  const byBinding = Math.floor(Math.sqrt(limits.maxStorageBufferBindingSize / 4)) - 1;
  const byBuffer = Math.floor(Math.sqrt(limits.maxBufferSize / 4)) - 1;
  const byGroups = limits.maxComputeWorkgroupsPerDimension * Math.min(WG_X, WG_Y) - 1;
  const n = Math.min(byBinding, byBuffer, byGroups);
  const why =
    n === byBinding
      ? `maxStorageBufferBindingSize = ${limits.maxStorageBufferBindingSize} bytes`
      : n === byBuffer
        ? `maxBufferSize = ${limits.maxBufferSize} bytes`
        : `maxComputeWorkgroupsPerDimension = ${limits.maxComputeWorkgroupsPerDimension}`;
  return { n, why };
}

const WATER_ENTRIES = [
  'init',
  'advect_slides',
  'height_velocity_slides',
  'advect_conservative',
  'height_conservative',
  'velocity_conservative',
  'brush',
] as const;
type WaterEntry = (typeof WATER_ENTRIES)[number];
/** The passes of a step of each scheme (water.wgsl), indexed by SimParams.scheme. */
const STEP_PASSES: readonly (readonly WaterEntry[])[] = [
  ['advect_slides', 'height_velocity_slides'],
  ['advect_conservative', 'height_conservative', 'velocity_conservative'],
];
/** Workgroup of the grid kernels (WG_X × WG_Y in water.wgsl). */
export const WG_X = 16;
export const WG_Y = 16;
/** ROWS of water.wgsl: the strip kernels handle ROWS rows per invocation. */
export const ROWS = 4;
const STRIP_ENTRIES: ReadonlySet<WaterEntry> = new Set([
  'height_velocity_slides',
  'height_conservative',
  'velocity_conservative',
]);
export class WaterSim {
  readonly nx: number;
  readonly ny: number;
  readonly dx: number;
  readonly buffers: Record<FieldName | 'eta2' | 'v1b' | 'v2b', GPUBuffer>;
  private readonly device: GPUDevice;
  private readonly uniform: GPUBuffer;
  private readonly stats: GPUBuffer;
  private readonly partial: GPUBuffer;
  private readonly pipes: Record<WaterEntry, GPUComputePipeline>;
  private readonly statPipes: [GPUComputePipeline, GPUComputePipeline];
  private readonly group: GPUBindGroup;
  private readonly statsGroup: GPUBindGroup;
  private readonly params = new ArrayBuffer(64);
  private p: SimParams;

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
      size: 64,
      usage: GPUBufferUsage.UNIFORM | GPUBufferUsage.COPY_DST,
    });
    this.stats = mk('stats', 8);
    this.partial = mk('partial', STATS_MAX_THREADS * 5);

    const entry = (binding: number, type: GPUBufferBindingType): GPUBindGroupLayoutEntry => ({
      binding,
      visibility: GPUShaderStage.COMPUTE,
      buffer: { type },
    });
    // Explicit layouts: every entry point of a file takes the same bind group.
    const waterLayout = device.createBindGroupLayout({
      label: 'water.wgsl',
      entries: [
        entry(0, 'uniform'),
        ...[1, 2, 3, 4, 5, 6, 7].map((b) => entry(b, 'storage')),
        entry(8, 'read-only-storage'),
      ],
    });
    const statsLayout = device.createBindGroupLayout({
      label: 'stats.wgsl',
      entries: [
        entry(0, 'uniform'),
        entry(1, 'read-only-storage'),
        entry(2, 'read-only-storage'),
        entry(3, 'read-only-storage'),
        entry(4, 'storage'),
        entry(5, 'storage'),
      ],
    });
    const wm = device.createShaderModule({ code: waterSrc, label: 'water.wgsl' });
    const sm = device.createShaderModule({ code: statsSrc, label: 'stats.wgsl' });
    const wl = device.createPipelineLayout({ bindGroupLayouts: [waterLayout] });
    const sl = device.createPipelineLayout({ bindGroupLayouts: [statsLayout] });
    const pipes = {} as Record<WaterEntry, GPUComputePipeline>;
    for (const e of WATER_ENTRIES)
      pipes[e] = device.createComputePipeline({ label: e, layout: wl, compute: { module: wm, entryPoint: e } });
    this.pipes = pipes;
    this.statPipes = [
      device.createComputePipeline({
        label: 'stats_partial',
        layout: sl,
        compute: { module: sm, entryPoint: 'stats_partial' },
      }),
      device.createComputePipeline({
        label: 'stats_final',
        layout: sl,
        compute: { module: sm, entryPoint: 'stats_final' },
      }),
    ];
    const b = this.buffers;
    this.group = device.createBindGroup({
      layout: waterLayout,
      entries: [this.uniform, b.g, b.eta, b.v1, b.v2, b.eta2, b.v1b, b.v2b, this.stats].map((buffer, binding) => ({
        binding,
        resource: { buffer },
      })),
    });
    this.statsGroup = device.createBindGroup({
      layout: statsLayout,
      entries: [this.uniform, b.eta, b.v1, b.v2, this.partial, this.stats].map((buffer, binding) => ({
        binding,
        resource: { buffer },
      })),
    });
    this.writeParams();
  }

  /** Bytes moved per cell per step, counted from the kernels (see core-rs water::runner). */
  static bytesPerCellStep(scheme: number, autoDt: boolean): number {
    return 24 + (scheme === 0 ? 28 : 16 + 24) + (autoDt ? 12 : 0);
  }

  setParams(p: Partial<SimParams>): void {
    Object.assign(this.p, p);
    this.writeParams();
  }

  get simParams(): SimParams {
    return { ...this.p };
  }

  private writeParams(brush?: { mode: number; x: number; y: number; r: number; amount: number }, level = 0): void {
    const u = new Uint32Array(this.params);
    const f = new Float32Array(this.params);
    u[0] = this.nx;
    u[1] = this.ny;
    u[2] = this.p.scheme;
    u[3] = this.p.autoDt ? 1 : 0;
    f[4] = this.dx;
    f[5] = this.p.dt;
    f[6] = this.p.a;
    f[7] = this.p.damping;
    f[8] = this.p.cfl;
    f[9] = level;
    u[10] = brush?.mode ?? 0;
    u[11] = this.p.boundary;
    f[12] = brush?.x ?? 0;
    f[13] = brush?.y ?? 0;
    f[14] = brush?.r ?? 1;
    f[15] = brush?.amount ?? 0;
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
  }

  private gridGroups(pass: GPUComputePassEncoder, e: WaterEntry): void {
    pass.setPipeline(this.pipes[e]);
    pass.setBindGroup(0, this.group);
    const rows = STRIP_ENTRIES.has(e) ? ROWS : 1;
    pass.dispatchWorkgroups(Math.ceil((this.nx + 1) / WG_X), Math.ceil((this.ny + 1) / (WG_Y * rows)));
  }

  private statsPasses(pass: GPUComputePassEncoder): void {
    const n = Math.max((this.nx + 1) * this.ny, this.nx * (this.ny + 1));
    pass.setBindGroup(0, this.statsGroup);
    pass.setPipeline(this.statPipes[0]);
    // threads() of stats.wgsl: one per value, at most STATS_MAX_THREADS, in groups of 64
    pass.dispatchWorkgroups(Math.min(STATS_MAX_THREADS, Math.ceil(n / 64) * 64) / 64);
    pass.setPipeline(this.statPipes[1]);
    pass.dispatchWorkgroups(1);
  }

  /** Records n steps in one compute pass and submits them. */
  step(n: number): void {
    if (n <= 0) return;
    const enc = this.device.createCommandEncoder({ label: 'water step' });
    const pass = enc.beginComputePass();
    const passes = STEP_PASSES[this.p.scheme] ?? STEP_PASSES[0]!;
    for (let k = 0; k < n; k++) {
      if (this.p.autoDt) this.statsPasses(pass);
      for (const e of passes) this.gridGroups(pass, e);
    }
    pass.end();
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
  }

  private single(e: WaterEntry): void {
    const enc = this.device.createCommandEncoder();
    const pass = enc.beginComputePass();
    this.gridGroups(pass, e);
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

  /** Runs the GPU reductions on the current state and reads them. */
  async readStats(): Promise<Stats> {
    const enc = this.device.createCommandEncoder();
    const pass = enc.beginComputePass();
    this.statsPasses(pass);
    pass.end();
    this.device.queue.submit([enc.finish()]);
    const [s] = await this.readBuffers([this.stats]);
    return { volume: s![0]!, vmax: s![1]!, hmax: s![2]!, cfl: s![3]!, dtAuto: s![4]!, nonFinite: s![5]!, hmin: s![6]! };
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
