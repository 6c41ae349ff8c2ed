// Chapter 3: cloth. Two copies of the same grid run side by side under two solvers of the Rust
// core (ClothJs, WASM): mass-spring with an integrator of chapter 1, PBD or XPBD. This file only
// forwards parameters, draws the meshes and obstacles, handles grabbing and plots the metrics.
import { pointerDrag } from '../../app/pointer';
import type { DemoContext, DemoInstance, DemoState, ParamValue, Text } from '../../app/types';
import { closestPointIndex, rayPlane, type DynamicMesh, type Vec3 } from '../../gpu';
import { loadCore } from '../../app/wasm';
import type { ClothMetrics } from '../../pkg/pantin_core.js';
import { SOLVER_CODES } from './meta';

type Core = Awaited<ReturnType<typeof loadCore>>;
type ClothJs = InstanceType<Core['ClothJs']>;

/** Horizontal distance (m) between the two cloths' centres, in units of the cloth size. */
/** pantin.state()'s metricsA/B: [t, steps, energy, max stretch, RMS constraint error, work per step]. */
const metricsArray = (m: ClothMetrics) =>
  Float64Array.from([m.t, m.steps, m.energy, m.maxStretch, m.constraintError, m.workPerStep]);

const GAP = 1.4;
/** Largest work of one step of one cloth (constraint projections); more is cut with a notice. */
const MAX_WORK = 2e7;
/** Self-collision is on by default up to this many particles (64²). */
const SELF_MAX = 64 * 64;
const COLORS = ['#ff9f43', '#5fb3ff'];
const MESH_COLORS: [number, number, number, number][] = [
  [0.95, 0.62, 0.26, 1],
  [0.37, 0.7, 1.0, 1],
];
const SPHERE_R = 0.25;
const CAPSULE_R = 0.1;
const PIN_CODES: Record<string, number> = { none: 0, corners: 1, top_edge: 2 };

