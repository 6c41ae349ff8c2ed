// WebGPU adapter and device set-up, with device loss and uncaptured errors routed to the caller.

/** Thrown by `initGpu` when this browser or machine offers no WebGPU adapter. */
export class NoWebGPUError extends Error {
  /** Why WebGPU is unavailable, in words a student can act on. */
  readonly reason: string;
  constructor(reason: string) {
    super(`WebGPU is not available: ${reason}`);
    this.name = 'NoWebGPUError';
    this.reason = reason;
  }
}

export interface Gpu {
  adapter: GPUAdapter;
  device: GPUDevice;
  /** The canvas format preferred by this browser (bgra8unorm or rgba8unorm). */
  format: GPUTextureFormat;
  /** Vendor, architecture and device of the adapter, for the about box and bug reports. */
  adapterInfo: string;
}

/** GPU buffers alive now: created, not destroyed, and not garbage-collected (the soak test's
 * leak check, `pantin.memory()`). */
let liveBuffers = 0;
const collected = new FinalizationRegistry<{ gone: boolean }>((state) => {
  if (!state.gone) liveBuffers--;
});

export function liveGpuBuffers(): number {
  return liveBuffers;
}

/** Counts the device's buffers from creation to destroy() or collection. */
function countBuffers(device: GPUDevice): void {
  const create = device.createBuffer.bind(device);
  device.createBuffer = (desc: GPUBufferDescriptor) => {
    const b = create(desc);
    const state = { gone: false };
    liveBuffers++;
    collected.register(b, state);
    const destroy = b.destroy.bind(b);
    b.destroy = () => {
      if (!state.gone) {
        state.gone = true;
        liveBuffers--;
      }
      destroy();
    };
    return b;
  };
}

/** Limits raised to what the adapter offers: large grids and cloths need big storage buffers. */
const RAISED_LIMITS = [
  'maxStorageBufferBindingSize',
  'maxBufferSize',
  'maxStorageBuffersPerShaderStage',
  'maxComputeWorkgroupStorageSize',
  'maxComputeInvocationsPerWorkgroup',
  'maxComputeWorkgroupSizeX',
  'maxComputeWorkgroupSizeY',
  'maxComputeWorkgroupsPerDimension',
] as const;

/** Optional features requested when the adapter has them (GPU timings for the benchmarks). */
const WANTED_FEATURES: GPUFeatureName[] = ['timestamp-query'];

function describeAdapter(adapter: GPUAdapter): string {
  const info = adapter.info;
  const parts = [info.vendor, info.architecture, info.device, info.description].filter((s) => s.length > 0);
  return parts.length > 0 ? parts.join(' / ') : 'unknown adapter';
}

function messageOf(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}

/** Why a device was lost: GPUDeviceLostInfo's reason ('destroyed' or 'unknown') and message. */
export interface GpuLoss {
  reason: string;
  message: string;
}

/**
 * `p`, or null when it failed because its device was lost meanwhile (a read-back of a device
 * that a driver reset took away: the loss has its own banner, so the failure is not an error of
 * its own). Any other failure is passed on.
 */
export async function unlessLost<T>(device: GPUDevice, p: Promise<T>): Promise<T | null> {
  try {
    return await p;
  } catch (e) {
    // a map cut short by the loss may reject just before device.lost resolves
    const lost = await Promise.race([
      device.lost.then(() => true),
      new Promise<boolean>((r) => setTimeout(() => r(false), 200)),
    ]);
    if (lost) return null;
    throw e;
  }
}

/**
 * Opens the GPU. `onLost` is called once when the device is lost, whatever the reason (the page
 * never destroys its device itself: a 'destroyed' loss is a test's `pantin.loseGpu()` or the
 * browser's); `onError` receives every validation / out-of-memory / internal error that no
 * error scope caught.
 */
export async function initGpu(onLost: (loss: GpuLoss) => void, onError: (msg: string) => void): Promise<Gpu> {
  if (typeof navigator === 'undefined' || !('gpu' in navigator) || !navigator.gpu) {
    throw new NoWebGPUError(
      'navigator.gpu is missing: this browser has no WebGPU, or the page is not served from a secure context (https or localhost)',
    );
  }
  let adapter: GPUAdapter | null;
  try {
    adapter = await navigator.gpu.requestAdapter({ powerPreference: 'high-performance' });
  } catch (e) {
    throw new NoWebGPUError(`requestAdapter failed: ${messageOf(e)}`);
  }
  if (!adapter) {
    throw new NoWebGPUError('no GPU adapter was found (WebGPU may be disabled, or the GPU is blocklisted)');
  }

  const requiredLimits: Record<string, number> = {};
  const offered = adapter.limits as unknown as Record<string, unknown>;
  for (const name of RAISED_LIMITS) {
    const v = offered[name];
    if (typeof v === 'number') requiredLimits[name] = v;
  }
  const requiredFeatures = WANTED_FEATURES.filter((f) => adapter.features.has(f));

  let device: GPUDevice;
  try {
    device = await adapter.requestDevice({ requiredLimits, requiredFeatures, label: 'pantin' });
  } catch (e) {
    throw new NoWebGPUError(`requestDevice failed: ${messageOf(e)}`);
  }

  countBuffers(device);
  void device.lost.then((info) => onLost({ reason: info.reason, message: info.message || 'no message' }));
  device.addEventListener('uncapturederror', (ev: GPUUncapturedErrorEvent) => {
    const kind =
      ev.error instanceof GPUValidationError
        ? 'validation error'
        : ev.error instanceof GPUOutOfMemoryError
          ? 'out of memory'
          : 'GPU error';
    onError(`${kind}: ${ev.error.message}`);
  });

  return { adapter, device, format: navigator.gpu.getPreferredCanvasFormat(), adapterInfo: describeAdapter(adapter) };
}
