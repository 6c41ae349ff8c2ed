// Draws dynamic triangle meshes (cloth) with mesh.wgsl: per-vertex positions and normals, lit on
// both sides. Owns the mesh pipeline, the bind group layout of a mesh's colours (group 1), the
// meshes listed this frame and each mesh's buffers; a wireframe mesh keeps its edge list and
// per-vertex colours and is drawn by the line pipeline (lines.ts).
import { staticBuffer } from './buffers';
import { checkCount, type RGBA } from './checks';
import { computeNormals, uniqueEdges } from './geometry';
import type { IndexedLines } from './lines';
import meshWgsl from './mesh.wgsl?raw';
import type { PipelineKit } from './pipeline';

export interface DynamicMesh {
  /** New vertex positions (xyz per vertex, m); normals are computed (area-weighted) unless given. */
  update(positions: Float32Array, normals?: Float32Array): void;
  destroy(): void;
}

export interface MeshOptions {
  color?: RGBA;
  backColor?: RGBA;
  /** Draw the triangle edges as lines in `color` instead of shaded faces. */
  wireframe?: boolean;
}

class DynamicMeshImpl implements DynamicMesh {
  positions!: GPUBuffer;
  normals!: GPUBuffer;
  /** Triangle indices, or the edge list when drawn as a wireframe. */
  indices!: GPUBuffer;
  indexCount!: number;
  /** Per-vertex colour for the wireframe (line pipeline); null for shaded meshes. */
  edgeColors!: GPUBuffer | null;
  colorUniform!: GPUBuffer;
  bindGroup!: GPUBindGroup;
  readonly vertexCount: number;
  private device!: GPUDevice;
  private readonly triangles: Uint32Array;
  private readonly opts: MeshOptions;
  private readonly normalScratch: Float32Array;
  /** The last positions and normals given (the GPU copies are made again after a device loss). */
  private readonly lastPositions: Float32Array<ArrayBuffer>;
  private readonly lastNormals: Float32Array<ArrayBuffer>;
  destroyed = false;

  constructor(
    device: GPUDevice,
    layout: GPUBindGroupLayout,
    triangles: Uint32Array,
    vertexCount: number,
    opts: MeshOptions,
  ) {
    this.triangles = triangles;
    this.vertexCount = vertexCount;
    this.opts = { ...opts };
    this.normalScratch = new Float32Array(vertexCount * 3);
    this.lastPositions = new Float32Array(vertexCount * 3);
    this.lastNormals = new Float32Array(vertexCount * 3);
    this.build(device, layout);
  }

  /** The mesh's buffers on `device` (at creation, and on the new device after a loss). */
  build(device: GPUDevice, layout: GPUBindGroupLayout): void {
    this.device = device;
    const { vertexCount, triangles, opts } = this;
    const color = opts.color ?? [0.85, 0.35, 0.25, 1];
    const back = opts.backColor ?? color;
    const VERTEX_DST = GPUBufferUsage.VERTEX | GPUBufferUsage.COPY_DST;
    this.positions = staticBuffer(device, 'mesh positions', this.lastPositions, VERTEX_DST);
    this.normals = staticBuffer(device, 'mesh normals', this.lastNormals, VERTEX_DST);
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
    this.lastPositions.set(positions);
    this.device.queue.writeBuffer(this.positions, 0, this.lastPositions);
    if (this.edgeColors) return; // wireframes are unlit
    const nrm = normals ?? computeNormals(positions, this.triangles, this.normalScratch);
    this.lastNormals.set(nrm);
    this.device.queue.writeBuffer(this.normals, 0, this.lastNormals);
  }

  /** Frees the GPU buffers (a device loss: they are made again by build()). */
  release(): void {
    for (const b of [this.positions, this.normals, this.indices, this.edgeColors, this.colorUniform]) b?.destroy();
  }

  destroy(): void {
    if (this.destroyed) return;
    this.destroyed = true;
    this.release();
  }
}

