// Browser side of the stability sweep: dispatches sweep.wgsl (the same file naga validates and
// native wgpu runs in cargo test; kernels-cl/integrators/sweep.cl is its OpenCL twin).
import src from './sweep.wgsl?raw';

export interface SweepInput {
  method: number;
  /** 0 spring, 1 pendulum */
  system: number;
  kOverM: number;
  cOverM: number;
  gOverL: number;
  x0: number;
  v0: number;
  dt: Float32Array;
  nsteps: Uint32Array;
}

export class SweepKernel {
  private pipeline: GPUComputePipeline;
  constructor(private device: GPUDevice) {
    const module = device.createShaderModule({ code: src, label: 'sweep.wgsl' });
    this.pipeline = device.createComputePipeline({
      layout: 'auto',
      compute: { module, entryPoint: 'sweep_step' },
      label: 'sweep_step',
    });
  }

  /** Run one method over all dts; returns the final (x, v) of every thread. */
  async run(inp: SweepInput): Promise<{ x: Float32Array; v: Float32Array }> {
    const d = this.device;
    const n = inp.dt.length;
    const params = new ArrayBuffer(32);
    new Uint32Array(params, 0, 4).set([n, inp.method, inp.system, 0]);
    new Float32Array(params, 16, 4).set([inp.kOverM, inp.cOverM, inp.gOverL, 0]);
    const mk = (data: ArrayBufferView, usage: number) => {
      const b = d.createBuffer({ size: Math.max(16, data.byteLength), usage: usage | GPUBufferUsage.COPY_DST });
      d.queue.writeBuffer(b, 0, data.buffer, data.byteOffset, data.byteLength);
      return b;
    };
    const S = GPUBufferUsage.STORAGE;
    const uP = mk(new Uint8Array(params), GPUBufferUsage.UNIFORM);
    const bDt = mk(inp.dt, S);
    const bN = mk(inp.nsteps, S);
    const bX = mk(new Float32Array(n).fill(inp.x0), S | GPUBufferUsage.COPY_SRC);
    const bV = mk(new Float32Array(n).fill(inp.v0), S | GPUBufferUsage.COPY_SRC);
    const read = d.createBuffer({ size: 8 * n, usage: GPUBufferUsage.MAP_READ | GPUBufferUsage.COPY_DST });
    const bind = d.createBindGroup({
      layout: this.pipeline.getBindGroupLayout(0),
      entries: [uP, bDt, bN, bX, bV].map((buffer, binding) => ({ binding, resource: { buffer } })),
    });
    const enc = d.createCommandEncoder();
    const pass = enc.beginComputePass();
    pass.setPipeline(this.pipeline);
    pass.setBindGroup(0, bind);
    pass.dispatchWorkgroups(Math.ceil(n / 64));
    pass.end();
    enc.copyBufferToBuffer(bX, 0, read, 0, 4 * n);
    enc.copyBufferToBuffer(bV, 0, read, 4 * n, 4 * n);
    d.queue.submit([enc.finish()]);
    await read.mapAsync(GPUMapMode.READ);
    const out = new Float32Array(read.getMappedRange().slice(0));
    read.unmap();
    for (const b of [uP, bDt, bN, bX, bV, read]) b.destroy();
    return { x: out.subarray(0, n), v: out.subarray(n, 2 * n) };
  }
}

/** The ω·dt grid of the sweep: log-spaced, with nsteps = ceil(periods·2π/(ω dt)), capped. */
export function sweepGrid(omega: number, count = 256, lo = 0.01, hi = 3.5, periods = 20, cap = 4000) {
  const s = new Float64Array(count);
  const dt = new Float32Array(count);
  const nsteps = new Uint32Array(count);
  for (let i = 0; i < count; i++) {
    s[i] = lo * (hi / lo) ** (i / (count - 1));
    dt[i] = s[i]! / omega;
    nsteps[i] = Math.min(cap, Math.ceil((periods * 2 * Math.PI) / s[i]!));
  }
  return { s, dt, nsteps };
}
