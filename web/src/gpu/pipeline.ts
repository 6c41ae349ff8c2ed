// What every primitive module builds its pipelines from: the device, the frame bind group layout
// (group 0, the Frame uniform of frame.wgsl), the colour targets, the depth format and the MSAA
// sample count shared by all pipelines of one render pass.
import { withIncludes } from './wgsl';

export const DEPTH_FORMAT: GPUTextureFormat = 'depth32float';

export class PipelineKit {
  readonly device: GPUDevice;
  /** Group 0 of every pipeline: the Frame uniform. */
  readonly frameLayout: GPUBindGroupLayout;
  /** Pipeline layout of the pipelines that bind only group 0. */
  readonly frameOnly: GPUPipelineLayout;
  /** Colour target without blending. */
  readonly opaque: GPUColorTargetState[];
  /** Colour target with "over" alpha blending (lines, water). */
  readonly blended: GPUColorTargetState[];
  private readonly multisample: GPUMultisampleState;
  private readonly depthWrite: GPUDepthStencilState = {
    format: DEPTH_FORMAT,
    depthWriteEnabled: true,
    depthCompare: 'less',
  };

  constructor(device: GPUDevice, format: GPUTextureFormat, sampleCount: number) {
    this.device = device;
    this.frameLayout = device.createBindGroupLayout({
      label: 'frame',
      entries: [
        { binding: 0, visibility: GPUShaderStage.VERTEX | GPUShaderStage.FRAGMENT, buffer: { type: 'uniform' } },
      ],
    });
    this.frameOnly = device.createPipelineLayout({ label: 'frame only', bindGroupLayouts: [this.frameLayout] });
    this.opaque = [{ format }];
    this.blended = [
      {
        format,
        blend: {
          color: { srcFactor: 'src-alpha', dstFactor: 'one-minus-src-alpha' },
          alpha: { srcFactor: 'one', dstFactor: 'one-minus-src-alpha' },
        },
      },
    ];
    this.multisample = { count: sampleCount };
  }

  /** A pipeline layout of group 0 (frame) and `group1`. */
  layoutWith(label: string, group1: GPUBindGroupLayout): GPUPipelineLayout {
    return this.device.createPipelineLayout({ label, bindGroupLayouts: [this.frameLayout, group1] });
  }

  /** A shader module from a WGSL file of this folder, its `// #include` lines resolved. */
  shader(label: string, code: string): GPUShaderModule {
    return this.device.createShaderModule({ label, code: withIncludes(code) });
  }

  /** A render pipeline; depth test 'less' with depth writes unless `depthStencil` is given. */
  pipeline(
    label: string,
    layout: GPUPipelineLayout,
    module: GPUShaderModule,
    vs: string,
    fs: string,
    buffers: GPUVertexBufferLayout[],
    targets: GPUColorTargetState[],
    primitive: GPUPrimitiveState,
    depthStencil: GPUDepthStencilState = this.depthWrite,
  ): GPURenderPipeline {
    return this.device.createRenderPipeline({
      label,
      layout,
      vertex: { module, entryPoint: vs, buffers },
      fragment: { module, entryPoint: fs, targets },
      primitive,
      depthStencil,
      multisample: this.multisample,
    });
  }
}