export async function create(ctx: DemoContext): Promise<DemoInstance> {
  const core = await loadCore();
  const P = ctx.params;
  const num = (k: string) => Number(P[k]);
  const fr = () => ctx.lang() === 'fr';
  const cloths: ClothJs[] = [new core.ClothJs(), new core.ClothJs()];
  let meshes: DynamicMesh[] = [];
  let stepMs = [0, 0];
  const offsets: number[] = [-GAP / 2, GAP / 2];
  let grabbed: { i: number; c: number; point: Vec3; normal: Vec3 } | null = null;
  let debugPairs: Uint32Array | null = null;

  const solverOf = (c: number) => String(P[c === 0 ? 'solver_a' : 'solver_b']);
  const codeOf = (c: number) => SOLVER_CODES[solverOf(c)] ?? 6;

  /** Values the core gets, by core parameter name (the demo's keys map onto them). */
  function coreParams(c: number): Record<string, number> {
    const obs = String(P.obstacles);
    const [ox, oy, oz] = [num('obstacle_x'), num('obstacle_y'), num('obstacle_z')];
    const n = Math.round(num('nx')) * Math.round(num('ny'));
    return {
      solver: codeOf(c),
      dt: num('dt'),
      mass: num('mass'),
      bending: num('bending'),
      wind_x: num('wind'),
      air: num('air'),
      g: num('g'),
      k: num('k'),
      nu: num('nu'),
      iterations: Math.round(num('iterations')),
      stiffness: num('stiffness'),
      stiffness_correction: P.correction ? 1 : 0,
      compliance: num('compliance'),
      substeps: Math.round(num('substeps')),
      damping: num('damping'),
      response: P.response === 'penalty' ? 0 : 1,
      restitution: num('restitution'),
      friction: num('friction'),
      k_pen: num('k_pen'),
      sphere: obs === 'sphere' || obs === 'both' ? 1 : 0,
      sphere_x: ox,
      sphere_y: oy,
      sphere_z: oz,
      sphere_r: SPHERE_R,
      capsule: obs === 'capsule' || obs === 'both' ? 1 : 0,
      capsule_ax: ox - 0.4,
      capsule_ay: oy - 0.15,
      capsule_az: oz + 0.3,
      capsule_bx: ox + 0.4,
      capsule_by: oy - 0.15,
      capsule_bz: oz + 0.3,
      capsule_r: CAPSULE_R,
      self_collision: P.self_collision && n <= SELF_MAX ? 1 : 0,
    };
  }

  function notice(en: string, frText: string) {
    ctx.notice({ en, fr: frText });
  }

  /** Sends every live parameter to both cores, keeping the work of one step under MAX_WORK. */
  function applyParams() {
    for (let c = 0; c < 2; c++) {
      const cl = cloths[c]!;
      const p = coreParams(c);
      for (const [k, v] of Object.entries(p)) cl.set_param(k, v);
      const links = cl.link_pairs().length / 2;
      if (cl.metrics().workPerStep > MAX_WORK) {
        const subs = Math.max(1, Math.min(p.substeps!, Math.floor(MAX_WORK / links)));
        const it = Math.max(1, Math.min(p.iterations!, Math.floor(MAX_WORK / (links * subs))));
        cl.set_param('substeps', subs);
        cl.set_param('iterations', it);
        notice(
          `work per step capped at ${MAX_WORK.toExponential(0)} projections: ${it} iterations × ${subs} substeps on ${links} links`,
          `travail par pas limité à ${MAX_WORK.toExponential(0)} projections : ${it} itérations × ${subs} sous-pas sur ${links} liens`,
        );
      }
    }
  }

  /** Rebuilds both grids (N, M, pinning) and their meshes. */
  function rebuild() {
    for (const cl of cloths) {
      for (const k of ['nx', 'ny'] as const) {
        const msg = cl.set_param(k, num(k));
        if (msg) ctx.notice(msg);
      }
      cl.set_param('pin', PIN_CODES[String(P.pin)] ?? 1);
      cl.reset();
    }
    if (P.self_collision && num('nx') * num('ny') > SELF_MAX) {
      notice('self-collision is off above 64² particles', 'l’auto-collision est coupée au-delà de 64² particules');
    }
    applyParams();
    for (const c of cloths) c.reset();
    for (const m of meshes) m.destroy();
    const tri = new Uint32Array(cloths[0]!.triangles());
    const n = cloths[0]!.nx() * cloths[0]!.ny();
    meshes = MESH_COLORS.map((color) =>
      ctx.renderer.createMesh(tri, n, { color, backColor: [color[0] * 0.6, color[1] * 0.6, color[2] * 0.6, 1] }),
    );
    grabbed = null;
    debugPairs = null;
    stepMs = [0, 0];
    for (const p of plots) p.clear();
  }

  const series = () =>
    [0, 1].map((c) => ({ label: `${c === 0 ? 'left' : 'right'}: ${solverOf(c)}`, color: COLORS[c]! }));
  const plot = (title: Text, yLabel: string, logY = false) =>
    ctx.addPlot({ title, xLabel: 't [s]', yLabel, mode: 'time', window: 600, series: series(), logY });
  const plots = [
    plot({ en: 'Energy E (kinetic + gravity + elastic)', fr: 'Énergie E (cinétique + gravité + élastique)' }, 'E [J]'),
    plot({ en: 'Max structural stretch', fr: 'Étirement structurel max' }, '%'),
    plot(
      { en: 'Constraint error (RMS of |x_i − x_j| − l0)', fr: 'Erreur de contrainte (RMS de |x_i − x_j| − l0)' },
      'm',
      true,
    ),
    plot({ en: 'Step time', fr: 'Temps de pas' }, 'ms'),
  ];
  const table = document.createElement('table');
  ctx.info.appendChild(table);

  rebuild();
  ctx.renderer.camera.fit([0, 0.7, 0], 1.6);

  function record() {
    const m = cloths.map((c) => c.metrics());
    const t = m[0]!.t;
    plots[0]!.push(
      t,
      m.map((x) => x.energy),
    );
    plots[1]!.push(
      t,
      m.map((x) => 100 * x.maxStretch),
    );
    plots[2]!.push(
      t,
      m.map((x) => Math.max(1e-12, x.constraintError)),
    );
    plots[3]!.push(t, stepMs);
  }

  function check(): boolean {
    for (let c = 0; c < 2; c++) {
      const why = cloths[c]!.exploded();
      if (why) {
        const side = c === 0 ? ['left', 'gauche'] : ['right', 'droite'];
        ctx.explode({ en: `The ${side[0]} cloth: ${why}`, fr: `Le tissu de ${side[1]} : ${why}` });
        return false;
      }
    }
    return true;
  }

  function readouts() {
    const rows = [0, 1].map((c) => {
      const m = cloths[c]!.metrics();
      return `<tr><td><span class="swatch" style="background:${COLORS[c]}"></span>${solverOf(c)}</td><td>${m.energy.toFixed(4)}</td>
        <td>${(100 * m.maxStretch).toFixed(2)} %</td><td>${m.constraintError.toExponential(2)}</td><td>${stepMs[c]!.toFixed(3)}</td></tr>`;
    });
    table.innerHTML = `<tr><th>${fr() ? 'solveur' : 'solver'}</th><th>E [J]</th><th>${fr() ? 'étirement max' : 'max stretch'}</th><th>${fr() ? 'erreur' : 'error'} [m]</th><th>ms/${fr() ? 'pas' : 'step'}</th></tr>${rows.join('')}`;
  }

  const isPositionBased = (c: number) => codeOf(c) >= 5;

  // Grab and drag: the nearest vertex to the picking ray (of either cloth) is held by both
  // cloths at the same local target, on the plane through it facing the camera.
  const canvas = ctx.canvas;
  const cam = ctx.renderer.camera;
  const world = (c: number) => {
    const x = cloths[c]!.positions();
    const s = offsets[c]! * Number(cloths[c]!.param('size'));
    for (let i = 0; i < x.length; i += 3) x[i] += s;
    return x;
  };
  function pick(clientX: number, clientY: number): { i: number; c: number; point: Vec3 } | null {
    const ray = ctx.renderer.pickRay(clientX, clientY);
    let best: { i: number; c: number; point: Vec3; d: number } | null = null;
    for (let c = 0; c < 2; c++) {
      const x = world(c);
      const i = closestPointIndex(ray.origin, ray.dir, x, 0.05);
      if (i < 0) continue;
      const p: Vec3 = [x[3 * i]!, x[3 * i + 1]!, x[3 * i + 2]!];
      const d = Math.hypot(p[0] - ray.origin[0], p[1] - ray.origin[1], p[2] - ray.origin[2]);
      if (!best || d < best.d) best = { i, c, point: p, d };
    }
    return best;
  }
  function grabAt(i: number, local: Vec3) {
    for (const cl of cloths) cl.grab(i, local[0], local[1], local[2]);
  }
  const stopDrag = pointerDrag(canvas, cam, {
    start(e) {
      if (e.shiftKey) return false;
      const hit = pick(e.clientX, e.clientY);
      if (!hit) return false;
      const d = ctx.renderer.pickRay(e.clientX, e.clientY).dir;
      const off = offsets[hit.c]! * Number(cloths[hit.c]!.param('size'));
      grabbed = {
        i: hit.i,
        c: hit.c,
        point: [hit.point[0] - off, hit.point[1], hit.point[2]],
        normal: [-d[0], -d[1], -d[2]],
      };
      grabAt(hit.i, grabbed.point);
      return true;
    },
    move(e) {
      if (!grabbed) return;
      const ray = ctx.renderer.pickRay(e.clientX, e.clientY);
      // the ray in the grabbed cloth's local frame, cut by the plane through the vertex facing the camera
      const off = offsets[grabbed.c]! * Number(cloths[grabbed.c]!.param('size'));
      const o: Vec3 = [ray.origin[0] - off, ray.origin[1], ray.origin[2]];
      const t = rayPlane(o, ray.dir, grabbed.point, grabbed.normal);
      if (t === null || !Number.isFinite(t)) return;
      grabAt(grabbed.i, [o[0] + t * ray.dir[0], o[1] + t * ray.dir[1], o[2] + t * ray.dir[2]]);
    },
    end() {
      if (!grabbed) return;
      grabbed = null;
      for (const cl of cloths) cl.release();
    },
  });

  let frames = 0;
  const inst: DemoInstance = {
    dt: () => num('dt'),
    step(n) {
      if (P.debug) {
        // one solver iteration per step for the position-based cloths; mass-spring waits
        for (let c = 0; c < 2; c++) {
          if (!isPositionBased(c)) continue;
          const t0 = performance.now();
          for (let k = 0; k < n && !cloths[c]!.exploded(); k++) cloths[c]!.debug_iterate();
          stepMs[c] = (performance.now() - t0) / n;
        }
        record();
        check();
        return;
      }
      for (let c = 0; c < 2; c++) {
        const t0 = performance.now();
        cloths[c]!.step(n);
        stepMs[c] = (performance.now() - t0) / n;
      }
      record();
      check();
    },
    reset() {
      for (const c of cloths) c.reset();
      for (const p of plots) p.clear();
      grabbed = null;
      cam.enabled = true;
      record();
      readouts();
    },
    paramChanged(key: string, _value: ParamValue) {
      if (key === 'nx' || key === 'ny' || key === 'pin') rebuild();
      else if (key !== 'debug') applyParams();
      if (key === 'debug' && P.debug && !isPositionBased(0) && !isPositionBased(1)) {
        notice(
          'debug mode steps PBD/XPBD iterations: pick a position-based solver',
          'le mode débogage avance des itérations PBD/XPBD : choisissez un solveur basé positions',
        );
      }
      readouts();
    },
    frame() {
      if (++frames % 15 === 0) readouts();
    },
    render() {
      const r = ctx.renderer;
      r.ground({ size: 8, gridStep: 0.25 });
      const size = Number(cloths[0]!.param('size'));
      for (let c = 0; c < 2; c++) {
        const x = world(c);
        meshes[c]!.update(x);
        r.mesh(meshes[c]!);
        const off = offsets[c]! * size;
        const p = coreParams(c);
        if (p.sphere)
          r.spheres(
            new Float32Array([p.sphere_x! + off, p.sphere_y!, p.sphere_z!]),
            SPHERE_R * 0.98,
            [0.8, 0.8, 0.85, 1],
          );
        if (p.capsule) {
          r.capsules(
            new Float32Array([p.capsule_ax! + off, p.capsule_ay!, p.capsule_az!]),
            new Float32Array([p.capsule_bx! + off, p.capsule_by!, p.capsule_bz!]),
            CAPSULE_R * 0.98,
            [0.7, 0.75, 0.8, 1],
          );
        }
        const g = cloths[c]!.grabbed();
        if (g >= 0) r.spheres(new Float32Array([x[3 * g]!, x[3 * g + 1]!, x[3 * g + 2]!]), 0.015, [1, 1, 0.2, 1]);
        if (P.debug && isPositionBased(c) && cloths[c]!.in_debug()) {
          // each link coloured by its last projection |Δp1| + |Δp2|
          debugPairs ??= new Uint32Array(cloths[c]!.link_pairs());
          const dp = cloths[c]!.debug_projections();
          const pr = cloths[c]!.predicted();
          let max = 1e-12;
          for (const d of dp) max = Math.max(max, d);
          const pos = new Float32Array(6 * dp.length);
          const col = new Float32Array(8 * dp.length);
          for (let k = 0; k < dp.length; k++) {
            const i = debugPairs[2 * k]!;
            const j = debugPairs[2 * k + 1]!;
            pos.set(
              [pr[3 * i]! + off, pr[3 * i + 1]!, pr[3 * i + 2]!, pr[3 * j]! + off, pr[3 * j + 1]!, pr[3 * j + 2]!],
              6 * k,
            );
            const s = Math.sqrt(dp[k]! / max);
            col.set([s, 0.2, 1 - s, 1, s, 0.2, 1 - s, 1], 8 * k);
          }
          if (dp.length) r.lines(pos, col);
        }
      }
    },
    time: () => cloths[0]!.metrics().t,
    getState(): DemoState {
      const [a, b] = cloths.map((c) => c.metrics());
      return {
        positionsA: cloths[0]!.positions(),
        velocitiesA: cloths[0]!.velocities(),
        positionsB: cloths[1]!.positions(),
        velocitiesB: cloths[1]!.velocities(),
        metricsA: metricsArray(a!),
        metricsB: metricsArray(b!),
        nx: cloths[0]!.nx(),
        ny: cloths[0]!.ny(),
        t: a!.t,
      };
    },
    setState(s) {
      for (const [c, tag] of [
        [0, 'A'],
        [1, 'B'],
      ] as const) {
        const x = s[`positions${tag}`];
        const v = s[`velocities${tag}`];
        if (x === undefined || typeof x === 'number') continue;
        const vv = v === undefined || typeof v === 'number' ? new Float32Array(x.length) : Float32Array.from(v);
        cloths[c].set_state(Float32Array.from(x), vv);
      }
    },
    actions: {
      /** Grabs vertex i of both cloths and drags it toward the local point (x, y, z) (m). */
      grab: (i: unknown, x: unknown, y: unknown, z: unknown) => {
        grabAt(Number(i), [Number(x), Number(y), Number(z)]);
        return cloths.map((c) => c.grabbed());
      },
      /** Releases the grabbed vertex. */
      release: () => {
        for (const c of cloths) c.release();
        cam.enabled = true;
      },
      /** Grabs the vertex under the client point (px), as the mouse does; returns its index or -1. */
      grabAtPixel: (px: unknown, py: unknown) => {
        const hit = pick(Number(px), Number(py));
        if (!hit) return -1;
        const off = offsets[hit.c]! * Number(cloths[hit.c]!.param('size'));
        grabAt(hit.i, [hit.point[0] - off, hit.point[1], hit.point[2]]);
        return hit.i;
      },
      /** Turns both trace hashes on (restarting them) or off. */
      trace: (on: unknown) => {
        for (const c of cloths) c.set_trace(Boolean(on));
      },
      /** The two trace hashes (16 hex digits). */
      hash: () => cloths.map((c) => c.trace_hash()),
      /** Core parameters of cloth 0 or 1, by core name (for `pantin cloth step --params`). */
      coreParams: (c: unknown) => {
        const cl = cloths[Number(c) === 1 ? 1 : 0]!;
        return Object.fromEntries(core.cloth_param_names().map((n: string) => [n, cl.param(n)]));
      },
      /** One solver iteration of the position-based cloths (debug mode); returns their [substep, iteration]. */
      iterate: () => cloths.map((c, k) => (isPositionBased(k) ? Array.from(c.debug_iterate()) : [])),
      /** Times steps of the left cloth alone (after a 1.5 s warm-up): { ms_per_step, steps, params }. */
      bench: (seconds: unknown) => {
        const cl = cloths[0]!;
        const warm = performance.now() + 1500;
        while (performance.now() < warm) {
          cl.step(1);
          if (cl.exploded()) cl.reset();
        }
        cl.reset();
        let steps = 0;
        const t0 = performance.now();
        while (performance.now() - t0 < Number(seconds) * 1000) {
          cl.step(1);
          steps++;
        }
        const ms = (performance.now() - t0) / steps;
        const params = Object.fromEntries(core.cloth_param_names().map((n: string) => [n, cl.param(n)]));
        cl.reset();
        return { ms_per_step: ms, steps, exploded: cl.exploded(), params };
      },
      /** Why each cloth exploded ('' when it runs). */
      exploded: () => cloths.map((c) => c.exploded()),
      /** Screen-space position (client px) of vertex i of cloth c, for pointer-driven tests. */
      project: (c: unknown, i: unknown) => {
        const x = world(Number(c));
        const k = 3 * Number(i);
        const vp = cam.viewProj(canvas.width / Math.max(1, canvas.height));
        const p = [x[k]!, x[k + 1]!, x[k + 2]!, 1];
        const clip = [0, 1, 2, 3].map(
          (r) => vp[r]! * p[0]! + vp[4 + r]! * p[1]! + vp[8 + r]! * p[2]! + vp[12 + r]! * p[3]!,
        );
        const rect = canvas.getBoundingClientRect();
        return [
          rect.left + ((clip[0]! / clip[3]! + 1) / 2) * rect.width,
          rect.top + ((1 - clip[1]! / clip[3]!) / 2) * rect.height,
        ];
      },
    },
    dispose() {
      stopDrag();
      cam.enabled = true;
      for (const m of meshes) m.destroy();
      for (const c of cloths) c.free();
    },
  };
  record();
  readouts();
  return inst;
}
