// Draws height fields with heightfield.wgsl straight from a simulation's storage buffers: an
// opaque terrain pass, and a transparent water pass drawn last. Owns the terrain and water
// pipelines, the bind group layout of a field (group 1: its params uniform, terrain and depth),
// the fields listed this frame and each field's params uniform (the storage buffers are the
// simulation's).
import type { RGBA } from './checks';
import heightfieldWgsl from './heightfield.wgsl?raw';
import { DEPTH_FORMAT, type PipelineKit } from './pipeline';

export interface HeightFieldColors {
  /** Terrain colour at heightRange[0] and below. */
  terrainLow?: RGBA;
  /** Terrain colour at heightRange[1] and above. */
  terrainHigh?: RGBA;
  /** Terrain heights (m) spread over the terrain colour ramp. */
  heightRange?: [number, number];
  /** Water colour and opacity (alpha) at depth 0. */
  waterShallow?: RGBA;
  /** Water colour and opacity (alpha) at depth `deepDepth` and more. */
  waterDeep?: RGBA;
  /** Water depth (m) at which the deep colour is reached. */
  deepDepth?: number;
  /** Water thinner than this (m) is not drawn. */
  eps?: number;
}

export interface HeightField {
  /** Grid points per drawn cell along each side (1 up to MAX_DRAWN_CELLS + 1 points). */
  readonly stride: number;
  /** Vertices drawn per pass (6 per drawn cell). */
  readonly vertexCount: number;
  setColors(colors: HeightFieldColors): void;
  destroy(): void;
}

export interface HeightFieldOptions extends HeightFieldColors {
  /** Grid points along x and along z (each ≥ 2). */
  nx: number;
  ny: number;
  /** Cell size (m). */
  dx: number;
  /** Terrain height g (m), nx·ny f32, index j·nx + i; needs STORAGE usage. */
  ground: GPUBuffer;
  /** Water depth eta (m), same layout; null draws the terrain only. */
  depth: GPUBuffer | null;
  /** World (x, z) of grid point (0, 0) (m). */
  origin?: [number, number];
}

/** Bytes of the Field uniform (see heightfield.wgsl). */
const FIELD_BYTES = 128;
/**
 * A height field is drawn with at most this many cells along each side: a finer grid is drawn
 * through every s-th grid point, s = ⌈(n − 1) / MAX_DRAWN_CELLS⌉ (2048² water is drawn as 512²
 * cells). More triangles than the viewport has pixels add nothing to the picture, and on a CPU
 * WebGPU (SwiftShader) 2 × 6 × 2047² vertex invocations per frame held the page's main thread for
 * tens of seconds at a time. The simulation itself keeps every cell.
 */
const MAX_DRAWN_CELLS = 512;

/** Grid points per drawn cell of a field whose longer side has n points (see MAX_DRAWN_CELLS). */
function drawStride(n: number): number {
  return Math.max(1, Math.ceil((n - 1) / MAX_DRAWN_CELLS));
}

const DEFAULT_FIELD_COLORS: Required<HeightFieldColors> = {
  terrainLow: [0.36, 0.45, 0.26, 1],
  terrainHigh: [0.78, 0.72, 0.6, 1],
  heightRange: [0, 1],
  waterShallow: [0.42, 0.72, 0.85, 0.55],
  waterDeep: [0.05, 0.22, 0.48, 0.9],
  deepDepth: 1,
  eps: 1e-4,
};

class HeightFieldImpl implements HeightField {
  readonly params: GPUBuffer;
  readonly bindGroup: GPUBindGroup;
  readonly vertexCount: number;
  /** Grid points per drawn cell along each side (see MAX_DRAWN_CELLS). */
  readonly stride: number;
  /** Drawn cells along x. */
  private readonly cellsX: number;
  readonly hasWater: boolean;
  private readonly device: GPUDevice;
  private readonly opts: HeightFieldOptions;
  private colors: Required<HeightFieldColors> = { ...DEFAULT_FIELD_COLORS };
  destroyed = false;

  constructor(device: GPUDevice, layout: GPUBindGroupLayout, opts: HeightFieldOptions) {
    this.device = device;
    this.opts = opts;
    const { nx, ny, dx, ground, depth } = opts;
    if (!Number.isInteger(nx) || !Number.isInteger(ny) || nx < 2 || ny < 2)
      throw new Error(`createHeightField: nx, ny must be integers ≥ 2 (got ${nx}, ${ny})`);
    if (!(dx > 0)) throw new Error(`createHeightField: dx must be > 0 (got ${dx})`);
    const bytes = nx * ny * 4;
    for (const [name, b] of [
      ['ground', ground],
      ['depth', depth],
    ] as const) {
      if (!b) continue;
      if (b.size < bytes)
        throw new Error(`createHeightField: ${name} buffer has ${b.size} bytes, needs ${bytes} (nx·ny f32)`);
      if ((b.usage & GPUBufferUsage.STORAGE) === 0)
        throw new Error(`createHeightField: ${name} buffer lacks STORAGE usage`);
    }
    this.stride = drawStride(Math.max(nx, ny));
    this.cellsX = Math.ceil((nx - 1) / this.stride);
    this.vertexCount = 6 * this.cellsX * Math.ceil((ny - 1) / this.stride);
    this.hasWater = depth !== null;
    this.params = device.createBuffer({
      label: 'height field params',
      size: FIELD_BYTES,
      usage: GPUBufferUsage.UNIFORM | GPUBufferUsage.COPY_DST,
    });
    this.bindGroup = device.createBindGroup({
      label: 'height field',
      layout,
      entries: [
        { binding: 0, resource: { buffer: this.params } },
        { binding: 1, resource: { buffer: ground, size: bytes } },
        // Without water the depth binding reuses the terrain buffer; the water pass is skipped.
        { binding: 2, resource: { buffer: depth ?? ground, size: bytes } },
      ],
    });
    this.setColors(opts);
  }

