// Chapter 6: ragdolls. The ragdoll is built from the mocap skeleton and simulated by rapier3d in
// the Rust core (RagdollJs, WASM). Two worlds run in lockstep, one per joint formulation
// (impulse and multibody joints), so the plots compare their joint drift and step time; the
// panel's choice is the one drawn. This file plays the mocap, hands over, throws balls and draws.
import { pointerClick } from '../../app/pointer';
import type { DemoContext, DemoInstance, DemoState, ParamValue } from '../../app/types';
import { closestPointIndex, type Vec3 } from '../../gpu';
import { libraryClip } from '../../app/motions';
import { loadCore } from '../../app/wasm';
import type { RagdollJs } from '../../pkg/pantin_core.js';

type Core = Awaited<ReturnType<typeof loadCore>>;
type RGBA = [number, number, number, number];

const DT = 1 / 60;
const FORMULATIONS = ['impulse', 'multibody'] as const;
const COLORS = ['#ff9f43', '#5fb3ff'];
const BODY: RGBA = [0.86, 0.72, 0.55, 1];
const MOCAP: RGBA = [0.6, 0.75, 0.9, 1];
const BALL: RGBA = [0.9, 0.3, 0.3, 1];
const BOX: RGBA = [0.55, 0.6, 0.65, 1];
const BALL_RADIUS = 0.08;

/** The BVH text of the library clip `name`. */
const clipText = async (name: string) => (await libraryClip(name)).text;

/** Rotates v by the unit quaternion q = (x, y, z, w). */
function rot(q: ArrayLike<number>, v: Vec3): Vec3 {
  const [x, y, z, w] = [q[0]!, q[1]!, q[2]!, q[3]!];
  // t = 2 q_v × v; v' = v + w t + q_v × t
  const tx = 2 * (y * v[2] - z * v[1]);
  const ty = 2 * (z * v[0] - x * v[2]);
  const tz = 2 * (x * v[1] - y * v[0]);
  return [v[0] + w * tx + (y * tz - z * ty), v[1] + w * ty + (z * tx - x * tz), v[2] + w * tz + (x * ty - y * tx)];
}

/** Quaternion of the rotation vector r (axis × angle). */
function fromRotVec(r: Vec3): [number, number, number, number] {
  const a = Math.hypot(r[0], r[1], r[2]);
  if (a < 1e-12) return [0, 0, 0, 1];
  const s = Math.sin(a / 2) / a;
  return [r[0] * s, r[1] * s, r[2] * s, Math.cos(a / 2)];
}

function qmul(a: ArrayLike<number>, b: ArrayLike<number>): [number, number, number, number] {
  const [ax, ay, az, aw] = [a[0]!, a[1]!, a[2]!, a[3]!];
  const [bx, by, bz, bw] = [b[0]!, b[1]!, b[2]!, b[3]!];
  return [
    aw * bx + ax * bw + ay * bz - az * by,
    aw * by - ax * bz + ay * bw + az * bx,
    aw * bz + ax * by - ay * bx + az * bw,
    aw * bw - ax * bx - ay * by - az * bz,
  ];
}

