// Draws the ground of ground.wgsl: one lit square with grid lines, six vertices from the vertex
// index and no buffers. Owns its pipeline and this frame's ground parameters (side, height, grid
// step), which the Renderer writes into the Frame uniform.
import groundWgsl from './ground.wgsl?raw';
import type { PipelineKit } from './pipeline';

export class GroundLayer {
  /** This frame's ground: side (m), height y (m), grid step (m); null when none is drawn. */
  params: [number, number, number] | null = null;
  private readonly pipeline: GPURenderPipeline;

  constructor(kit: PipelineKit) {
    const module = kit.shader('ground.wgsl', groundWgsl);
    this.pipeline = kit.pipeline('ground', kit.frameOnly, module, 'vs_ground', 'fs_ground', [], kit.opaque, {
      topology: 'triangle-list',
    });
  }

  /** Forgets the last frame's ground. */
  begin(): void {
    this.params = null;
  }

  /** Draws a ground this frame (defaults: side 20 m, height 0, grid step 1 m). */
  set(opts: { size?: number; y?: number; gridStep?: number }): void {
    this.params = [opts.size ?? 20, opts.y ?? 0, opts.gridStep ?? 1];
  }

  draw(pass: GPURenderPassEncoder): void {
    if (!this.params) return;
    pass.setPipeline(this.pipeline);
    pass.draw(6);
  }
}
