// Orbit camera: the eye turns around a target point on a sphere of radius `distance`; y is up.
import { mat4 } from 'wgpu-matrix';

export type Vec3 = [number, number, number];

/** Orbit speed: radians per pixel dragged. */
const ORBIT_SPEED = 0.006;
/** Zoom speed: distance is multiplied by exp(ZOOM_SPEED · wheel pixels). */
const ZOOM_SPEED = 0.0015;
/** Pitch stays this far (rad) from the poles, where lookAt with up = +y is undefined. */
const POLE_MARGIN = 0.01;

type DragMode = 'orbit' | 'pan';

export class OrbitCamera {
  /** Point looked at (m). */
  target: Vec3 = [0, 1, 0];
  /** Eye-to-target distance (m). */
  distance = 6;
  /** Rotation of the eye about +y (rad); 0 puts the eye on the +z side of the target. */
  yaw = 0.6;
  /** Elevation of the eye above the target's horizontal plane (rad), in (-π/2, π/2). */
  pitch = 0.35;
  /** Vertical field of view (rad). */
  fovY = Math.PI / 4;
  /** When false, pointer and wheel input are ignored (a demo dragging a particle sets this). */
  enabled = true;
  /** Zoom limits (m). */
  minDistance = 0.02;
  maxDistance = 1e4;

  private canvas: HTMLCanvasElement | null = null;
  private drag: { mode: DragMode; id: number; x: number; y: number } | null = null;
  private readonly abort = new Set<() => void>();

  /** Eye position (m). */
  eye(): Vec3 {
    const cp = Math.cos(this.pitch);
    const t = this.target;
    const d = this.distance;
    return [t[0] + d * cp * Math.sin(this.yaw), t[1] + d * Math.sin(this.pitch), t[2] + d * cp * Math.cos(this.yaw)];
  }

  /** Near and far clip distances (m), scaled with the orbit distance to keep depth precision. */
  clipRange(): [number, number] {
    return [Math.max(1e-3, this.distance * 0.005), this.distance * 200 + 100];
  }

  view(): Float32Array {
    return mat4.lookAt(this.eye(), this.target, [0, 1, 0]);
  }

  /** WebGPU perspective projection (depth 0 at near, 1 at far). */
  proj(aspect: number): Float32Array {
    const [near, far] = this.clipRange();
    return mat4.perspective(this.fovY, aspect, near, far);
  }

  viewProj(aspect: number): Float32Array {
    return mat4.multiply(this.proj(aspect), this.view());
  }

  /** Frames a sphere of the given centre and radius (m) in the vertical field of view. */
  fit(center: Vec3, radius: number): void {
    this.target = [center[0], center[1], center[2]];
    const r = Math.max(radius, 1e-3);
    this.distance = Math.min(this.maxDistance, Math.max(this.minDistance, (1.1 * r) / Math.sin(this.fovY / 2)));
  }

  /**
   * Left-drag orbits, right-drag (or shift + left-drag, or middle-drag) pans, the wheel zooms;
   * with the canvas focused, the arrow keys orbit (shift + arrows pan) and + / − zoom.
   * Attaching again first detaches from the previous canvas.
   */
  attach(canvas: HTMLCanvasElement): void {
    this.detach();
    this.canvas = canvas;
    canvas.style.touchAction = 'none';
    const on = <K extends keyof HTMLElementEventMap>(
      type: K,
      fn: (ev: HTMLElementEventMap[K]) => void,
      opts?: AddEventListenerOptions,
    ): void => {
      canvas.addEventListener(type, fn, opts);
      this.abort.add(() => canvas.removeEventListener(type, fn, opts));
    };
    on('pointerdown', (e) => this.onDown(e));
    on('pointermove', (e) => this.onMove(e));
    on('pointerup', (e) => this.onUp(e));
    on('pointercancel', (e) => this.onUp(e));
    on('wheel', (e) => this.onWheel(e), { passive: false });
    on('contextmenu', (e) => e.preventDefault());
    on('keydown', (e) => this.onKey(e));
  }