export class MeshLayer {
  private readonly device: GPUDevice;
  private readonly layout: GPUBindGroupLayout;
  private readonly pipeline: GPURenderPipeline;
  /** This frame's meshes, shaded and wireframe, in the order they were listed. */
  private list: DynamicMeshImpl[] = [];
  /** Every mesh made and not destroyed (weakly held: a mesh its demo dropped is collected). */
  private made = new Set<WeakRef<DynamicMeshImpl>>();

  constructor(kit: PipelineKit) {
    this.device = kit.device;
    this.layout = kit.device.createBindGroupLayout({
      label: 'mesh colours',
      entries: [{ binding: 0, visibility: GPUShaderStage.FRAGMENT, buffer: { type: 'uniform' } }],
    });
    const module = kit.shader('mesh.wgsl', meshWgsl);
    this.pipeline = kit.pipeline(
      'mesh',
      kit.layoutWith('mesh', this.layout),
      module,
      'vs_mesh',
      'fs_mesh',
      [
        { arrayStride: 12, attributes: [{ shaderLocation: 0, offset: 0, format: 'float32x3' }] },
        { arrayStride: 12, attributes: [{ shaderLocation: 1, offset: 0, format: 'float32x3' }] },
      ],
      kit.opaque,
      { topology: 'triangle-list', cullMode: 'none', frontFace: 'ccw' },
    );
  }

  /** Empties the list for a new frame. */
  begin(): void {
    this.list = [];
  }

  create(indices: Uint32Array, vertexCount: number, opts: MeshOptions): DynamicMesh {
    if (!Number.isInteger(vertexCount) || vertexCount < 1)
      throw new Error(`createMesh: vertexCount must be a positive integer (got ${vertexCount})`);
    checkCount('createMesh indices', indices.length, 3);
    for (let i = 0; i < indices.length; i++) {
      if (indices[i]! >= vertexCount)
        throw new Error(`createMesh: index ${indices[i]} at ${i} is ≥ vertexCount ${vertexCount}`);
    }
    const m = new DynamicMeshImpl(this.device, this.layout, indices.slice(), vertexCount, opts);
    for (const ref of this.made) if (ref.deref()?.destroyed !== false) this.made.delete(ref);
    this.made.add(new WeakRef(m));
    return m;
  }

  /** After a device loss, on the new device's layer: the meshes of `old` made again here, with
   * their colours and last positions, so that the demos' handles keep working. */
  adopt(old: MeshLayer): void {
    for (const ref of old.made) {
      const m = ref.deref();
      if (!m || m.destroyed) continue;
      m.release();
      m.build(this.device, this.layout);
      this.made.add(ref);
    }
    old.made.clear();
  }

  /** Lists `m` for this frame (a destroyed mesh is skipped). */
  add(m: DynamicMesh): void {
    if (!(m instanceof DynamicMeshImpl)) throw new Error('mesh: not a mesh made by Renderer.createMesh');
    if (!m.destroyed) this.list.push(m);
  }

  /** This frame's shaded meshes; wireframes are left to the line pipeline (wireframes()). */
  drawShaded(pass: GPURenderPassEncoder): void {
    const shaded = this.list.filter((m) => !m.edgeColors);
    if (shaded.length === 0) return;
    pass.setPipeline(this.pipeline);
    for (const m of shaded) {
      pass.setBindGroup(1, m.bindGroup);
      pass.setVertexBuffer(0, m.positions);
      pass.setVertexBuffer(1, m.normals);
      pass.setIndexBuffer(m.indices, 'uint32');
      pass.drawIndexed(m.indexCount);
    }
  }

  /** This frame's wireframe meshes, for LineLayer.draw. */
  wireframes(): IndexedLines[] {
    return this.list.filter((m): m is DynamicMeshImpl & IndexedLines => m.edgeColors !== null);
  }
}
