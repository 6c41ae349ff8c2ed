// The clip being played: its time, the pose sampled from the core, the trails and the camera fit.
import type { DemoState, ParamValues } from '../../app/types';
import type { OrbitCamera } from '../../gpu';
import type { MocapClipJs } from '../../pkg/pantin_core.js';

/** Where the clip came from (shown in the panel, returned by the `info` action). */
export interface ClipInfo {
  name: string;
  source: string;
  licence: string;
}

/** The fixed playback step (s). */
export const DT = 1 / 60;
/** Points kept per trail. */
const TRAIL = 240;

/** The clip and where the playback is in it; the parameters (unit, up, loop, interpolate,
 * trails, speed) are read live from `P`. */
export class Player {
  clip: MocapClipJs | null = null;
  info: ClipInfo = { name: '', source: '', licence: '' };
  /** Playback time (s). */
  t = 0;
  /** What the core detected for the current clip. */
  detected = { unit: 'm', up: 'Y' };
  /** The pose at `t`: joints (3·J) then end sites (3·E), metres, Y-up; then joint quaternions (4·J). */
  world: Float32Array = new Float32Array(0);
  trails: number[][] = [];

  constructor(
    private readonly P: ParamValues,
    private readonly camera: OrbitCamera,
  ) {}

  /** Replaces the clip (the previous one is freed) and shows it from t = 0. */
  replace(next: MocapClipJs, about: ClipInfo) {
    this.clip?.free();
    this.clip = next;
    this.info = about;
    this.detected = { unit: next.unit(), up: next.up() };
    this.applyUnits();
    this.t = 0;
    this.resetTrails();
    this.pose();
    this.fitCamera();
  }

  applyUnits() {
    if (!this.clip) return;
    const u = String(this.P.unit);
    const up = String(this.P.up);
    this.clip.set_units(u === 'auto' ? this.detected.unit : u, up === 'auto' ? this.detected.up : up);
  }

  /** Advances n fixed steps at the chosen speed, recording the trails on the way. */
  advance(n: number) {
    const clip = this.clip;
    if (!clip) return;
    for (let i = 0; i < n; i++) {
      this.t += DT * Number(this.P.speed);
      if (!this.P.loop) this.t = Math.min(this.t, clip.duration());
      if (n <= 600 || i % Math.ceil(n / 600) === 0) {
        this.pose();
        this.recordTrails();
      }
    }
    this.pose();
  }

  frameIndex(): number {
    const clip = this.clip;
    if (!clip) return 0;
    const d = clip.duration();
    const local = this.P.loop && d > 0 ? this.t - Math.floor(this.t / d) * d : Math.min(this.t, d);
    return Math.min(clip.frames() - 1, Math.round(local / clip.frame_time()));
  }

  pose() {
    const clip = this.clip;
    if (!clip) return;
    if (this.P.interpolate) {
      this.world = clip.sample_world(this.t, Boolean(this.P.loop));
    } else {
      // whole frames only (no slerp), keeping the looped root motion
      const d = clip.duration();
      const cycles = this.P.loop && d > 0 ? Math.floor(this.t / d) : 0;
      this.world = clip.sample_world(cycles * d + this.frameIndex() * clip.frame_time(), Boolean(this.P.loop));
    }
  }

  private trailPoints(): number[] {
    const clip = this.clip;
    if (!clip) return [];
    const nj = clip.joint_count();
    const ne = clip.end_site_count();
    switch (String(this.P.trails)) {
      case 'ends':
        return Array.from({ length: ne }, (_, e) => nj + e);
      case 'root':
        return [0];
      case 'all':
        return Array.from({ length: nj }, (_, j) => j);
      default:
        return [];
    }
  }

  resetTrails() {
    this.trails = this.trailPoints().map(() => []);
  }

  private recordTrails() {
    const pts = this.trailPoints();
    if (pts.length !== this.trails.length) this.resetTrails();
    const world = this.world;
    pts.forEach((p, i) => {
      const tr = this.trails[i]!;
      tr.push(world[3 * p]!, world[3 * p + 1]!, world[3 * p + 2]!);
      if (tr.length > 3 * TRAIL) tr.splice(0, 3);
    });
  }

  fitCamera() {
    const clip = this.clip;
    const world = this.world;
    if (!clip || world.length === 0) return;
    const n = clip.joint_count() + clip.end_site_count();
    const lo = [Infinity, Infinity, Infinity];
    const hi = [-Infinity, -Infinity, -Infinity];
    for (let i = 0; i < n; i++) {
      for (let k = 0; k < 3; k++) {
        lo[k] = Math.min(lo[k]!, world[3 * i + k]!);
        hi[k] = Math.max(hi[k]!, world[3 * i + k]!);
      }
    }
    const c: [number, number, number] = [(lo[0]! + hi[0]!) / 2, (lo[1]! + hi[1]!) / 2, (lo[2]! + hi[2]!) / 2];
    const r = Math.max(0.5, Math.hypot(hi[0]! - lo[0]!, hi[1]! - lo[1]!, hi[2]! - lo[2]!) * 0.9);
    this.camera.fit(c, r);
  }

  /** What pantin.state() returns. */
  state(): DemoState {
    const clip = this.clip;
    if (!clip) return { t: this.t };
    return {
      t: this.t,
      frame: this.frameIndex(),
      frames: clip.frames(),
      joints: clip.joint_count(),
      endSites: clip.end_site_count(),
      frameTime: clip.frame_time(),
      scale: clip.scale(),
      /** joints (3·J) then end sites (3·E), metres, Y-up; then joint quaternions (4·J) */
      world: this.world.slice(),
    };
  }

  dispose() {
    this.clip?.free();
    this.clip = null;
  }
}
