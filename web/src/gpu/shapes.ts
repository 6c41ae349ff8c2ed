// Draws the instanced lit shapes of shapes.wgsl: spheres and capsules on one unit-capsule mesh (a
// sphere is a capsule with a = b), then axis-aligned boxes on a unit cube. Owns both pipelines,
// the two static meshes, this frame's CPU instance lists and the grow-only GPU instance buffers.
import { FloatList, GpuArena, staticBuffer } from './buffers';
import type { Vec3 } from './camera';
import { checkColor, checkCount, checkRadius, type RGBA } from './checks';
import { capsuleMesh, cubeMesh } from './geometry';
import type { PipelineKit } from './pipeline';
import shapesWgsl from './shapes.wgsl?raw';

/** Floats per shape instance: (a, r), (b, 0), rgba. */
const SHAPE_FLOATS = 12;
/** Floats per box instance: (centre, 0), (half, 0), rgba. */
const BOX_FLOATS = 12;

export class ShapeLayer {
  private readonly capsulePipeline: GPURenderPipeline;
  private readonly boxPipeline: GPURenderPipeline;
  private readonly capsuleVertices: GPUBuffer;
  private readonly capsuleIndices: GPUBuffer;
  private readonly capsuleIndexCount: number;
  private readonly cubeVertices: GPUBuffer;
  private readonly cubeIndices: GPUBuffer;
  private readonly shapeList = new FloatList();
  private readonly boxList = new FloatList();
  private readonly shapeArena: GpuArena;
  private readonly boxArena: GpuArena;
  /** Whether this frame's capsules (spheres included) and boxes were uploaded (there are some). */
  private hasShapes = false;
  private hasBoxes = false;

  constructor(kit: PipelineKit) {
    const device = kit.device;
    const module = kit.shader('shapes.wgsl', shapesWgsl);
    this.capsulePipeline = kit.pipeline(
      'capsules',
      kit.frameOnly,
      module,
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
      kit.opaque,
      { topology: 'triangle-list', cullMode: 'back', frontFace: 'ccw' },
    );
    this.boxPipeline = kit.pipeline(
      'boxes',
      kit.frameOnly,
      module,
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
      kit.opaque,
      { topology: 'triangle-list', cullMode: 'back', frontFace: 'ccw' },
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
  }

  /** Empties the lists for a new frame. */
  begin(): void {
    this.shapeList.length = 0;
    this.boxList.length = 0;
  }

  /** Instanced spheres: centres xyz (m); one radius (m) or one per sphere; one colour or rgba per sphere. */
  spheres(centers: Float32Array, radius: number | Float32Array, color: RGBA | Float32Array): void {
    const n = checkCount('spheres', centers.length, 3);
    this.pushShapes('spheres', centers, centers, n, radius, color);
  }

  /** Instanced capsules from endpoints a to b (xyz each, m); radius and colour as for spheres. */
  capsules(a: Float32Array, b: Float32Array, radius: number | Float32Array, color: RGBA | Float32Array): void {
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
    checkColor('box', color, 1);
    const o = this.boxList.reserve(BOX_FLOATS);
    this.boxList.data.set([center[0], center[1], center[2], 0, half[0], half[1], half[2], 0, ...color], o);
  }

  /** Copies this frame's instances to the GPU (before the render pass is encoded). */
  upload(): void {
    this.hasShapes = this.shapeArena.upload(this.shapeList);
    this.hasBoxes = this.boxArena.upload(this.boxList);
  }

  /** Capsules and spheres in one instanced draw, then boxes in another. */
  draw(pass: GPURenderPassEncoder): void {
    if (this.hasShapes) {
      pass.setPipeline(this.capsulePipeline);
      pass.setVertexBuffer(0, this.capsuleVertices);
      pass.setVertexBuffer(1, this.shapeArena.buffer);
      pass.setIndexBuffer(this.capsuleIndices, 'uint16');
      pass.drawIndexed(this.capsuleIndexCount, this.shapeList.length / SHAPE_FLOATS);
    }
    if (this.hasBoxes) {
      pass.setPipeline(this.boxPipeline);
      pass.setVertexBuffer(0, this.cubeVertices);
      pass.setVertexBuffer(1, this.boxArena.buffer);
      pass.setIndexBuffer(this.cubeIndices, 'uint16');
      pass.drawIndexed(36, this.boxList.length / BOX_FLOATS);
    }
  }

  destroy(): void {
    this.shapeArena.destroy();
    this.boxArena.destroy();
    for (const b of [this.capsuleVertices, this.capsuleIndices, this.cubeVertices, this.cubeIndices]) b.destroy();
  }
}
