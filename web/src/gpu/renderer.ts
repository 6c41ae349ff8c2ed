// Immediate-mode WebGPU renderer for the demos: between beginFrame() and endFrame() a demo lists
// what to draw; the data are copied into grow-on-demand GPU buffers and drawn in one render pass.
import { mat4, vec3 } from 'wgpu-matrix';
import { OrbitCamera, type Vec3 } from './camera';
import type { Gpu } from './device';
import { capsuleMesh, computeNormals, cubeMesh, uniqueEdges } from './geometry';
import groundWgsl from './ground.wgsl?raw';
import heightfieldWgsl from './heightfield.wgsl?raw';
import linesWgsl from './lines.wgsl?raw';
import meshWgsl from './mesh.wgsl?raw';
import shapesWgsl from './shapes.wgsl?raw';
import { withIncludes } from './wgsl';

/** Colour as sRGB red, green, blue, alpha in [0, 1]. */
export type RGBA = [number, number, number, number];

export interface DynamicMesh {
  /** New vertex positions (xyz per vertex, m); normals are computed (area-weighted) unless given. */
  update(positions: Float32Array, normals?: Float32Array): void;
  destroy(): void;
}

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

export interface MeshOptions {
  color?: RGBA;
  backColor?: RGBA;
  /** Draw the triangle edges as lines in `color` instead of shaded faces. */
  wireframe?: boolean;
}

export interface RendererOptions {
  /** MSAA sample count: 4 (default) or 1. */
  sampleCount?: 1 | 4;
}

export interface CapturedPixels {
  width: number;
  height: number;
  /** RGBA8, row-major from the top row, no padding. */
  data: Uint8Array;
}

const DEPTH_FORMAT: GPUTextureFormat = 'depth32float';
/** Bytes of the Frame uniform (see the WGSL struct Frame). */
const FRAME_BYTES = 176;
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
/** Floats per shape instance: (a, r), (b, 0), rgba. */
const SHAPE_FLOATS = 12;
/** Floats per box instance: (centre, 0), (half, 0), rgba. */
const BOX_FLOATS = 12;

const DEFAULT_FIELD_COLORS: Required<HeightFieldColors> = {
  terrainLow: [0.36, 0.45, 0.26, 1],
  terrainHigh: [0.78, 0.72, 0.6, 1],
  heightRange: [0, 1],
  waterShallow: [0.42, 0.72, 0.85, 0.55],
  waterDeep: [0.05, 0.22, 0.48, 0.9],
  deepDepth: 1,
  eps: 1e-4,
};

/** A growable CPU array of f32 filled during a frame. */
class FloatList {
  data = new Float32Array(1024);
  length = 0;
  /** Reserves n floats and returns the offset of the first one. */
  reserve(n: number): number {
    const need = this.length + n;
    if (need > this.data.length) {
      let cap = this.data.length;
      while (cap < need) cap *= 2;
      const grown = new Float32Array(cap);
      grown.set(this.data.subarray(0, this.length));
      this.data = grown;
    }
    const at = this.length;
    this.length = need;
    return at;
  }
}

/** A GPU buffer that only grows (to the next power of two), rewritten every frame. */
class GpuArena {
  buffer: GPUBuffer | null = null;
  private readonly device: GPUDevice;
  private readonly usage: GPUBufferUsageFlags;
  private readonly label: string;
  constructor(device: GPUDevice, usage: GPUBufferUsageFlags, label: string) {
    this.device = device;
    this.usage = usage;
    this.label = label;
  }
  /** Copies `list` into the buffer (growing it first if needed); returns false if there is nothing. */
  upload(list: FloatList): boolean {
    const bytes = list.length * 4;
    if (bytes === 0) return false;
    if (!this.buffer || this.buffer.size < bytes) {
      this.buffer?.destroy();
      let size = 4096;
      while (size < bytes) size *= 2;
      this.buffer = this.device.createBuffer({ label: this.label, size, usage: this.usage | GPUBufferUsage.COPY_DST });
    }
    this.device.queue.writeBuffer(this.buffer, 0, list.data.buffer, list.data.byteOffset, bytes);
    return true;
  }
  destroy(): void {
    this.buffer?.destroy();
    this.buffer = null;
  }
}

