// Chapter 2: collisions. The physics runs in the Rust core (CollisionLab, WASM); this file
// draws the lanes, plots energy and height, and reports rebounds against r²·h.
import { pointerDrag } from '../../app/pointer';
import { rayPlane, raySphere } from '../../gpu';
import type { DemoContext, DemoInstance, DemoState } from '../../app/types';
import { loadCore } from '../../app/wasm';

const N = 5;
const LANES = ['penalty', 'projection', 'time of impact', 'wall: discrete', 'wall: swept'];
const LANES_FR = ['pénalité', 'projection', 'temps d’impact', 'mur : discret', 'mur : continu'];
const COLORS = ['#ff6b6b', '#5fb3ff', '#5ad17a', '#f5a142', '#c38bff'];
const RGBA = COLORS.map(
  (c) =>
    [parseInt(c.slice(1, 3), 16) / 255, parseInt(c.slice(3, 5), 16) / 255, parseInt(c.slice(5, 7), 16) / 255, 1] as [
      number,
      number,
      number,
      number,
    ],
);
const RADIUS = 0.08;
const WALL_X = 1.0;

export async function create(ctx: DemoContext): Promise<DemoInstance> {
  const core = await loadCore();
  const P = ctx.params;
  const num = (k: string) => Number(P[k]);
  // in the order of the core's CollisionParams::NAMES
  const args = () =>
    Float64Array.of(
      num('g'),
      num('dt'),
      num('r'),
      num('k_pen'),
      num('c_pen'),
      num('friction'),
      num('h0'),
      num('mass'),
      RADIUS,
      WALL_X,
      num('wall_w'),
      num('wall_u'),
    );
  let lab = new core.CollisionLabJs(args());
  const cam = ctx.renderer.camera;
  // from above the ground lanes, so the wall lanes (z = 2, 3) do not hide them
  cam.yaw = -0.35;
  cam.pitch = 0.5;
  cam.fit([0, 0.9, 1.2], 3.8);

  const laneNames = ctx.lang() === 'fr' ? LANES_FR : LANES; // the page is rebuilt when the language changes
  const hPlot = ctx.addPlot({
    title: {
      en: 'Height y(t) of the ground lanes; dashed: r²·h',
      fr: 'Hauteur y(t) des voies au sol ; pointillé : r²·h',
    },
    xLabel: 't [s]',
    yLabel: 'y [m]',
    mode: 'time',
    window: 2400,
    series: [
      ...laneNames.slice(0, 3).map((l, i) => ({ label: l, color: COLORS[i]! })),
      { label: 'r²·h', color: '#ffffff', dash: [5, 4] },
    ],
  });
  const ePlot = ctx.addPlot({
    title: {
      en: 'Energy E(t) (kinetic + potential + penalty spring)',
      fr: 'Énergie E(t) (cinétique + potentielle + ressort de pénalité)',
    },
    xLabel: 't [s]',
    yLabel: 'E [J]',
    mode: 'time',
    window: 2400,
    series: laneNames.slice(0, 3).map((l, i) => ({ label: l, color: COLORS[i]! })),
  });
  const table = document.createElement('table');
  ctx.info.appendChild(table);

  let trails: number[][] = [];
  const clearTrails = () => {
    trails = Array.from({ length: N }, () => []);
    hPlot.clear();
    ePlot.clear();
  };
  clearTrails();

  function record() {
    const { t, positions: p, energies: e } = lab.readout();
    hPlot.push(t, [p[1]!, p[4]!, p[7]!, num('r') ** 2 * num('h0')]);
    ePlot.push(t, [e[0]!, e[1]!, e[2]!]);
    for (let i = 0; i < N; i++) {
      const tr = trails[i]!;
      tr.push(p[3 * i]!, p[3 * i + 1]!, p[3 * i + 2]!);
      if (tr.length > 3 * 400) tr.splice(0, 3);
    }
  }

  function check() {
    for (let i = 0; i < N; i++) {
      const b = lab.broken(i);
      if (b.length)
        return explode(
          `lane ${LANES[i]} blew up at t = ${b[0]!.toFixed(3)} s (non-finite state, |v| > 1e4 m/s or energy above 100× its start)`,
        );
    }
    const s = lab.state();
    for (let i = 0; i < s.length; i++) {
      if (!Number.isFinite(s[i]!)) return explode('non-finite state');
    }
    const { positions: p, velocities: v } = lab.readout();
    for (let i = 0; i < N; i++) {
      const speed = Math.hypot(v[3 * i]!, v[3 * i + 1]!, v[3 * i + 2]!);
      if (speed > 1e4 || Math.abs(p[3 * i + 1]!) > 1e4)
        return explode(`runaway state in lane ${LANES[i]} (|v| = ${speed.toExponential(2)} m/s)`);
    }
  }
  function explode(why: string) {
    const lim = 2 * Math.sqrt(num('mass') / num('k_pen'));
    ctx.explode({
      en: `${why}. The penalty spring k = ${num('k_pen')} N/m with m = ${num('mass')} kg is stable only for dt < 2·√(m/k) = ${lim.toPrecision(3)} s; dt is ${num('dt').toPrecision(3)} s. Lower dt or k, then reset.`,
      fr: `${why}. Le ressort de pénalité k = ${num('k_pen')} N/m avec m = ${num('mass')} kg n’est stable que pour dt < 2·√(m/k) = ${lim.toPrecision(3)} s ; dt vaut ${num('dt').toPrecision(3)} s. Réduisez dt ou k, puis réinitialisez.`,
    });
  }

  // Apex heights of completed arcs per ground lane (the core reports the last one; the
  // first value is the drop height): the measured ratio h_{n+1}/h_n should be r².
  let apexes: number[][] = [[], [], []];
  function trackApexes() {
    for (let i = 0; i < 3; i++) {
      const h = lab.last_rebound(i);
      const a = apexes[i]!;
      // arcs under 1 mm are a particle coming to rest, not a bounce worth measuring
      if (Number.isFinite(h) && h > 1e-3 && (a.length === 0 || a[a.length - 1] !== h)) a.push(h);
    }
  }
  let frames = 0;
  function readouts() {
    const fr = ctx.lang() === 'fr';
    const r2 = num('r') ** 2;
    const rows = [0, 1, 2].map((i) => {
      const a = apexes[i]!;
      const last = a.length >= 2 ? a[a.length - 1]! : NaN;
      const prev = a.length >= 2 ? a[a.length - 2]! : NaN;
      const ratio = last / prev;
      const err = (ratio - r2) / r2;
      const ok = Number.isFinite(err);
      return `<tr><td><span class="swatch" style="background:${COLORS[i]}"></span>${(fr ? LANES_FR : LANES)[i]}</td>
        <td>${ok ? prev.toFixed(4) : '—'}</td><td>${ok ? last.toFixed(4) : '—'}</td><td>${ok ? ratio.toFixed(4) : '—'}</td>
        <td class="${ok && Math.abs(err) < 0.01 ? 'ok' : 'warn'}">${ok ? (100 * err).toFixed(2) + ' %' : '—'}</td></tr>`;
    });
    const { tunnelDiscrete: td, tunnelSwept: ts } = lab.readout();
    const udt = num('wall_u') * num('dt');
    table.innerHTML = `<tr><th>${fr ? 'voie' : 'lane'}</th><th>h<sub>n</sub> [m]</th><th>h<sub>n+1</sub> [m]</th><th>h<sub>n+1</sub>/h<sub>n</sub></th><th>${fr ? 'écart à' : 'error vs'} r² = ${r2.toFixed(4)}</th></tr>${rows.join('')}
      <tr><td colspan="5">${fr ? 'mur' : 'wall'}: u·dt = ${udt.toPrecision(3)} m ${udt > num('wall_w') ? '>' : '≤'} w = ${num('wall_w')} m —
      <span class="${td > 0 ? 'bad' : 'ok'}">${fr ? 'discret' : 'discrete'}: ${td} ${fr ? 'traversées' : 'tunnelled'}</span>,
      <span class="${ts > 0 ? 'bad' : 'ok'}">${fr ? 'continu' : 'swept'}: ${ts}</span></td></tr>`;
  }

  // Grab and drag a ground-lane particle with the mouse (picking ray), then let it fall from
  // where it is released: the next rebounds follow h_{n+1} = r² h_n from the new height.
  let held: { lane: number; p: [number, number, number] } | null = null;
  function applyHold() {
    if (held) lab.hold(held.lane, held.p[0], held.p[1], held.p[2]);
  }
  function grab(lane: number, p: [number, number, number]) {
    held = { lane, p };
    applyHold();
  }
  function release() {
    if (!held) return;
    applyHold();
    apexes[held.lane] = []; // hold() restarted this lane's arc only
    held = null;
  }
  const canvas = ctx.canvas;
  const stopDrag = pointerDrag(canvas, ctx.renderer.camera, {
    start(e) {
      if (e.shiftKey) return false;
      const { origin, dir } = ctx.renderer.pickRay(e.clientX, e.clientY);
      const s = lab.readout().positions;
      let best = -1;
      let bestT = Infinity;
      for (let i = 0; i < 3; i++) {
        const t = raySphere(origin, dir, [s[3 * i]!, s[3 * i + 1]! + RADIUS, s[3 * i + 2]!], 2.5 * RADIUS);
        if (t !== null && t < bestT) {
          bestT = t;
          best = i;
        }
      }
      if (best < 0) return false;
      grab(best, [s[3 * best]!, s[3 * best + 1]!, s[3 * best + 2]!]);
      return true;
    },
    move(e) {
      if (!held) return;
      const { origin, dir } = ctx.renderer.pickRay(e.clientX, e.clientY);
      // drag in the vertical plane of the lane (z = const), facing the camera
      const t = rayPlane(origin, dir, [0, 0, held.p[2]], [0, 0, 1]);
      if (t === null) return;
      const y = Math.min(8, Math.max(0, origin[1] + t * dir[1] - RADIUS));
      const x = Math.min(5, Math.max(-5, origin[0] + t * dir[0]));
      held.p = [x, y, held.p[2]];
      applyHold();
    },
    end: () => release(),
  });

  record();
  readouts();

  const inst: DemoInstance = {
    dt: () => num('dt'),
    step(n) {
      const chunk = Math.max(1, Math.ceil(n / 200));
      for (let done = 0; done < n;) {
        const k = Math.min(chunk, n - done);
        lab.step(k);
        done += k;
        applyHold();
        trackApexes(); // chunks of ≤ n/200 steps: far shorter than an arc
        if (n <= 4000) record();
      }
      if (n > 4000) record();
      check();
    },
    reset() {
      lab.free();
      lab = new core.CollisionLabJs(args());
      clearTrails();
      apexes = [[], [], []];
      record();
      readouts();
    },
    paramChanged(key) {
      const spec = key === 'h0' || key === 'wall_u';
      if (spec) inst.reset();
      else if (key !== 'trails') lab.set_params(args());
      readouts();
    },
    frame() {
      if (++frames % 10 === 0) readouts();
    },
    render() {
      const r = ctx.renderer;
      r.ground({ size: 12, gridStep: 0.5 });
      const s = lab.readout().positions;
      const centers = new Float32Array(3 * N);
      for (let i = 0; i < 3 * N; i++) centers[i] = s[i]!;
      // draw spheres resting on the ground at their centre height + radius for the ground lanes
      for (let i = 0; i < 3; i++) centers[3 * i + 1] = s[3 * i + 1]! + RADIUS;
      r.spheres(centers, RADIUS, new Float32Array(RGBA.flat()));
      // the r²h target marks
      const want = num('r') ** 2 * num('h0');
      const marks: number[] = [];
      for (let i = 0; i < 3; i++) marks.push(s[3 * i]! - 0.25, want + RADIUS, 0, s[3 * i]! + 0.25, want + RADIUS, 0);
      r.lines(new Float32Array(marks), [1, 1, 1, 0.8]);
      // the thin wall and the far wall
      r.box([WALL_X + num('wall_w') / 2, 1, 2.5], [num('wall_w') / 2, 0.6, 0.9], [0.75, 0.75, 0.8, 1]);
      // the launchers that send the wall particles back (x = −4 and x = wall + w + 3)
      r.box([-4.05, 1, 2.5], [0.05, 0.6, 0.9], [0.45, 0.47, 0.52, 1]);
      r.box([WALL_X + num('wall_w') + 3.05, 1, 2.5], [0.05, 0.6, 0.9], [0.45, 0.47, 0.52, 1]);
      if (P.trails)
        for (let i = 0; i < N; i++)
          if (trails[i]!.length >= 6)
            r.polyline(new Float32Array(trails[i]!), [...RGBA[i]!.slice(0, 3), 0.6] as [
              number,
              number,
              number,
              number,
            ]);
    },
    time: () => lab.state()[6 * N + N]!,
    getState(): DemoState {
      const s = lab.state();
      return {
        position: s.slice(0, 3 * N),
        velocity: s.slice(3 * N, 6 * N),
        energy: s.slice(6 * N, 7 * N),
        t: s[7 * N]!,
        tunnelDiscrete: s[7 * N + 1]!,
        tunnelSwept: s[7 * N + 2]!,
        raw: s,
      };
    },
    setState(st) {
      const raw = st.raw;
      if (raw === undefined || typeof raw === 'number')
        throw new Error('setState expects { raw: Float64Array } as returned by state().raw');
      lab.set_state(Float64Array.from(raw));
      clearTrails();
      record();
    },
    actions: {
      /** Highest point of the last completed arc of each ground lane (m; NaN before two contacts). */
      rebounds: () => [0, 1, 2].map((i) => lab.last_rebound(i)),
      /** Apex heights of the completed arcs, per ground lane: h_{n+1}/h_n = r². */
      apexes: () => apexes.map((a) => a.slice()),
      /** Hold ground lane `lane` at (x, y) (m) as the mouse would; release() lets it fall. */
      grab: (lane: unknown, x: unknown, y: unknown) => {
        const l = Number(lane);
        if (!(l >= 0 && l < 3)) throw new Error('grab: lane must be 0, 1 or 2 (the ground lanes)');
        const s = lab.state();
        grab(l, [Number(x), Number(y), s[3 * l + 2]!]);
        return Array.from(lab.state().slice(3 * l, 3 * l + 3));
      },
      release: () => release(),
      /** Canvas pixel (CSS px from the top-left) of a particle's centre. */
      screenOf: (lane: unknown) => {
        const l = Number(lane);
        const s = lab.state();
        const c = ctx.canvas;
        const m = ctx.renderer.camera.viewProj(c.clientWidth / c.clientHeight);
        const p = [s[3 * l]!, s[3 * l + 1]! + (l < 3 ? RADIUS : 0), s[3 * l + 2]!, 1];
        const clip = [0, 1, 2, 3].map(
          (r) => m[r]! * p[0]! + m[4 + r]! * p[1]! + m[8 + r]! * p[2]! + m[12 + r]! * p[3]!,
        );
        return [((clip[0]! / clip[3]! + 1) / 2) * c.clientWidth, ((1 - clip[1]! / clip[3]!) / 2) * c.clientHeight];
      },
    },
    dispose() {
      stopDrag();
      lab.free();
    },
  };
  return inst;
}