export async function create(ctx: DemoContext): Promise<DemoInstance> {
  const core: Core = await loadCore();
  const P = ctx.params;
  const num = (k: string) => Number(P[k]);
  const fr = () => ctx.lang() === 'fr';
  const shown = () => (P.formulation === 'multibody' ? 1 : 0);

  let rags: RagdollJs[] = [];
  let clipName = '';
  let t = 0; // mocap time
  let autoLimp = true;
  let stepMs = [0, 0];
  let selected = -1; // joint whose limits are drawn
  let lastPick: { kind: number; body: number; distance: number } | null = null;
  let exploded = '';
  let explodedIn = 0;

  // ---- panel: buttons, readouts, mass table -----------------------------------------------
  const box = document.createElement('div');
  box.className = 'ragdoll-panel';
  box.innerHTML = `
    <div><button data-k="limp"></button> <button data-k="drop"></button> <button data-k="play"></button></div>
    <div data-k="status"></div>
    <div data-k="readout" class="small"></div>
    <div data-k="warnings" class="small warn"></div>
    <details><summary data-k="massTitle"></summary><div data-k="masses" class="small"></div></details>`;
  ctx.info.appendChild(box);
  const el = <T extends HTMLElement>(k: string) => box.querySelector(`[data-k="${k}"]`) as T;

  const plots = [
    ctx.addPlot({
      title: { en: 'Joint drift (largest anchor separation)', fr: 'Dérive des liaisons (plus grand écart des ancres)' },
      xLabel: 't [s]',
      yLabel: 'm',
      mode: 'time',
      window: 600,
      logY: true,
      series: FORMULATIONS.map((f, i) => ({ label: f, color: COLORS[i]! })),
    }),
    ctx.addPlot({
      title: { en: 'Step time', fr: 'Temps de pas' },
      xLabel: 't [s]',
      yLabel: 'ms',
      mode: 'time',
      window: 600,
      series: FORMULATIONS.map((f, i) => ({ label: f, color: COLORS[i]! })),
    }),
  ];

  function labels() {
    el('limp').textContent = fr() ? 'Relâcher' : 'Go limp';
    el('drop').textContent = fr() ? 'Lâcher de haut' : 'Drop from height';
    el('play').textContent = fr() ? 'Revenir à la capture' : 'Back to the mocap';
    el('massTitle').textContent = fr() ? 'Corps, masses et source' : 'Bodies, masses and their source';
  }

  function massTable() {
    const r = rags[0];
    if (!r) return;
    const names = r.names();
    const segs = r.segments();
    const m = r.masses();
    const src = r.mass_sources();
    const radii = r.radii();
    const rows = names
      .map(
        (n, i) =>
          `<tr><td>${n}</td><td>${segs[i]}</td><td>${m[i]!.toFixed(2)}</td><td>${radii[i]!.toFixed(3)}</td><td>${src[i]}</td></tr>`,
      )
      .join('');
    el('masses').innerHTML = `<p>${r.mass_table()}; ${fr() ? 'total' : 'total'} ${r.total_mass().toFixed(1)} kg</p>
      <table><tr><th>${fr() ? 'corps' : 'body'}</th><th>segment</th><th>kg</th><th>${fr() ? 'rayon' : 'radius'} [m]</th><th>source</th></tr>${rows}</table>`;
    const w = r.warnings();
    el('warnings').textContent = w.length ? `${fr() ? 'Avertissements' : 'Warnings'}: ${w.join('; ')}` : '';
  }

  function status() {
    const r = rags[shown()];
    const s = el('status');
    if (exploded) {
      s.className = 'bad';
      s.textContent = exploded;
      return;
    }
    s.className = '';
    s.textContent = r?.limp()
      ? `${fr() ? 'simulation' : 'simulating'} (${P.formulation}), ${r.time().toFixed(2)} s`
      : `${fr() ? 'capture' : 'mocap'} ${clipName}, t = ${t.toFixed(2)} s${autoLimp ? (fr() ? `, relâchement à ${num('limp_at')} s` : `, goes limp at ${num('limp_at')} s`) : ''}`;
  }

  function readout() {
    const r = rags[shown()];
    if (!r || !r.limp()) {
      el('readout').textContent = '';
      return;
    }
    const d = rags.map((x) => x.drift());
    el('readout').textContent = FORMULATIONS.map(
      (f, i) =>
        `${f}: ${fr() ? 'dérive' : 'drift'} ${d[i]!.max.toExponential(2)} m, ${stepMs[i]!.toFixed(3)} ms/${fr() ? 'pas' : 'step'}`,
    ).join(' · ');
  }

  function applyParams() {
    for (const r of rags) {
      for (const k of ['gravity', 'friction', 'restitution', 'iterations', 'damping']) r.set_param(k, num(k));
    }
  }

  async function rebuild() {
    const name = String(P.clip);
    const text = await clipText(name);
    for (const r of rags) r.free();
    rags = [];
    try {
      rags = FORMULATIONS.map((_, i) => {
        const r = new core.RagdollJs(name, text, num('radius_scale'));
        r.set_param('formulation', i);
        r.set_scenery(Boolean(P.stairs), Boolean(P.obstacles));
        return r;
      });
    } catch (e) {
      ctx.notice(`${name}: ${e instanceof Error ? e.message : String(e)}`);
      throw e;
    }
    clipName = name;
    applyParams();
    resetScene();
    massTable();
    fitCamera();
  }

  function resetScene() {
    for (const r of rags) r.play();
    t = 0;
    autoLimp = true;
    exploded = '';
    stepMs = [0, 0];
    selected = -1;
    for (const p of plots) p.clear();
    status();
    readout();
  }

  function goLimp(at = t) {
    for (const r of rags) r.go_limp(at);
    t = at;
    autoLimp = false;
    exploded = '';
    for (const p of plots) p.clear();
    status();
  }

  function drop(h = num('drop_height')) {
    for (const r of rags) r.drop_from(t, h);
    autoLimp = false;
    exploded = '';
    for (const p of plots) p.clear();
    status();
  }

  function fitCamera() {
    const r = rags[0];
    if (!r) return;
    const c = r.mocap_capsules(0);
    let hi = 0;
    for (let i = 1; i < c.length; i += 3) hi = Math.max(hi, c[i]!);
    ctx.renderer.camera.fit([0, hi / 2, 0], Math.max(1.2, hi * 1.3));
  }

  el('limp').addEventListener('click', () => goLimp());
  el('drop').addEventListener('click', () => drop());
  el('play').addEventListener('click', () => {
    resetScene();
    autoLimp = false;
  });

  // ---- click: throw a ball along the picking ray, select the joint of the body hit --------
  const canvas = ctx.canvas;
  function throwAt(clientX: number, clientY: number) {
    const ray = ctx.renderer.pickRay(clientX, clientY);
    const r = rags[shown()];
    if (!r) return;
    if (!r.limp()) {
      // in the mocap: select the body nearest the ray (capsule centres)
      const c = r.mocap_capsules(t);
      const centres = new Float32Array(c.length / 2);
      for (let b = 0; b < c.length / 6; b++)
        for (let k = 0; k < 3; k++) centres[3 * b + k] = (c[6 * b + k]! + c[6 * b + 3 + k]!) / 2;
      const b = closestPointIndex(ray.origin, ray.dir, centres, 0.15);
      if (b >= 0) selectBody(b);
      return;
    }
    const hit = r.pick(ray.origin[0], ray.origin[1], ray.origin[2], ray.dir[0], ray.dir[1], ray.dir[2]);
    lastPick = hit ?? { kind: 0, body: -1, distance: Infinity };
    if (lastPick.kind === 1) selectBody(lastPick.body);
    for (const x of rags)
      x.throw_ball(
        ray.origin[0],
        ray.origin[1],
        ray.origin[2],
        ray.dir[0],
        ray.dir[1],
        ray.dir[2],
        num('ball_speed'),
        BALL_RADIUS,
        num('ball_mass'),
      );
  }
  function selectBody(b: number) {
    // the joint whose child is body b (the root has none: its first child joint)
    const child = rags[0]!.joint_children();
    selected = child.indexOf(b);
    if (selected < 0 && child.length > 0) selected = 0;
  }
  const stopClick = pointerClick(
    canvas,
    (e) => !e.shiftKey,
    (e) => throwAt(e.clientX, e.clientY),
  );

  // ---- joint limits drawn as cones and arcs ----------------------------------------------
  function drawLimits(r: RagdollJs) {
    const f = r.joint_frames(t);
    const nj = f.length / 15;
    const which =
      P.limits === 'all' ? [...Array(nj).keys()] : P.limits === 'selected' && selected >= 0 ? [selected] : [];
    const L = 0.15;
    for (const j of which) {
      const o = 15 * j;
      const a: Vec3 = [f[o]!, f[o + 1]!, f[o + 2]!];
      const q = f.subarray(o + 3, o + 7);
      const yc: Vec3 = [f[o + 7]!, f[o + 8]!, f[o + 9]!];
      const kind = f[o + 10]!;
      const [l0, l1, l2, l3] = [f[o + 11]!, f[o + 12]!, f[o + 13]!, f[o + 14]!];
      const at = (v: Vec3, s = L): number[] => [a[0] + s * v[0], a[1] + s * v[1], a[2] + s * v[2]];
      const axes: [Vec3, RGBA][] = [
        [
          [1, 0, 0],
          [1, 0.3, 0.3, 1],
        ],
        [
          [0, 1, 0],
          [0.3, 1, 0.3, 1],
        ],
        [
          [0, 0, 1],
          [0.35, 0.55, 1, 1],
        ],
      ];
      for (const [v, c] of axes) ctx.renderer.lines(new Float32Array([...a, ...at(rot(q, v), 0.6 * L)]), c);
      const pts: number[] = [];
      if (kind === 0) {
        // swing cone: the bone axis y turned by the rotation vector (sx cos φ, 0, sz sin φ)
        for (let k = 0; k <= 48; k++) {
          const phi = (2 * Math.PI * k) / 48;
          const dq = fromRotVec([l0 * Math.cos(phi), 0, l1 * Math.sin(phi)]);
          pts.push(...at(rot(qmul(q, dq), [0, 1, 0])));
        }
        const spokes: number[] = [];
        for (let k = 0; k < 48; k += 6) spokes.push(...a, ...pts.slice(3 * k, 3 * k + 3));
        ctx.renderer.lines(new Float32Array(spokes), [1, 0.8, 0.3, 0.6]);
        // twist arc: x turned about y from lo to hi
        const arc: number[] = [];
        for (let k = 0; k <= 24; k++)
          arc.push(...at(rot(qmul(q, fromRotVec([0, l2 + ((l3 - l2) * k) / 24, 0])), [1, 0, 0]), 0.8 * L));
        ctx.renderer.polyline(new Float32Array(arc), [0.3, 1, 0.6, 1]);
      } else {
        // hinge: the bone axis turned about x from lo to hi
        for (let k = 0; k <= 32; k++)
          pts.push(...at(rot(qmul(q, fromRotVec([l0 + ((l1 - l0) * k) / 32, 0, 0])), [0, 1, 0])));
        ctx.renderer.lines(new Float32Array([...a, ...pts.slice(0, 3), ...a, ...pts.slice(-3)]), [1, 0.8, 0.3, 0.8]);
      }
      ctx.renderer.polyline(new Float32Array(pts), [1, 0.8, 0.3, 1]);
      ctx.renderer.lines(new Float32Array([...a, ...at(yc, 1.3 * L)]), [1, 1, 0.2, 1]);
    }
  }

  function record() {
    const r = rags[shown()];
    if (!r?.limp()) return;
    const time = r.time();
    plots[0]!.push(
      time,
      rags.map((x) => Math.max(1e-9, x.drift().max)),
    );
    plots[1]!.push(time, stepMs);
  }

  function check(): boolean {
    if (!exploded) return true;
    const f = FORMULATIONS[explodedIn]!;
    ctx.explode({
      en: `The ${f} ragdoll: ${exploded}. Lower the ball speed, ball mass or restitution, raise the solver iterations, then reset.`,
      fr: `La poupée ${f} : ${exploded}. Réduisez la vitesse ou la masse des balles ou la restitution, augmentez les itérations, puis remettez à zéro.`,
    });
    return false;
  }

  labels();
  ctx.renderer.camera.yaw = 0.7;
  ctx.renderer.camera.pitch = 0.25;
  await rebuild();

  let frames = 0;
  const inst: DemoInstance = {
    dt: () => DT,
    step(n) {
      const r0 = rags[0];
      if (!r0) return;
      let left = n;
      if (!r0.limp()) {
        // the mocap plays; the automatic hand-over happens at limp_at
        while (left > 0 && !rags[0]!.limp()) {
          t += DT;
          left--;
          if (autoLimp && t >= num('limp_at') - 1e-9) goLimp(t);
        }
        if (left === 0) return;
      }
      for (let i = 0; i < rags.length; i++) {
        const t0 = performance.now();
        const why = rags[i]!.step(left);
        stepMs[i] = (performance.now() - t0) / left;
        if (why && !exploded) {
          exploded = why;
          explodedIn = i;
        }
      }
      record();
      check();
    },
    reset() {
      resetScene();
    },
    paramChanged(key: string, _value: ParamValue) {
      if (key === 'formulation') {
        status();
        readout();
        return;
      }
      if (['clip', 'radius_scale', 'stairs', 'obstacles', 'limp_at'].includes(key)) {
        void rebuild();
        return;
      }
      if (['gravity', 'friction', 'restitution', 'iterations', 'damping'].includes(key)) applyParams();
    },
    frame() {
      if (++frames % 10 === 0) {
        status();
        readout();
      }
    },
    render() {
      const rd = ctx.renderer;
      rd.ground({ size: 12, gridStep: 0.5 });
      const r = rags[shown()];
      if (!r) return;
      const b = r.boxes();
      for (let k = 0; k < b.length; k += 6)
        rd.box([b[k]!, b[k + 1]!, b[k + 2]!], [b[k + 3]!, b[k + 4]!, b[k + 5]!], BOX);
      const caps = r.limp() ? r.capsules() : r.mocap_capsules(t);
      const n = caps.length / 6;
      if (n > 0) {
        const a = new Float32Array(3 * n);
        const e = new Float32Array(3 * n);
        for (let i = 0; i < n; i++) {
          a.set(caps.subarray(6 * i, 6 * i + 3), 3 * i);
          e.set(caps.subarray(6 * i + 3, 6 * i + 6), 3 * i);
        }
        rd.capsules(a, e, new Float32Array(r.radii()), r.limp() ? BODY : MOCAP);
      }
      const balls = r.balls();
      for (let k = 0; k < balls.length; k += 4) rd.spheres(balls.subarray(k, k + 3), balls[k + 3]!, BALL);
      drawLimits(r);
    },
    time: () => (rags[shown()]?.limp() ? t + rags[shown()]!.time() : t),
    getState(): DemoState {
      const r = rags[shown()];
      if (!r) return { t };
      const d = r.drift();
      return {
        t,
        limp: r.limp() ? 1 : 0,
        simTime: r.time(),
        bodies: new Float64Array(r.limp() ? r.bodies() : r.mocap_bodies(t)),
        driftMax: d.max,
        driftMean: d.mean,
        maxSpeed: r.max_speed(),
        balls: new Float32Array(r.balls()),
      };
    },
    setState(s) {
      if (typeof s.t !== 'number') throw new Error('setState expects { t: mocap seconds }');
      resetScene();
      autoLimp = false;
      t = s.t;
    },
    actions: {
      /** Goes limp at mocap time t (default: now). */
      goLimp: (at: unknown) => {
        goLimp(at === undefined ? t : Number(at));
        return true;
      },
      /** Drops the ragdoll from h m (default: the drop height slider). */
      drop: (h: unknown) => {
        drop(h === undefined ? num('drop_height') : Number(h));
        return true;
      },
      /** Back to the mocap, automatic hand-over off. */
      play: () => {
        resetScene();
        autoLimp = false;
        return true;
      },
      /** FNV-1a hash of a formulation's world ('impulse' | 'multibody', default: the shown one). */
      hash: (f: unknown) =>
        rags[f === undefined ? shown() : FORMULATIONS.indexOf(String(f) as 'impulse')]?.hash() ?? '',
      /** The scene of `pantin ragdoll run --limp-at T --steps N --formulation F` with the page's parameters; returns its hash. */
      runScene: (limpAt: unknown, steps: unknown, f: unknown) => {
        const i = FORMULATIONS.indexOf(String(f ?? P.formulation) as 'impulse');
        const r = rags[i < 0 ? 0 : i]!;
        r.run_scene(Number(limpAt));
        const why = r.step(Number(steps));
        return { hash: r.hash(), exploded: why || null, drift: r.drift().max };
      },
      /** Body states of the mocap at t: 13 per body (position, quaternion, linear, angular velocity). */
      mocapBodies: (at: unknown) => new Float64Array(rags[shown()]!.mocap_bodies(Number(at ?? t))),
      /** Client (CSS px) coordinates of body b's centre in the current view. */
      screenOf: (b: unknown) => {
        const r = rags[shown()]!;
        const st = r.limp() ? r.bodies() : r.mocap_bodies(t);
        const i = 13 * Number(b);
        const p = [st[i]!, st[i + 1]!, st[i + 2]!, 1];
        const m = ctx.renderer.camera.viewProj(canvas.width / Math.max(1, canvas.height));
        const clip = [0, 1, 2, 3].map(
          (row) => m[row]! * p[0]! + m[4 + row]! * p[1]! + m[8 + row]! * p[2]! + m[12 + row]! * p[3]!,
        );
        const rect = canvas.getBoundingClientRect();
        return {
          x: rect.left + ((clip[0]! / clip[3]! + 1) / 2) * rect.width,
          y: rect.top + ((1 - clip[1]! / clip[3]!) / 2) * rect.height,
        };
      },
      /** What the last click's ray hit: kind 1 a ragdoll body, 2 the scenery, 0 nothing. */
      lastPick: () => lastPick,
      /** Bodies: names, segments, masses, radii, mass table. */
      info: () => {
        const r = rags[0]!;
        return {
          clip: clipName,
          names: r.names(),
          segments: r.segments(),
          masses: Array.from(r.masses()),
          radii: Array.from(r.radii()),
          massTable: r.mass_table(),
          totalMass: r.total_mass(),
          warnings: r.warnings(),
          joints: r.joint_count(),
          selected,
        };
      },
      /** Step time in the page, rendering off: the grid scene of `pantin ragdoll bench`. */
      bench: async (opts: unknown) => {
        const o = (opts ?? {}) as {
          count?: number;
          seconds?: number;
          formulation?: string;
          iterations?: number;
          dt?: number;
          clip?: string;
        };
        const count = Math.round(o.count ?? 1);
        const seconds = o.seconds ?? 2;
        const formulation = o.formulation === 'multibody' ? 'multibody' : 'impulse';
        const iterations = Math.round(o.iterations ?? 8);
        const dt = o.dt ?? DT;
        const text = await clipText(o.clip ?? 'walk');
        const b = new core.RagdollBenchJs(text, count, formulation === 'multibody' ? 1 : 0, iterations, dt);
        try {
          const steps = Math.max(1, Math.round(seconds / dt));
          const t0 = performance.now();
          b.step(steps);
          const ms = (performance.now() - t0) / steps;
          return { ms_per_step: ms, count, bodies: b.bodies(), formulation, iterations, steps, hash: b.hash() };
        } finally {
          b.free();
        }
      },
    },
    dispose() {
      stopClick();
      for (const r of rags) r.free();
      rags = [];
    },
  };
  return inst;
}