function staticBuffer(device: GPUDevice, label: string, data: ArrayBufferView, usage: GPUBufferUsageFlags): GPUBuffer {
  const size = Math.max(4, Math.ceil(data.byteLength / 4) * 4);
  const buffer = device.createBuffer({ label, size, usage, mappedAtCreation: true });
  new Uint8Array(buffer.getMappedRange()).set(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
  buffer.unmap();
  return buffer;
}

/** sRGB display value to linear light (the exact piecewise curve). */
function srgbToLinear(c: number): number {
  return c <= 0.04045 ? c / 12.92 : Math.pow((c + 0.055) / 1.055, 2.4);
}

function checkCount(what: string, length: number, per: number): number {
  if (length % per !== 0) throw new Error(`${what}: length ${length} is not a multiple of ${per}`);
  return length / per;
}

function checkColor(what: string, color: RGBA | Float32Array, count: number): void {
  if (color instanceof Float32Array) {
    if (color.length !== 4 * count)
      throw new Error(`${what}: ${color.length} colour floats for ${count} items (need 4 per item)`);
  } else if (color.length !== 4) {
    throw new Error(`${what}: a colour is [r, g, b, a]`);
  }
}

function checkRadius(what: string, radius: number | Float32Array, count: number): void {
  if (radius instanceof Float32Array && radius.length !== count) {
    throw new Error(`${what}: ${radius.length} radii for ${count} items`);
  }
}

class DynamicMeshImpl implements DynamicMesh {
  readonly positions: GPUBuffer;
  readonly normals: GPUBuffer;
  /** Triangle indices, or the edge list when drawn as a wireframe. */
  readonly indices: GPUBuffer;
  readonly indexCount: number;
  /** Per-vertex colour for the wireframe (line pipeline); null for shaded meshes. */
  readonly edgeColors: GPUBuffer | null;
  readonly colorUniform: GPUBuffer;
  readonly bindGroup: GPUBindGroup;
  readonly vertexCount: number;
  private readonly device: GPUDevice;
  private readonly triangles: Uint32Array;
  private readonly normalScratch: Float32Array;
  destroyed = false;

  constructor(
    device: GPUDevice,
    layout: GPUBindGroupLayout,
    triangles: Uint32Array,
    vertexCount: number,
    opts: MeshOptions,
  ) {
    this.device = device;
    this.triangles = triangles;
    this.vertexCount = vertexCount;
    const color = opts.color ?? [0.85, 0.35, 0.25, 1];
    const back = opts.backColor ?? color;
    this.positions = device.createBuffer({
      label: 'mesh positions',
      size: vertexCount * 12,
      usage: GPUBufferUsage.VERTEX | GPUBufferUsage.COPY_DST,
    });
    this.normals = device.createBuffer({
      label: 'mesh normals',
      size: vertexCount * 12,
      usage: GPUBufferUsage.VERTEX | GPUBufferUsage.COPY_DST,
    });
    this.normalScratch = new Float32Array(vertexCount * 3);
    if (opts.wireframe) {
      const edges = uniqueEdges(triangles, vertexCount);
      this.indices = staticBuffer(device, 'mesh edges', edges, GPUBufferUsage.INDEX);
      this.indexCount = edges.length;
      const colors = new Float32Array(vertexCount * 4);
      for (let i = 0; i < vertexCount; i++) colors.set(color, 4 * i);
      this.edgeColors = staticBuffer(device, 'mesh edge colours', colors, GPUBufferUsage.VERTEX);
    } else {
      this.indices = staticBuffer(device, 'mesh indices', triangles, GPUBufferUsage.INDEX);
      this.indexCount = triangles.length;
      this.edgeColors = null;
    }
    this.colorUniform = staticBuffer(
      device,
      'mesh colours',
      new Float32Array([...color, ...back]),
      GPUBufferUsage.UNIFORM,
    );
    this.bindGroup = device.createBindGroup({
      label: 'mesh colours',
      layout,
      entries: [{ binding: 0, resource: { buffer: this.colorUniform } }],
    });
  }

  update(positions: Float32Array, normals?: Float32Array): void {
    if (this.destroyed) throw new Error('DynamicMesh.update: the mesh was destroyed');
    const n = 3 * this.vertexCount;
    if (positions.length !== n) throw new Error(`DynamicMesh.update: ${positions.length} position floats, need ${n}`);
    if (normals && normals.length !== n)
      throw new Error(`DynamicMesh.update: ${normals.length} normal floats, need ${n}`);
    this.device.queue.writeBuffer(this.positions, 0, positions.buffer, positions.byteOffset, n * 4);
    if (this.edgeColors) return; // wireframes are unlit
    const nrm = normals ?? computeNormals(positions, this.triangles, this.normalScratch);
    this.device.queue.writeBuffer(this.normals, 0, nrm.buffer, nrm.byteOffset, n * 4);
  }

  destroy(): void {
    if (this.destroyed) return;
    this.destroyed = true;
    for (const b of [this.positions, this.normals, this.indices, this.edgeColors, this.colorUniform]) b?.destroy();
  }
}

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

interface PendingCapture {
  resolve: (p: CapturedPixels) => void;
  reject: (e: Error) => void;
}

export class Renderer {
  readonly camera = new OrbitCamera();
  /** Clear colour, sRGB. */
  background: [number, number, number] = [0.66, 0.74, 0.82];
  /** Direction toward the directional light (normalised when used). */
  lightDir: Vec3 = [0.45, 1.0, 0.35];

  private readonly device: GPUDevice;
  private readonly context: GPUCanvasContext;
  private readonly format: GPUTextureFormat;
  /**
   * True when the shaders apply the sRGB curve themselves (canvas formats bgra8unorm / rgba8unorm).
   * We do not render through an '-srgb' view of the canvas texture: with MSAA, SwiftShader resolved
   * such a view without encoding. Blending (water, lines) therefore happens on encoded values.
   */
  private readonly encodeInShader: boolean;
  private readonly sampleCount: number;
  private readonly observer: ResizeObserver | null;

  private depthTexture: GPUTexture | null = null;
  private depthView: GPUTextureView | null = null;
  private msaaTexture: GPUTexture | null = null;
  private msaaView: GPUTextureView | null = null;

  private readonly frameUniform: GPUBuffer;
  private readonly frameBindGroup: GPUBindGroup;
  private readonly meshLayout: GPUBindGroupLayout;
  private readonly fieldLayout: GPUBindGroupLayout;

  private readonly groundPipeline: GPURenderPipeline;
  private readonly capsulePipeline: GPURenderPipeline;
  private readonly boxPipeline: GPURenderPipeline;
  private readonly meshPipeline: GPURenderPipeline;
  private readonly linePipeline: GPURenderPipeline;
  private readonly terrainPipeline: GPURenderPipeline;
  private readonly waterPipeline: GPURenderPipeline;

  private readonly capsuleVertices: GPUBuffer;
  private readonly capsuleIndices: GPUBuffer;
  private readonly capsuleIndexCount: number;
  private readonly cubeVertices: GPUBuffer;
  private readonly cubeIndices: GPUBuffer;

  // This frame's draw lists.
  private inFrame = false;
  private groundParams: [number, number, number] | null = null;
  private readonly shapeList = new FloatList();
  private readonly boxList = new FloatList();
  private readonly linePosList = new FloatList();
  private readonly lineColorList = new FloatList();
  private meshList: DynamicMeshImpl[] = [];
  private fieldList: HeightFieldImpl[] = [];

  private readonly shapeArena: GpuArena;
  private readonly boxArena: GpuArena;
  private readonly linePosArena: GpuArena;
  private readonly lineColorArena: GpuArena;

  private captures: PendingCapture[] = [];
  private destroyed = false;
  private readonly frameData = new Float32Array(FRAME_BYTES / 4);

  private readonly canvas: HTMLCanvasElement;

  constructor(gpu: Gpu, canvas: HTMLCanvasElement, opts: RendererOptions = {}) {
    this.canvas = canvas;
    const device = gpu.device;
    this.device = device;
    this.format = gpu.format;
    this.encodeInShader = !this.format.endsWith('-srgb');
    this.sampleCount = opts.sampleCount ?? 4;
    const context = canvas.getContext('webgpu');
    if (!context) throw new Error('Renderer: canvas.getContext("webgpu") returned null');
    this.context = context;
    context.configure({
      device,
      format: this.format,
      usage: GPUTextureUsage.RENDER_ATTACHMENT | GPUTextureUsage.COPY_SRC,
      alphaMode: 'opaque',
    });

    this.frameUniform = device.createBuffer({
      label: 'frame uniform',
      size: FRAME_BYTES,
      usage: GPUBufferUsage.UNIFORM | GPUBufferUsage.COPY_DST,
    });
    const frameLayout = device.createBindGroupLayout({
      label: 'frame',
      entries: [
        { binding: 0, visibility: GPUShaderStage.VERTEX | GPUShaderStage.FRAGMENT, buffer: { type: 'uniform' } },
      ],
    });
    this.frameBindGroup = device.createBindGroup({
      label: 'frame',
      layout: frameLayout,
      entries: [{ binding: 0, resource: { buffer: this.frameUniform } }],
    });
    this.meshLayout = device.createBindGroupLayout({
      label: 'mesh colours',
      entries: [{ binding: 0, visibility: GPUShaderStage.FRAGMENT, buffer: { type: 'uniform' } }],
    });
    this.fieldLayout = device.createBindGroupLayout({
      label: 'height field',
      entries: [
        { binding: 0, visibility: GPUShaderStage.VERTEX | GPUShaderStage.FRAGMENT, buffer: { type: 'uniform' } },
        { binding: 1, visibility: GPUShaderStage.VERTEX, buffer: { type: 'read-only-storage' } },
        { binding: 2, visibility: GPUShaderStage.VERTEX, buffer: { type: 'read-only-storage' } },
      ],
    });
    const layout0 = device.createPipelineLayout({ label: 'frame only', bindGroupLayouts: [frameLayout] });
    const layoutMesh = device.createPipelineLayout({ label: 'mesh', bindGroupLayouts: [frameLayout, this.meshLayout] });
    const layoutField = device.createPipelineLayout({
      label: 'height field',
      bindGroupLayouts: [frameLayout, this.fieldLayout],
    });

    const shapes = device.createShaderModule({ label: 'shapes.wgsl', code: withIncludes(shapesWgsl) });
    const ground = device.createShaderModule({ label: 'ground.wgsl', code: withIncludes(groundWgsl) });
    const mesh = device.createShaderModule({ label: 'mesh.wgsl', code: withIncludes(meshWgsl) });
    const lines = device.createShaderModule({ label: 'lines.wgsl', code: withIncludes(linesWgsl) });
    const field = device.createShaderModule({ label: 'heightfield.wgsl', code: withIncludes(heightfieldWgsl) });

    const opaque: GPUColorTargetState[] = [{ format: this.format }];
    const blended: GPUColorTargetState[] = [
      {
        format: this.format,
        blend: {
          color: { srcFactor: 'src-alpha', dstFactor: 'one-minus-src-alpha' },
          alpha: { srcFactor: 'one', dstFactor: 'one-minus-src-alpha' },
        },
      },
    ];
    const depthWrite: GPUDepthStencilState = { format: DEPTH_FORMAT, depthWriteEnabled: true, depthCompare: 'less' };
    const multisample: GPUMultisampleState = { count: this.sampleCount };
    const pipeline = (
      label: string,
      layout: GPUPipelineLayout,
      module: GPUShaderModule,
      vs: string,
      fs: string,
      buffers: GPUVertexBufferLayout[],
      targets: GPUColorTargetState[],
      primitive: GPUPrimitiveState,
      depthStencil: GPUDepthStencilState = depthWrite,
    ): GPURenderPipeline =>
      device.createRenderPipeline({
        label,
        layout,
        vertex: { module, entryPoint: vs, buffers },
        fragment: { module, entryPoint: fs, targets },
        primitive,
        depthStencil,
        multisample,
      });

    this.groundPipeline = pipeline('ground', layout0, ground, 'vs_ground', 'fs_ground', [], opaque, {
      topology: 'triangle-list',
    });
    this.capsulePipeline = pipeline(
      'capsules',
      layout0,
      shapes,
      'vs_capsule',
      'fs_lit',
      [
        { arrayStride: 16, stepMode: 'vertex', attributes: [{ shaderLocation: 0, offset: 0, format: 'float32x4' }] },
        {
          arrayStride: SHAPE_FLOATS * 4,
          stepMode: 'instance',
          attributes: [
            { shaderLocation: 1, offset: 0, format: 'float32x4' },
            { shaderLocation: 2, offset: 16, format: 'float32x4' },
            { shaderLocation: 3, offset: 32, format: 'float32x4' },
          ],
        },
      ],
      opaque,
      { topology: 'triangle-list', cullMode: 'back', frontFace: 'ccw' },
    );
    this.boxPipeline = pipeline(
      'boxes',
      layout0,
      shapes,
      'vs_box',
      'fs_lit',
      [
        {
          arrayStride: 24,
          stepMode: 'vertex',
          attributes: [
            { shaderLocation: 0, offset: 0, format: 'float32x3' },
            { shaderLocation: 1, offset: 12, format: 'float32x3' },
          ],
        },
        {
          arrayStride: BOX_FLOATS * 4,
          stepMode: 'instance',
          attributes: [
            { shaderLocation: 2, offset: 0, format: 'float32x4' },
            { shaderLocation: 3, offset: 16, format: 'float32x4' },
            { shaderLocation: 4, offset: 32, format: 'float32x4' },
          ],
        },
      ],
      opaque,
      { topology: 'triangle-list', cullMode: 'back', frontFace: 'ccw' },
    );
    const pos3: GPUVertexBufferLayout = {
      arrayStride: 12,
      attributes: [{ shaderLocation: 0, offset: 0, format: 'float32x3' }],
    };
    this.meshPipeline = pipeline(
      'mesh',
      layoutMesh,
      mesh,
      'vs_mesh',
      'fs_mesh',
      [pos3, { arrayStride: 12, attributes: [{ shaderLocation: 1, offset: 0, format: 'float32x3' }] }],
      opaque,
      { topology: 'triangle-list', cullMode: 'none', frontFace: 'ccw' },
    );
    this.linePipeline = pipeline(
      'lines',
      layout0,
      lines,
      'vs_line',
      'fs_line',
      [pos3, { arrayStride: 16, attributes: [{ shaderLocation: 1, offset: 0, format: 'float32x4' }] }],
      blended,
      { topology: 'line-list' },
      { format: DEPTH_FORMAT, depthWriteEnabled: true, depthCompare: 'less-equal' },
    );
    this.terrainPipeline = pipeline('terrain', layoutField, field, 'vs_terrain', 'fs_terrain', [], opaque, {
      topology: 'triangle-list',
      cullMode: 'none',
    });
    this.waterPipeline = pipeline(
      'water',
      layoutField,
      field,
      'vs_water',
      'fs_water',
      [],
      blended,
      { topology: 'triangle-list', cullMode: 'none' },
      { format: DEPTH_FORMAT, depthWriteEnabled: false, depthCompare: 'less' },
    );

    const capsule = capsuleMesh(24, 8);
    this.capsuleVertices = staticBuffer(device, 'capsule vertices', capsule.vertices, GPUBufferUsage.VERTEX);
    this.capsuleIndices = staticBuffer(device, 'capsule indices', capsule.indices, GPUBufferUsage.INDEX);
    this.capsuleIndexCount = capsule.indices.length;
    const cube = cubeMesh();
    this.cubeVertices = staticBuffer(device, 'cube vertices', cube.vertices, GPUBufferUsage.VERTEX);
    this.cubeIndices = staticBuffer(device, 'cube indices', cube.indices, GPUBufferUsage.INDEX);

    this.shapeArena = new GpuArena(device, GPUBufferUsage.VERTEX, 'shape instances');
    this.boxArena = new GpuArena(device, GPUBufferUsage.VERTEX, 'box instances');
    this.linePosArena = new GpuArena(device, GPUBufferUsage.VERTEX, 'line positions');
    this.lineColorArena = new GpuArena(device, GPUBufferUsage.VERTEX, 'line colours');

    this.camera.attach(canvas);
    this.resize();
    if (typeof ResizeObserver !== 'undefined') {
      // Observing the device-pixel box also reports devicePixelRatio changes (zoom, another
      // monitor). The size itself is taken from CSS size × devicePixelRatio: under Chromium's
      // device-scale emulation (Playwright) devicePixelContentBoxSize reports CSS pixels.
      this.observer = new ResizeObserver(() => this.resize());
      try {
        this.observer.observe(canvas, { box: 'device-pixel-content-box' });
      } catch {
        this.observer.observe(canvas); // browsers without device-pixel-content-box
      }
    } else {
      this.observer = null;
    }
  }

  /** Sets the canvas backing size to its CSS size × devicePixelRatio (kept if the canvas is not laid out). */
  resize(): void {
    const dpr = typeof window !== 'undefined' ? window.devicePixelRatio || 1 : 1;
    const w = this.canvas.clientWidth;
    const h = this.canvas.clientHeight;
    if (w <= 0 || h <= 0) return;
    const max = this.device.limits.maxTextureDimension2D;
    const pw = Math.max(1, Math.min(max, Math.round(w * dpr)));
    const ph = Math.max(1, Math.min(max, Math.round(h * dpr)));
    if (this.canvas.width !== pw) this.canvas.width = pw;
    if (this.canvas.height !== ph) this.canvas.height = ph;
  }

  beginFrame(): void {
    if (this.destroyed) throw new Error('Renderer.beginFrame: the renderer was destroyed');
    this.inFrame = true;
    this.groundParams = null;
    this.shapeList.length = 0;
    this.boxList.length = 0;
    this.linePosList.length = 0;
    this.lineColorList.length = 0;
    this.meshList = [];
    this.fieldList = [];
  }

  private requireFrame(what: string): void {
    if (!this.inFrame) throw new Error(`Renderer.${what}: call beginFrame() first`);
  }

  /** A lit square of side `size` (m, default 20) at height `y` (default 0) with grid lines every `gridStep` (m, default 1). */
  ground(opts: { size?: number; y?: number; gridStep?: number } = {}): void {
    this.requireFrame('ground');
    this.groundParams = [opts.size ?? 20, opts.y ?? 0, opts.gridStep ?? 1];
  }

  /** Line segments: 6 floats (two xyz endpoints) per segment; one colour, or rgba per segment. */
  lines(pos: Float32Array, color: RGBA | Float32Array): void {
    this.requireFrame('lines');
    const n = checkCount('lines', pos.length, 6);
    checkColor('lines', color, n);
    const p = this.linePosList.reserve(6 * n);
    this.linePosList.data.set(pos, p);
    const c = this.lineColorList.reserve(8 * n);
    const out = this.lineColorList.data;
    for (let s = 0; s < n; s++) {
      const src = color instanceof Float32Array ? color.subarray(4 * s, 4 * s + 4) : color;
      out.set(src, c + 8 * s);
      out.set(src, c + 8 * s + 4);
    }
  }

  /** A connected line through the points (xyz per point). */
  polyline(pos: Float32Array, color: RGBA): void {
    this.requireFrame('polyline');
    const n = checkCount('polyline', pos.length, 3);
    checkColor('polyline', color, 1);
    if (n < 2) return;
    const p = this.linePosList.reserve(6 * (n - 1));
    const c = this.lineColorList.reserve(8 * (n - 1));
    for (let i = 0; i + 1 < n; i++) {
      this.linePosList.data.set(pos.subarray(3 * i, 3 * i + 6), p + 6 * i); // segment (x_i, x_i+1)
      this.lineColorList.data.set(color, c + 8 * i);
      this.lineColorList.data.set(color, c + 8 * i + 4);
    }
  }

  /** Instanced spheres: centres xyz (m); one radius (m) or one per sphere; one colour or rgba per sphere. */
  spheres(centers: Float32Array, radius: number | Float32Array, color: RGBA | Float32Array): void {
    this.requireFrame('spheres');
    const n = checkCount('spheres', centers.length, 3);
    this.pushShapes('spheres', centers, centers, n, radius, color);
  }

  /** Instanced capsules from endpoints a to b (xyz each, m); radius and colour as for spheres. */
  capsules(a: Float32Array, b: Float32Array, radius: number | Float32Array, color: RGBA | Float32Array): void {
    this.requireFrame('capsules');
    const n = checkCount('capsules', a.length, 3);
    if (b.length !== a.length) throw new Error(`capsules: ${a.length} floats in a but ${b.length} in b`);
    this.pushShapes('capsules', a, b, n, radius, color);
  }

  private pushShapes(
    what: string,
    a: Float32Array,
    b: Float32Array,
    n: number,
    radius: number | Float32Array,
    color: RGBA | Float32Array,
  ): void {
    checkRadius(what, radius, n);
    checkColor(what, color, n);
    const at = this.shapeList.reserve(SHAPE_FLOATS * n);
    const d = this.shapeList.data;
    for (let i = 0; i < n; i++) {
      const o = at + SHAPE_FLOATS * i;
      d[o] = a[3 * i]!;
      d[o + 1] = a[3 * i + 1]!;
      d[o + 2] = a[3 * i + 2]!;
      d[o + 3] = typeof radius === 'number' ? radius : radius[i]!;
      d[o + 4] = b[3 * i]!;
      d[o + 5] = b[3 * i + 1]!;
      d[o + 6] = b[3 * i + 2]!;
      d[o + 7] = 0;
      d.set(color instanceof Float32Array ? color.subarray(4 * i, 4 * i + 4) : color, o + 8);
    }
  }

  /** An axis-aligned lit box: centre and half extents (m). */
  box(center: Vec3, half: Vec3, color: RGBA): void {
    this.requireFrame('box');
    checkColor('box', color, 1);
    const o = this.boxList.reserve(BOX_FLOATS);
    this.boxList.data.set([center[0], center[1], center[2], 0, half[0], half[1], half[2], 0, ...color], o);
  }

  mesh(m: DynamicMesh): void {
    this.requireFrame('mesh');
    if (!(m instanceof DynamicMeshImpl)) throw new Error('mesh: not a mesh made by Renderer.createMesh');
    if (!m.destroyed) this.meshList.push(m);
  }

  heightField(h: HeightField): void {
    this.requireFrame('heightField');
    if (!(h instanceof HeightFieldImpl))
      throw new Error('heightField: not a height field made by Renderer.createHeightField');
    if (!h.destroyed) this.fieldList.push(h);
  }

  createMesh(indices: Uint32Array, vertexCount: number, opts: MeshOptions = {}): DynamicMesh {
    if (!Number.isInteger(vertexCount) || vertexCount < 1)
      throw new Error(`createMesh: vertexCount must be a positive integer (got ${vertexCount})`);
    checkCount('createMesh indices', indices.length, 3);
    for (let i = 0; i < indices.length; i++) {
      if (indices[i]! >= vertexCount)
        throw new Error(`createMesh: index ${indices[i]} at ${i} is ≥ vertexCount ${vertexCount}`);
    }
    return new DynamicMeshImpl(this.device, this.meshLayout, indices.slice(), vertexCount, opts);
  }

  createHeightField(opts: HeightFieldOptions): HeightField {
    return new HeightFieldImpl(this.device, this.fieldLayout, opts);
  }

  /** World-space ray through a point given in client (CSS pixel) coordinates; dir is a unit vector. */
  pickRay(clientX: number, clientY: number): { origin: Vec3; dir: Vec3 } {
    const rect = this.canvas.getBoundingClientRect();
    const x = ((clientX - rect.left) / Math.max(rect.width, 1)) * 2 - 1;
    const y = 1 - ((clientY - rect.top) / Math.max(rect.height, 1)) * 2;
    const inv = mat4.inverse(this.camera.viewProj(this.aspect()));
    const near = vec3.transformMat4([x, y, 0], inv);
    const far = vec3.transformMat4([x, y, 1], inv);
    const dir = vec3.normalize(vec3.sub(far, near));
    return { origin: [near[0]!, near[1]!, near[2]!], dir: [dir[0]!, dir[1]!, dir[2]!] };
  }

  private aspect(): number {
    return this.canvas.width / Math.max(1, this.canvas.height);
  }

  /** Resolves with the pixels of the next frame drawn by endFrame(). */
  capturePixels(): Promise<CapturedPixels> {
    if (this.destroyed) return Promise.reject(new Error('capturePixels: the renderer was destroyed'));
    return new Promise((resolve, reject) => this.captures.push({ resolve, reject }));
  }

  private writeFrame(): void {
    const f = this.frameData;
    f.fill(0);
    f.set(this.camera.viewProj(this.aspect()), 0);
    f.set(this.camera.eye(), 16);
    const l = vec3.normalize(this.lightDir);
    f.set([l[0]!, l[1]!, l[2]!], 20);
    f.set([0.95, 0.9, 0.82], 24); // sun, linear
    f.set([0.3, 0.36, 0.45], 28); // sky ambient, linear
    f.set([0.14, 0.12, 0.1], 32); // ground ambient, linear
    if (this.groundParams) f.set(this.groundParams, 36);
    f[40] = this.encodeInShader ? 1 : 0;
    this.device.queue.writeBuffer(this.frameUniform, 0, f);
  }

  private ensureTargets(width: number, height: number): void {
    const t = this.depthTexture;
    if (t && t.width === width && t.height === height) return;
    this.depthTexture?.destroy();
    this.msaaTexture?.destroy();
    const size = { width, height };
    this.depthTexture = this.device.createTexture({
      label: 'depth',
      size,
      format: DEPTH_FORMAT,
      sampleCount: this.sampleCount,
      usage: GPUTextureUsage.RENDER_ATTACHMENT,
    });
    this.depthView = this.depthTexture.createView();
    this.msaaTexture =
      this.sampleCount > 1
        ? this.device.createTexture({
            label: 'msaa colour',
            size,
            format: this.format,
            sampleCount: this.sampleCount,
            usage: GPUTextureUsage.RENDER_ATTACHMENT,
          })
        : null;
    this.msaaView = this.msaaTexture?.createView() ?? null;
  }

  /** Uploads this frame's lists, draws them in one pass, submits, and services pending captures. */
  endFrame(): void {
    this.requireFrame('endFrame');
    this.inFrame = false;
    const device = this.device;
    this.writeFrame();
    const hasShapes = this.shapeArena.upload(this.shapeList);
    const hasBoxes = this.boxArena.upload(this.boxList);
    const hasLines = this.linePosArena.upload(this.linePosList) && this.lineColorArena.upload(this.lineColorList);

    const texture = this.context.getCurrentTexture();
    this.ensureTargets(texture.width, texture.height);
    const view = texture.createView();
    const bg = this.encodeInShader ? this.background : this.background.map(srgbToLinear);
    const encoder = device.createCommandEncoder({ label: 'frame' });
    const clear: Omit<GPURenderPassColorAttachment, 'view' | 'storeOp'> = {
      clearValue: { r: bg[0]!, g: bg[1]!, b: bg[2]!, a: 1 },
      loadOp: 'clear',
    };
    const color: GPURenderPassColorAttachment = this.msaaView
      ? { ...clear, view: this.msaaView, resolveTarget: view, storeOp: 'discard' }
      : { ...clear, view, storeOp: 'store' };
    const pass = encoder.beginRenderPass({
      label: 'scene',
      colorAttachments: [color],
      depthStencilAttachment: {
        view: this.depthView!,
        depthClearValue: 1,
        depthLoadOp: 'clear',
        depthStoreOp: 'discard',
      },
    });
    pass.setBindGroup(0, this.frameBindGroup);

    if (this.groundParams) {
      pass.setPipeline(this.groundPipeline);
      pass.draw(6);
    }
    if (hasShapes) {
      pass.setPipeline(this.capsulePipeline);
      pass.setVertexBuffer(0, this.capsuleVertices);
      pass.setVertexBuffer(1, this.shapeArena.buffer);
      pass.setIndexBuffer(this.capsuleIndices, 'uint16');
      pass.drawIndexed(this.capsuleIndexCount, this.shapeList.length / SHAPE_FLOATS);
    }
    if (hasBoxes) {
      pass.setPipeline(this.boxPipeline);
      pass.setVertexBuffer(0, this.cubeVertices);
      pass.setVertexBuffer(1, this.boxArena.buffer);
      pass.setIndexBuffer(this.cubeIndices, 'uint16');
      pass.drawIndexed(36, this.boxList.length / BOX_FLOATS);
    }
    const shaded = this.meshList.filter((m) => !m.edgeColors);
    if (shaded.length > 0) {
      pass.setPipeline(this.meshPipeline);
      for (const m of shaded) {
        pass.setBindGroup(1, m.bindGroup);
        pass.setVertexBuffer(0, m.positions);
        pass.setVertexBuffer(1, m.normals);
        pass.setIndexBuffer(m.indices, 'uint32');
        pass.drawIndexed(m.indexCount);
      }
    }
    if (this.fieldList.length > 0) {
      pass.setPipeline(this.terrainPipeline);
      for (const h of this.fieldList) {
        pass.setBindGroup(1, h.bindGroup);
        pass.draw(h.vertexCount);
      }
    }
    const wires = this.meshList.filter((m) => m.edgeColors);
    if (hasLines || wires.length > 0) {
      pass.setPipeline(this.linePipeline);
      if (hasLines) {
        pass.setVertexBuffer(0, this.linePosArena.buffer);
        pass.setVertexBuffer(1, this.lineColorArena.buffer);
        pass.draw(this.linePosList.length / 3);
      }
      for (const m of wires) {
        pass.setVertexBuffer(0, m.positions);
        pass.setVertexBuffer(1, m.edgeColors);
        pass.setIndexBuffer(m.indices, 'uint32');
        pass.drawIndexed(m.indexCount);
      }
    }
    // Transparent water last, without depth writes.
    const wet = this.fieldList.filter((h) => h.hasWater);
    if (wet.length > 0) {
      pass.setPipeline(this.waterPipeline);
      for (const h of wet) {
        pass.setBindGroup(1, h.bindGroup);
        pass.draw(h.vertexCount);
      }
    }
    pass.end();

    const captures = this.captures;
    this.captures = [];
    let readback: { buffer: GPUBuffer; bytesPerRow: number; width: number; height: number } | null = null;
    if (captures.length > 0) {
      const width = texture.width;
      const height = texture.height;
      const bytesPerRow = Math.ceil((width * 4) / 256) * 256;
      const buffer = device.createBuffer({
        label: 'capture',
        size: bytesPerRow * height,
        usage: GPUBufferUsage.COPY_DST | GPUBufferUsage.MAP_READ,
      });
      encoder.copyTextureToBuffer({ texture }, { buffer, bytesPerRow, rowsPerImage: height }, { width, height });
      readback = { buffer, bytesPerRow, width, height };
    }
    device.queue.submit([encoder.finish()]);
    if (readback) this.finishCapture(readback, captures);
  }

  private finishCapture(
    r: { buffer: GPUBuffer; bytesPerRow: number; width: number; height: number },
    captures: PendingCapture[],
  ): void {
    const bgra = this.format.startsWith('bgra');
    r.buffer.mapAsync(GPUMapMode.READ).then(
      () => {
        const src = new Uint8Array(r.buffer.getMappedRange());
        const data = new Uint8Array(r.width * r.height * 4);
        for (let y = 0; y < r.height; y++) {
          const row = src.subarray(y * r.bytesPerRow, y * r.bytesPerRow + r.width * 4);
          data.set(row, y * r.width * 4);
        }
        r.buffer.unmap();
        r.buffer.destroy();
        for (let i = 0; i < data.length; i += 4) {
          if (bgra) {
            const b = data[i]!;
            data[i] = data[i + 2]!;
            data[i + 2] = b;
          }
          data[i + 3] = 255; // alphaMode 'opaque': the page shows every pixel opaque
        }
        for (const c of captures)
          c.resolve({ width: r.width, height: r.height, data: captures.length > 1 ? data.slice() : data });
      },
      (e: unknown) => {
        r.buffer.destroy();
        const err = new Error(
          `capturePixels: mapping the read-back buffer failed: ${e instanceof Error ? e.message : String(e)}`,
        );
        for (const c of captures) c.reject(err);
      },
    );
  }

  destroy(): void {
    if (this.destroyed) return;
    this.destroyed = true;
    this.observer?.disconnect();
    this.camera.detach();
    const err = new Error('capturePixels: the renderer was destroyed before the next frame');
    for (const c of this.captures) c.reject(err);
    this.captures = [];
    for (const a of [this.shapeArena, this.boxArena, this.linePosArena, this.lineColorArena]) a.destroy();
    for (const b of [this.frameUniform, this.capsuleVertices, this.capsuleIndices, this.cubeVertices, this.cubeIndices])
      b.destroy();
    this.depthTexture?.destroy();
    this.msaaTexture?.destroy();
    this.context.unconfigure();
  }
}