  setColors(colors: HeightFieldColors): void {
    const c = this.colors;
    for (const key of Object.keys(DEFAULT_FIELD_COLORS) as (keyof HeightFieldColors)[]) {
      const v = colors[key];
      if (v !== undefined) (c as Record<string, unknown>)[key] = v;
    }
    const { nx, ny, dx } = this.opts;
    const origin = this.opts.origin ?? [0, 0];
    const buf = new ArrayBuffer(FIELD_BYTES);
    const u = new Uint32Array(buf);
    const f = new Float32Array(buf);
    u[0] = nx;
    u[1] = ny;
    f[2] = dx;
    f[3] = c.eps;
    f.set(origin, 4);
    f.set(c.heightRange, 6);
    f.set(c.terrainLow, 8);
    f.set(c.terrainHigh, 12);
    f.set(c.waterShallow, 16);
    f.set(c.waterDeep, 20);
    f[24] = c.deepDepth;
    u[28] = this.stride;
    u[29] = this.cellsX;
    this.device.queue.writeBuffer(this.params, 0, buf);
  }

  destroy(): void {
    if (this.destroyed) return;
    this.destroyed = true;
    this.params.destroy(); // the storage buffers belong to the simulation
  }
}

export class HeightFieldLayer {
  private readonly device: GPUDevice;
  private readonly layout: GPUBindGroupLayout;
  private readonly terrainPipeline: GPURenderPipeline;
  private readonly waterPipeline: GPURenderPipeline;
  /** This frame's fields, in the order they were listed. */
  private list: HeightFieldImpl[] = [];
  /** Every field made and not destroyed (weakly held). */
  private made = new Set<WeakRef<HeightFieldImpl>>();

  constructor(kit: PipelineKit) {
    this.device = kit.device;
    this.layout = kit.device.createBindGroupLayout({
      label: 'height field',
      entries: [
        { binding: 0, visibility: GPUShaderStage.VERTEX | GPUShaderStage.FRAGMENT, buffer: { type: 'uniform' } },
        { binding: 1, visibility: GPUShaderStage.VERTEX, buffer: { type: 'read-only-storage' } },
        { binding: 2, visibility: GPUShaderStage.VERTEX, buffer: { type: 'read-only-storage' } },
      ],
    });
    const layout = kit.layoutWith('height field', this.layout);
    const module = kit.shader('heightfield.wgsl', heightfieldWgsl);
    this.terrainPipeline = kit.pipeline('terrain', layout, module, 'vs_terrain', 'fs_terrain', [], kit.opaque, {
      topology: 'triangle-list',
      cullMode: 'none',
    });
    this.waterPipeline = kit.pipeline(
      'water',
      layout,
      module,
      'vs_water',
      'fs_water',
      [],
      kit.blended,
      { topology: 'triangle-list', cullMode: 'none' },
      { format: DEPTH_FORMAT, depthWriteEnabled: false, depthCompare: 'less' },
    );
  }

  /** Empties the list for a new frame. */
  begin(): void {
    this.list = [];
  }

  create(opts: HeightFieldOptions): HeightField {
    const h = new HeightFieldImpl(this.device, this.layout, opts);
    for (const ref of this.made) if (ref.deref()?.destroyed !== false) this.made.delete(ref);
    this.made.add(new WeakRef(h));
    return h;
  }

  /** A device loss: every field made here is destroyed (no longer drawn; their demos make them
   * again on the new device, with their solvers' new buffers). */
  forget(): void {
    for (const ref of this.made) ref.deref()?.destroy();
    this.made.clear();
  }

  /** Lists `h` for this frame (a destroyed field is skipped). */
  add(h: HeightField): void {
    if (!(h instanceof HeightFieldImpl))
      throw new Error('heightField: not a height field made by Renderer.createHeightField');
    if (!h.destroyed) this.list.push(h);
  }

  /** The terrain of every listed field (opaque, depth writes). */
  drawTerrain(pass: GPURenderPassEncoder): void {
    if (this.list.length === 0) return;
    pass.setPipeline(this.terrainPipeline);
    for (const h of this.list) {
      pass.setBindGroup(1, h.bindGroup);
      pass.draw(h.vertexCount);
    }
  }

  /** The water of the listed fields that have some: blended, without depth writes, after everything else. */
  drawWater(pass: GPURenderPassEncoder): void {
    const wet = this.list.filter((h) => h.hasWater);
    if (wet.length === 0) return;
    pass.setPipeline(this.waterPipeline);
    for (const h of wet) {
      pass.setBindGroup(1, h.bindGroup);
      pass.draw(h.vertexCount);
    }
  }
}
