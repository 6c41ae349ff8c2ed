// Draws unlit line segments with lines.wgsl (line-list, one sRGB rgba colour per vertex): the
// segments listed this frame, then the edges of wireframe meshes. Owns the line pipeline, the
// frame's CPU position and colour lists and the grow-only GPU buffers they are copied into.
import { FloatList, GpuArena } from './buffers';
import { checkColor, checkCount, type RGBA } from './checks';
import linesWgsl from './lines.wgsl?raw';
import { DEPTH_FORMAT, type PipelineKit } from './pipeline';

/** Indexed segments drawn with the line pipeline: xyz f32 and rgba f32 per vertex, uint32 index pairs. */
export interface IndexedLines {
  readonly positions: GPUBuffer;
  readonly edgeColors: GPUBuffer;
  readonly indices: GPUBuffer;
  readonly indexCount: number;
}

export class LineLayer {
  private readonly pipeline: GPURenderPipeline;
  private readonly posList = new FloatList();
  private readonly colorList = new FloatList();
  private readonly posArena: GpuArena;
  private readonly colorArena: GpuArena;
  /** Whether this frame's segments were uploaded (there are some). */
  private hasLines = false;

  constructor(kit: PipelineKit) {
    const module = kit.shader('lines.wgsl', linesWgsl);
    this.pipeline = kit.pipeline(
      'lines',
      kit.frameOnly,
      module,
      'vs_line',
      'fs_line',
      [
        { arrayStride: 12, attributes: [{ shaderLocation: 0, offset: 0, format: 'float32x3' }] },
        { arrayStride: 16, attributes: [{ shaderLocation: 1, offset: 0, format: 'float32x4' }] },
      ],
      kit.blended,
      { topology: 'line-list' },
      { format: DEPTH_FORMAT, depthWriteEnabled: true, depthCompare: 'less-equal' },
    );
    this.posArena = new GpuArena(kit.device, GPUBufferUsage.VERTEX, 'line positions');
    this.colorArena = new GpuArena(kit.device, GPUBufferUsage.VERTEX, 'line colours');
  }

  /** Empties the lists for a new frame. */
  begin(): void {
    this.posList.length = 0;
    this.colorList.length = 0;
  }

  /** Line segments: 6 floats (two xyz endpoints) per segment; one colour, or rgba per segment. */
  lines(pos: Float32Array, color: RGBA | Float32Array): void {
    const n = checkCount('lines', pos.length, 6);
    checkColor('lines', color, n);
    const p = this.posList.reserve(6 * n);
    this.posList.data.set(pos, p);
    const c = this.colorList.reserve(8 * n);
    const out = this.colorList.data;
    for (let s = 0; s < n; s++) {
      const src = color instanceof Float32Array ? color.subarray(4 * s, 4 * s + 4) : color;
      out.set(src, c + 8 * s);
      out.set(src, c + 8 * s + 4);
    }
  }

  /** A connected line through the points (xyz per point). */
  polyline(pos: Float32Array, color: RGBA): void {
    const n = checkCount('polyline', pos.length, 3);
    checkColor('polyline', color, 1);
    if (n < 2) return;
    const p = this.posList.reserve(6 * (n - 1));
    const c = this.colorList.reserve(8 * (n - 1));
    for (let i = 0; i + 1 < n; i++) {
      this.posList.data.set(pos.subarray(3 * i, 3 * i + 6), p + 6 * i); // segment (x_i, x_i+1)
      this.colorList.data.set(color, c + 8 * i);
      this.colorList.data.set(color, c + 8 * i + 4);
    }
  }

  /** Copies this frame's segments to the GPU (before the render pass is encoded). */
  upload(): void {
    this.hasLines = this.posArena.upload(this.posList) && this.colorArena.upload(this.colorList);
  }

  /** The uploaded segments, then `wires`, in one pipeline; nothing when there are neither. */
  draw(pass: GPURenderPassEncoder, wires: readonly IndexedLines[]): void {
    if (!this.hasLines && wires.length === 0) return;
    pass.setPipeline(this.pipeline);
    if (this.hasLines) {
      pass.setVertexBuffer(0, this.posArena.buffer);
      pass.setVertexBuffer(1, this.colorArena.buffer);
      pass.draw(this.posList.length / 3);
    }
    for (const m of wires) {
      pass.setVertexBuffer(0, m.positions);
      pass.setVertexBuffer(1, m.edgeColors);
      pass.setIndexBuffer(m.indices, 'uint32');
      pass.drawIndexed(m.indexCount);
    }
  }

  destroy(): void {
    this.posArena.destroy();
    this.colorArena.destroy();
  }
}
