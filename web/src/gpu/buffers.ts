// Buffer helpers shared by the primitive modules: a growable CPU float list filled during a
// frame, a grow-only GPU buffer it is copied into, and buffers written once at creation.

/** A growable CPU array of f32 filled during a frame. */
export class FloatList {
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
export class GpuArena {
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

/** A buffer holding `data` (padded to a multiple of 4 bytes), written at creation. */
export function staticBuffer(
  device: GPUDevice,
  label: string,
  data: ArrayBufferView,
  usage: GPUBufferUsageFlags,
): GPUBuffer {
  const size = Math.max(4, Math.ceil(data.byteLength / 4) * 4);
  const buffer = device.createBuffer({ label, size, usage, mappedAtCreation: true });
  new Uint8Array(buffer.getMappedRange()).set(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
  buffer.unmap();
  return buffer;
}
