// The chapter's two scenes behind one read-out: the planar biped (SimbiconLabJs) and the 3D walk
// on the DeepMimic ragdoll (SimbiconLab3dJs) give the panel, the plots and the tests the same
// View (the FSM, the feedback terms, the torques, the fall), each from its core read-out.
import type { SimbiconLab3dJs, SimbiconLabJs } from '../../pkg/pantin_core.js';

export type Scene = { kind: '2d'; lab: SimbiconLabJs } | { kind: '3d'; lab: SimbiconLab3dJs };

export interface View {
  kind: '2d' | '3d';
  time: number;
  steps: number;
  state: number;
  nStates: number;
  cause: string;
  stateSince: number;
  stance: number;
  /** The legs' names (2d: A, B; 3d: right, left). */
  legs: [string, string];
  fallTime: number;
  fallState: number;
  fallReason: string;
  fallPush: number;
  stopped: string;
  /** Centre of mass x, y, z (m) and velocity (m/s); z is 0 in 2d. */
  com: number[];
  distance: number;
  footfalls: number;
  /** 2d: the trunk's angle (world) and its target; 3d: the pelvis's tilt from upright, no target. */
  trunk: number;
  trunkTarget: number | null;
  /** Hip (2d) or pelvis (3d) above the ground (m). */
  height: number;
  /** The push under way: sagittal (forward +) and lateral (right +) N. */
  push: number;
  pushLat: number;
  /** Balance feedback: d and v (sagittal; 3d also coronal), the swing hip's target(s). */
  d: number[];
  v: number[];
  swing: number[];
  joints: string[];
  tau: number[];
  maxTau: number[];
  limits: number[];
  /** The six plotted torques: hip, knee, ankle of leg A (3d: right), then B (left). */
  legTau: number[];
  /** The plots' ± limit line (the hips'). */
  legLimit: number;
}

/** The scene's read-out as a View. */
export function viewOf(s: Scene): View {
  if (s.kind === '2d') {
    const r = s.lab.readout();
    const limit = s.lab.torque_limit();
    const tau = Array.from(r.tau);
    return {
      kind: '2d',
      time: r.time,
      steps: r.steps,
      state: r.state,
      nStates: s.lab.n_states(),
      cause: r.cause,
      stateSince: r.stateSince,
      stance: r.stance,
      legs: ['A', 'B'],
      fallTime: r.fallTime,
      fallState: r.fallState,
      fallReason: r.fallReason,
      fallPush: r.fallPush,
      stopped: r.stopped,
      com: [r.com[0]!, r.com[1]!, 0, r.com[2]!, r.com[3]!, 0],
      distance: r.distance,
      footfalls: r.footfalls,
      trunk: r.trunk,
      trunkTarget: r.targets[0]!,
      height: r.hipHeight,
      push: r.push,
      pushLat: 0,
      d: [r.d],
      v: [r.v],
      swing: [r.targets[1]!],
      joints: s.lab.joint_names(),
      tau,
      maxTau: Array.from(r.maxTau),
      limits: tau.map(() => limit),
      legTau: tau,
      legLimit: limit,
    };
  }
  const r = s.lab.readout();
  const joints = s.lab.joint_names();
  const limits = Array.from(s.lab.limits());
  const tau = Array.from(r.tau);
  const at = (n: string) => tau[joints.indexOf(n)] ?? 0;
  return {
    kind: '3d',
    time: r.time,
    steps: r.steps,
    state: r.state,
    nStates: s.lab.n_states(),
    cause: r.cause,
    stateSince: r.stateSince,
    stance: r.stance,
    legs: ['right', 'left'],
    fallTime: r.fallTime,
    fallState: r.fallState,
    fallReason: r.fallReason,
    fallPush: r.fallPush,
    stopped: r.stopped,
    com: Array.from(r.com),
    distance: r.distance,
    footfalls: r.footfalls,
    trunk: r.tilt,
    trunkTarget: null,
    height: r.pelvisHeight,
    push: r.push[0]!,
    pushLat: r.push[1]!,
    d: Array.from(r.d),
    v: Array.from(r.v),
    swing: Array.from(r.swing),
    joints,
    tau,
    maxTau: Array.from(r.maxTau),
    limits,
    legTau: ['hip_r', 'knee_r', 'ankle_r', 'hip_l', 'knee_l', 'ankle_l'].map(at),
    legLimit: limits[joints.indexOf('hip_r')] ?? 0,
  };
}