  /** The keyboard's orbit, pan and zoom (the canvas has the focus). */
  private onKey(e: KeyboardEvent): void {
    if (!this.enabled) return;
    const step = 40; // as a 40-pixel drag
    const arrows: Record<string, [number, number]> = {
      ArrowLeft: [-step, 0],
      ArrowRight: [step, 0],
      ArrowUp: [0, -step],
      ArrowDown: [0, step],
    };
    const a = arrows[e.key];
    if (a) {
      if (e.shiftKey) this.pan(a[0], a[1]);
      else this.orbitBy(a[0], a[1]);
    } else if (e.key === '+' || e.key === '=') this.zoomBy(-120);
    else if (e.key === '-' || e.key === '_') this.zoomBy(120);
    else return;
    e.preventDefault();
  }

  /** Removes the listeners installed by `attach`. */
  detach(): void {
    for (const off of this.abort) off();
    this.abort.clear();
    this.canvas = null;
    this.drag = null;
  }

  private onDown(e: PointerEvent): void {
    if (!this.enabled || this.drag || !this.canvas) return;
    let mode: DragMode;
    if (e.button === 0) mode = e.shiftKey ? 'pan' : 'orbit';
    else if (e.button === 1 || e.button === 2) mode = 'pan';
    else return;
    this.drag = { mode, id: e.pointerId, x: e.clientX, y: e.clientY };
    this.canvas.setPointerCapture(e.pointerId);
    e.preventDefault();
  }

  private onMove(e: PointerEvent): void {
    const drag = this.drag;
    if (!drag || e.pointerId !== drag.id) return;
    if (!this.enabled) {
      // A demo took over this drag (it grabbed a particle in its own pointerdown handler).
      this.onUp(e);
      return;
    }
    const dx = e.clientX - drag.x;
    const dy = e.clientY - drag.y;
    drag.x = e.clientX;
    drag.y = e.clientY;
    if (drag.mode === 'orbit') this.orbitBy(dx, dy);
    else this.pan(dx, dy);
  }

  /** Orbits as a drag of (dx, dy) screen pixels. */
  private orbitBy(dx: number, dy: number): void {
    this.yaw -= dx * ORBIT_SPEED;
    this.pitch = Math.min(
      Math.PI / 2 - POLE_MARGIN,
      Math.max(-Math.PI / 2 + POLE_MARGIN, this.pitch + dy * ORBIT_SPEED),
    );
  }

  /** Zooms as the wheel's `pixels` (positive: out). */
  private zoomBy(pixels: number): void {
    const d = this.distance * Math.exp(pixels * ZOOM_SPEED);
    this.distance = Math.min(this.maxDistance, Math.max(this.minDistance, d));
  }

  private onUp(e: PointerEvent): void {
    const drag = this.drag;
    if (!drag || e.pointerId !== drag.id) return;
    this.drag = null;
    if (this.canvas?.hasPointerCapture(e.pointerId)) this.canvas.releasePointerCapture(e.pointerId);
  }

  private onWheel(e: WheelEvent): void {
    if (!this.enabled) return;
    e.preventDefault();
    this.zoomBy(e.deltaMode === 1 ? e.deltaY * 16 : e.deltaMode === 2 ? e.deltaY * 400 : e.deltaY);
  }

  /** Moves the target so that the point under the cursor follows it (screen pixels). */
  private pan(dx: number, dy: number): void {
    const h = Math.max(1, this.canvas?.clientHeight ?? 1);
    const s = (2 * this.distance * Math.tan(this.fovY / 2)) / h; // metres per pixel at the target
    const cy = Math.cos(this.yaw);
    const sy = Math.sin(this.yaw);
    const sp = Math.sin(this.pitch);
    const cp = Math.cos(this.pitch);
    // right = d(eye)/d(yaw) and up = d(eye)/d(pitch), both normalised
    const [rx, ry, rz] = [cy, 0, -sy];
    const [ux, uy, uz] = [-sp * sy, cp, -sp * cy];
    const [tx, ty, tz] = this.target;
    this.target = [tx + s * (-dx * rx + dy * ux), ty + s * (-dx * ry + dy * uy), tz + s * (-dx * rz + dy * uz)];
  }
}
