// Immediate-mode WebGPU renderer for the demos: between beginFrame() and endFrame() a demo lists
// what to draw; the data are copied into grow-on-demand GPU buffers and drawn in one render pass.
// This class keeps the frame (canvas, camera uniform, depth and MSAA targets, the shared group-0
// bind group, captures) and hands each primitive to its module: ground.ts, shapes.ts, mesh.ts,
// heightfield.ts and lines.ts, each beside its WGSL file.
import { mat4, vec3 } from 'wgpu-matrix';
import { OrbitCamera, type Vec3 } from './camera';
import type { RGBA } from './checks';
import type { Gpu } from './device';
import { GroundLayer } from './ground';
import { HeightFieldLayer, type HeightField, type HeightFieldOptions } from './heightfield';
import { LineLayer } from './lines';
import { MeshLayer, type DynamicMesh, type MeshOptions } from './mesh';
import { DEPTH_FORMAT, PipelineKit } from './pipeline';
import { ShapeLayer } from './shapes';

export type { RGBA } from './checks';
export type { HeightField, HeightFieldColors, HeightFieldOptions } from './heightfield';
export type { DynamicMesh, MeshOptions } from './mesh';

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

/** Bytes of the Frame uniform (see the WGSL struct Frame). */
const FRAME_BYTES = 176;

