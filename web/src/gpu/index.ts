// Public API of the WebGPU layer: device set-up, orbit camera, immediate-mode renderer, ray picking.
export { NoWebGPUError, initGpu, liveGpuBuffers, unlessLost, type Gpu, type GpuLoss } from './device';
export { OrbitCamera, type Vec3 } from './camera';
export {
  Renderer,
  type CapturedPixels,
  type DynamicMesh,
  type HeightField,
  type HeightFieldColors,
  type HeightFieldOptions,
  type MeshOptions,
  type RendererOptions,
  type RGBA,
} from './renderer';
export { closestPointIndex, rayPlane, raySphere } from './pick';