/** sRGB display value to linear light (the exact piecewise curve). */
function srgbToLinear(c: number): number {
  return c <= 0.04045 ? c / 12.92 : Math.pow((c + 0.055) / 1.055, 2.4);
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

  private device!: GPUDevice;
  private readonly context: GPUCanvasContext;
  private format!: GPUTextureFormat;
  /**
   * True when the shaders apply the sRGB curve themselves (canvas formats bgra8unorm / rgba8unorm).
   * We do not render through an '-srgb' view of the canvas texture: with MSAA, SwiftShader resolved
   * such a view without encoding. Blending (water, lines) therefore happens on encoded values.
   */
  private encodeInShader!: boolean;
  private readonly sampleCount: number;
  private readonly observer: ResizeObserver | null;

  private depthTexture: GPUTexture | null = null;
  private depthView: GPUTextureView | null = null;
  private msaaTexture: GPUTexture | null = null;
  private msaaView: GPUTextureView | null = null;

  private frameUniform!: GPUBuffer;
  private frameBindGroup!: GPUBindGroup;

  // The primitives, each with its pipelines, buffers and this frame's draw list.
  private groundLayer!: GroundLayer;
  private shapeLayer!: ShapeLayer;
  private meshLayer!: MeshLayer;
  private fieldLayer!: HeightFieldLayer;
  private lineLayer!: LineLayer;

  private inFrame = false;
  private captures: PendingCapture[] = [];
  private destroyed = false;
  private readonly frameData = new Float32Array(FRAME_BYTES / 4);

  private readonly canvas: HTMLCanvasElement;

  constructor(gpu: Gpu, canvas: HTMLCanvasElement, opts: RendererOptions = {}) {
    this.canvas = canvas;
    this.sampleCount = opts.sampleCount ?? 4;
    const context = canvas.getContext('webgpu');
    if (!context) throw new Error('Renderer: canvas.getContext("webgpu") returned null');
    this.context = context;
    this.init(gpu);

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

  /** Everything the renderer keeps on the device: the canvas configuration, the frame uniform
   * and the layers with their pipelines and buffers. */
  private init(gpu: Gpu): void {
    const device = gpu.device;
    const context = this.context;
    this.device = device;
    this.format = gpu.format;
    this.encodeInShader = !this.format.endsWith('-srgb');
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
    const kit = new PipelineKit(device, this.format, this.sampleCount);
    this.frameBindGroup = device.createBindGroup({
      label: 'frame',
      layout: kit.frameLayout,
      entries: [{ binding: 0, resource: { buffer: this.frameUniform } }],
    });
    this.groundLayer = new GroundLayer(kit);
    this.shapeLayer = new ShapeLayer(kit);
    this.meshLayer = new MeshLayer(kit);
    this.fieldLayer = new HeightFieldLayer(kit);
    this.lineLayer = new LineLayer(kit);
  }

  /**
   * After a device loss: the same renderer on `gpu`'s new device. The camera, the canvas and
   * the meshes made by createMesh carry over (made again with their last positions); a height
   * field does not (its buffers are a solver's: its demo makes it again), and the old ones are
   * no longer drawn.
   */
  restart(gpu: Gpu): void {
    if (this.destroyed) throw new Error('Renderer.restart: the renderer was destroyed');
    const meshes = this.meshLayer;
    this.releaseDevice();
    this.fieldLayer.forget();
    this.init(gpu);
    this.meshLayer.adopt(meshes);
    this.inFrame = false;
  }

  /** Frees what lives on the device (destroying on a lost device is allowed and frees memory). */
  private releaseDevice(): void {
    this.shapeLayer.destroy();
    this.lineLayer.destroy();
    this.frameUniform.destroy();
    this.depthTexture?.destroy();
    this.msaaTexture?.destroy();
    this.depthTexture = null;
    this.depthView = null;
    this.msaaTexture = null;
    this.msaaView = null;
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
    this.groundLayer.begin();
    this.shapeLayer.begin();
    this.lineLayer.begin();
    this.meshLayer.begin();
    this.fieldLayer.begin();
  }

  private requireFrame(what: string): void {
    if (!this.inFrame) throw new Error(`Renderer.${what}: call beginFrame() first`);
  }

  /** A lit square of side `size` (m, default 20) at height `y` (default 0) with grid lines every `gridStep` (m, default 1). */
  ground(opts: { size?: number; y?: number; gridStep?: number } = {}): void {
    this.requireFrame('ground');
    this.groundLayer.set(opts);
  }

  /** Line segments: 6 floats (two xyz endpoints) per segment; one colour, or rgba per segment. */
  lines(pos: Float32Array, color: RGBA | Float32Array): void {
    this.requireFrame('lines');
    this.lineLayer.lines(pos, color);
  }

  /** A connected line through the points (xyz per point). */
  polyline(pos: Float32Array, color: RGBA): void {
    this.requireFrame('polyline');
    this.lineLayer.polyline(pos, color);
  }

  /** Instanced spheres: centres xyz (m); one radius (m) or one per sphere; one colour or rgba per sphere. */
  spheres(centers: Float32Array, radius: number | Float32Array, color: RGBA | Float32Array): void {
    this.requireFrame('spheres');
    this.shapeLayer.spheres(centers, radius, color);
  }

  /** Instanced capsules from endpoints a to b (xyz each, m); radius and colour as for spheres. */
  capsules(a: Float32Array, b: Float32Array, radius: number | Float32Array, color: RGBA | Float32Array): void {
    this.requireFrame('capsules');
    this.shapeLayer.capsules(a, b, radius, color);
  }

  /** An axis-aligned lit box: centre and half extents (m). */
  box(center: Vec3, half: Vec3, color: RGBA): void {
    this.requireFrame('box');
    this.shapeLayer.box(center, half, color);
  }

  mesh(m: DynamicMesh): void {
    this.requireFrame('mesh');
    this.meshLayer.add(m);
  }

  heightField(h: HeightField): void {
    this.requireFrame('heightField');
    this.fieldLayer.add(h);
  }

  createMesh(indices: Uint32Array, vertexCount: number, opts: MeshOptions = {}): DynamicMesh {
    return this.meshLayer.create(indices, vertexCount, opts);
  }

  createHeightField(opts: HeightFieldOptions): HeightField {
    return this.fieldLayer.create(opts);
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
    const ground = this.groundLayer.params;
    if (ground) f.set(ground, 36);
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
    this.shapeLayer.upload();
    this.lineLayer.upload();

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

    this.groundLayer.draw(pass);
    this.shapeLayer.draw(pass);
    this.meshLayer.drawShaded(pass);
    this.fieldLayer.drawTerrain(pass);
    this.lineLayer.draw(pass, this.meshLayer.wireframes());
    // Transparent water last, without depth writes.
    this.fieldLayer.drawWater(pass);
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
    this.releaseDevice();
    this.context.unconfigure();
  }
}
