// Chapter 1: particle integrators. The physics runs in the Rust core (IntegratorLab, WASM);
// this file only draws it, plots it and runs the GPU stability sweep.
import type { DemoContext, DemoInstance, DemoState, ParamValue } from '../../app/types';
import { loadCore } from '../../app/wasm';
import { SweepKernel, sweepGrid } from './sweep';

const KEYS = ['euler', 'symplectic', 'verlet', 'rk2', 'rk4'] as const;
const NAMES = ['explicit Euler', 'symplectic Euler', 'Verlet', 'RK2', 'RK4'];
const SHORT = ['expl. Euler', 'sympl. Euler', 'Verlet', 'RK2', 'RK4'];
const NAMES_FR = ['Euler explicite', 'Euler symplectique', 'Verlet', 'RK2', 'RK4'];
const COLORS = ['#ff6b6b', '#5fb3ff', '#5ad17a', '#f5c542', '#c38bff'];
const RGBA: [number, number, number, number][] = COLORS.map((c) => [
  parseInt(c.slice(1, 3), 16) / 255,
  parseInt(c.slice(3, 5), 16) / 255,
  parseInt(c.slice(5, 7), 16) / 255,
  1,
]);
const M = 5;

export async function create(ctx: DemoContext): Promise<DemoInstance> {
  const core = await loadCore();
  const P = ctx.params;
  const num = (k: string) => Number(P[k]);
  const systemId = () => (P.system === 'pendulum' ? 1 : 0);
  const omega = () => (systemId() === 1 ? Math.sqrt(num('g') / num('l')) : Math.sqrt(num('k') / num('m')));

  let lab = build();
  const cam = ctx.renderer.camera;
  function placeCamera() {
    if (systemId() === 1) {
      // pendulums side by side along x, swinging in the x–y plane: look along −z
      cam.yaw = 0;
      cam.pitch = 0.12;
      cam.fit([0, 1.4, 0], 6.5);
    } else {
      cam.yaw = 0.25;
      cam.pitch = 0.3;
      cam.fit([0, 0.9, 0], 2.6);
    }
  }
  placeCamera();
  function build() {
    return new core.IntegratorLabJs(
      systemId(),
      num('k'),
      num('m'),
      num('c'),
      num('g'),
      num('l'),
      num('x0'),
      num('v0'),
      num('dt'),
    );
  }

  // plot legends in the page's language (the page is rebuilt when it changes)
  const names = ctx.lang() === 'fr' ? NAMES_FR : NAMES;
  const analyticLabel = ctx.lang() === 'fr' ? 'analytique' : 'analytic';
  const xPlot = ctx.addPlot({
    title: {
      en: 'Position x(t) (θ for the pendulum); dashed: analytic',
      fr: 'Position x(t) (θ pour le pendule) ; pointillé : analytique',
    },
    xLabel: 't [s]',
    yLabel: 'x',
    mode: 'time',
    window: 1500,
    series: [
      ...names.map((n, i) => ({ label: n, color: COLORS[i]! })),
      { label: analyticLabel, color: '#ffffff', dash: [5, 4] },
    ],
  });
  const ePlot = ctx.addPlot({
    title: { en: 'Energy E(t)/E0', fr: 'Énergie E(t)/E0' },
    xLabel: 't [s]',
    yLabel: 'E/E0',
    mode: 'time',
    window: 1500,
    series: names.map((n, i) => ({ label: n, color: COLORS[i]! })),
  });
  const phase = ctx.addPlot({
    title: { en: 'Phase portrait (x, v)', fr: 'Portrait de phase (x, v)' },
    xLabel: 'x',
    yLabel: 'v',
    mode: 'xy',
    series: [
      ...names.map((n, i) => ({ label: n, color: COLORS[i]! })),
      { label: analyticLabel, color: '#ffffff', dash: [5, 4] },
    ],
  });
  const sweepPlot = ctx.addPlot({
    title: {
      en: 'Stability sweep (WGSL compute): log10 E/E0 after 20 periods vs ω·dt',
      fr: 'Balayage de stabilité (calcul WGSL) : log10 E/E0 après 20 périodes selon ω·dt',
    },
    xLabel: 'ω·dt',
    yLabel: 'log10 E/E0',
    mode: 'static',
    logX: true,
    marker: true,
    series: names.map((n, i) => ({ label: n, color: COLORS[i]! })),
  });
  const table = document.createElement('table');
  ctx.info.appendChild(table);

  let trail: [number[], number[]][] = [];
  let trailChanged = true; // the phase plot is re-sent only when its trails grew
  const resetTrails = () => {
    trailChanged = true;
    trail = Array.from({ length: M + 1 }, () => [[], []] as [number[], number[]]);
    xPlot.clear();
    ePlot.clear();
  };
  resetTrails();

  // --- GPU stability sweep -------------------------------------------------------------
  const kernel = new SweepKernel(ctx.gpu.device);
  let sweepRun = 0;
  let lastSweep: { s: number[]; logE: number[][] } | null = null;
  async function sweep() {
    const run = ++sweepRun;
    const w = omega();
    const { s, dt, nsteps } = sweepGrid(w);
    const sys = systemId();
    const x0 = num('x0');
    const v0 = num('v0');
    const energy = (x: number, v: number) =>
      sys === 1
        ? 0.5 * num('m') * num('l') ** 2 * v * v + num('m') * num('g') * num('l') * (1 - Math.cos(x))
        : 0.5 * num('m') * v * v + 0.5 * num('k') * x * x;
    const e0 = energy(x0, v0);
    const logE: number[][] = [];
    for (let m = 0; m < M; m++) {
      const r = await kernel.run({
        method: m,
        system: sys,
        kOverM: num('k') / num('m'),
        cOverM: num('c') / num('m'),
        gOverL: num('g') / num('l'),
        x0,
        v0,
        dt,
        nsteps,
      });
      if (run !== sweepRun) return null; // superseded by a newer sweep
      const row: number[] = [];
      for (let i = 0; i < s.length; i++) {
        const e = energy(r.x[i]!, r.v[i]!);
        row.push(e0 > 0 ? Math.max(-12, Math.min(12, Math.log10(Math.max(1e-300, e / e0)))) : NaN);
      }
      logE.push(row);
    }
    lastSweep = { s: Array.from(s), logE };
    sweepPlot.set([lastSweep.s, ...logE]);
    sweepPlot.setMarker(w * num('dt'));
    return lastSweep;
  }
  void sweep();

  // --- readouts -----------------------------------------------------------------------
  let frames = 0;
  function readouts() {
    const st = lab.state();
    const w = omega();
    const wdt = w * num('dt');
    const L = ctx.lang();
    const rows = KEYS.map((k, i) => {
      if (!P[k]) return '';
      const lim = lab.stability_limit(i);
      const limTxt = lim === 0 ? (L === 'fr' ? 'aucune' : 'none') : `${(lim * w).toFixed(3)}`;
      const br = lab.broken(i);
      const status =
        br.length > 0
          ? `<span class="bad">${L === 'fr' ? 'divergé à' : 'broke at'} t=${br[0]!.toFixed(2)} s</span>`
          : `<span class="ok">${L === 'fr' ? 'borné' : 'bounded'}</span>`;
      const drift = (st[2 * M + i]! - st[3 * M + 1]!) / st[3 * M + 1]!;
      const meas = measuredLimit(i);
      return `<tr><td><span class="swatch" style="background:${COLORS[i]}"></span>${SHORT[i]}</td>
        <td>${fmtPct(drift)}</td><td>${fmtPct(lab.max_energy_drift(i))}</td><td>${limTxt}</td>
        <td>${meas === null ? '…' : meas === 0 ? '< 0.01' : meas === Infinity ? '> 3.5' : meas.toFixed(3)}</td><td>${status}</td></tr>`;
    });
    table.innerHTML = `<tr><th>${L === 'fr' ? 'méthode' : 'method'}</th><th>E/E0−1</th><th>max |ΔE|/E0</th>
      <th>${L === 'fr' ? 'limite ω·Δt' : 'limit ω·Δt'}</th><th title="${L === 'fr' ? 'plus petit ω·Δt du balayage GPU où E > 100·E0 après 20 périodes' : 'smallest ω·Δt of the GPU sweep where E > 100·E0 after 20 periods'}">${L === 'fr' ? 'mesurée' : 'measured'}</th><th>${L === 'fr' ? 'état' : 'state'}</th></tr>${rows.join('')}
      <tr><td colspan="6">ω = ${w.toFixed(4)} rad/s, ω·Δt = ${wdt.toFixed(4)}, Δt = ${num('dt')} s${
        systemId() === 1 && lab.analytic().length === 0
          ? L === 'fr'
            ? ' — pas de solution analytique ici (amorti ou au-delà de la séparatrice) : référence RK4 à Δt/64'
            : ' — no analytic solution here (damped or past the separatrix): reference is RK4 at Δt/64'
          : ''
      }</td></tr>`;
  }
  /** The stability limit found by the GPU sweep: the first ω·Δt where E/E0 > 100 (null before the sweep ran). */
  function measuredLimit(m: number): number | null {
    if (!lastSweep) return null;
    const row = lastSweep.logE[m]!;
    const i = row.findIndex((y) => !(y <= 2));
    if (i < 0) return Infinity;
    return i === 0 ? 0 : lastSweep.s[i]!;
  }
  function fmtPct(x: number) {
    if (!Number.isFinite(x)) return '∞';
    return Math.abs(x) >= 10 || (x !== 0 && Math.abs(x) < 1e-4)
      ? `${(100 * x).toExponential(1)} %`
      : `${(100 * x).toPrecision(3)} %`;
  }

  // The analytic (or reference) state at the lab's time: asked for by record(), render() and
  // the readouts in the same frame, computed once per (lab, t). The RK4 reference restarts from
  // t = 0 on every call, so this matters.
  let truthAt: { lab: typeof lab; t: number; dt: number; xv: number[] } | null = null;
  function truth(): number[] {
    const t = lab.t();
    if (truthAt && truthAt.lab === lab && truthAt.t === t && truthAt.dt === num('dt')) return truthAt.xv;
    const a = lab.analytic();
    const xv = a.length ? Array.from(a) : Array.from(lab.reference(num('dt') / 64));
    truthAt = { lab, t, dt: num('dt'), xv };
    return xv;
  }

  function record() {
    const st = lab.state();
    const t = st[3 * M]!;
    const e0 = st[3 * M + 1]!;
    const tr_ = truth();
    xPlot.push(t, [...KEYS.map((k, i) => (P[k] ? st[i]! : NaN)), tr_[0] ?? NaN]);
    ePlot.push(
      t,
      KEYS.map((k, i) => (P[k] ? st[2 * M + i]! / e0 : NaN)),
    );
    for (let i = 0; i < M; i++) {
      const tl = trail[i]!;
      tl[0].push(P[KEYS[i]!] ? st[i]! : NaN);
      tl[1].push(P[KEYS[i]!] ? st[M + i]! : NaN);
      if (tl[0].length > 1500) {
        tl[0].shift();
        tl[1].shift();
      }
    }
    trailChanged = true;
    const ta = trail[M]!;
    ta[0].push(tr_[0] ?? NaN);
    ta[1].push(tr_[1] ?? NaN);
    if (ta[0].length > 1500) {
      ta[0].shift();
      ta[1].shift();
    }
  }

  function checkAllBroken() {
    const shown = KEYS.map((k, i) => [P[k], i] as const).filter(([on]) => on);
    if (shown.length && shown.every(([, i]) => lab.broken(i).length > 0)) {
      ctx.explode({
        en: `Every selected integrator diverged (non-finite state or energy above 100·E0). ω·Δt = ${(omega() * num('dt')).toFixed(3)}: lower dt below the stability limits in the table (2/ω for symplectic Euler and Verlet, 2√2/ω for RK4), then reset.`,
        fr: `Tous les intégrateurs choisis ont divergé (état non fini ou énergie au-delà de 100·E0). ω·Δt = ${(omega() * num('dt')).toFixed(3)} : réduisez dt sous les limites du tableau (2/ω pour Euler symplectique et Verlet, 2√2/ω pour RK4), puis réinitialisez.`,
      });
    }
  }

  record();
  readouts();

  const inst: DemoInstance = {
    dt: () => num('dt'),
    step(n) {
      // Record at most ~200 plot points per call, whatever n is.
      const chunk = Math.max(1, Math.ceil(n / 200));
      for (let done = 0; done < n;) {
        const k = Math.min(chunk, n - done);
        lab.step(k);
        done += k;
        if (n <= 2000) record();
      }
      if (n > 2000) record();
      checkAllBroken();
    },
    reset() {
      lab.free();
      lab = build();
      resetTrails();
      record();
      readouts();
    },
    paramChanged(key: string, _v: ParamValue) {
      if (key === 'dt') {
        lab.set_dt(num('dt'));
        sweepPlot.setMarker(omega() * num('dt'));
      } else if (KEYS.includes(key as (typeof KEYS)[number])) {
        /* display only */
      } else {
        inst.reset();
        if (key === 'system') placeCamera();
        void sweep();
      }
      readouts();
    },
    frame() {
      if (++frames % 10 === 0) readouts();
      if (trailChanged) {
        phase.set(trail.map(([a, b]) => [a.slice(), b.slice()] as [number[], number[]]));
        trailChanged = false;
      }
    },
    render() {
      const r = ctx.renderer;
      r.ground({ size: 12, gridStep: 0.5 });
      const st = lab.state();
      const tr_ = truth();
      const pend = systemId() === 1;
      for (let i = 0; i < M; i++) {
        if (!P[KEYS[i]!]) continue;
        const z = (i - 2) * 0.7;
        const x = st[i]!;
        if (pend) {
          const L = 1.5;
          const piv: [number, number, number] = [(i - 2) * 3.4, 2.6, 0];
          const b = [piv[0] + L * Math.sin(x), piv[1] - L * Math.cos(x), 0];
          r.lines(new Float32Array([...piv, ...b]), [0.25, 0.25, 0.3, 1]);
          r.spheres(new Float32Array(piv), 0.04, [0.3, 0.3, 0.35, 1]);
          r.spheres(new Float32Array(b), 0.16, RGBA[i]!);
          const ta = tr_[0] ?? NaN;
          if (Number.isFinite(ta))
            r.spheres(
              new Float32Array([piv[0] + L * Math.sin(ta), piv[1] - L * Math.cos(ta), 0.2]),
              0.07,
              [1, 1, 1, 1],
            );
        } else {
          const wallX = -2.5;
          const xs = Math.max(-6, Math.min(6, x)); // clamp the drawing, not the physics
          const mx = xs * 1.0;
          // a zig-zag spring from the wall to the mass
          const pts: number[] = [];
          const N = 14;
          for (let j = 0; j <= N; j++) {
            const u = j / N;
            const px = wallX + u * (mx - wallX - 0.15);
            const py = 0.35 + (j > 0 && j < N ? (j % 2 ? 0.1 : -0.1) : 0);
            pts.push(px, py, z);
          }
          r.polyline(new Float32Array(pts), [0.75, 0.75, 0.8, 1]);
          r.spheres(new Float32Array([mx, 0.35, z]), 0.15, RGBA[i]!);
          const ta = tr_[0] ?? NaN;
          if (Number.isFinite(ta))
            r.spheres(new Float32Array([Math.max(-6, Math.min(6, ta)), 0.62, z]), 0.06, [1, 1, 1, 1]);
        }
      }
      if (!pend) r.box([-2.6, 0.4, 0], [0.05, 0.4, 1.8], [0.45, 0.47, 0.52, 1]);
    },
    time: () => lab.state()[3 * M]!,
    getState(): DemoState {
      const st = lab.state();
      return {
        x: st.slice(0, M),
        v: st.slice(M, 2 * M),
        energy: st.slice(2 * M, 3 * M),
        t: st[3 * M]!,
        e0: st[3 * M + 1]!,
        raw: st,
      };
    },
    setState(s) {
      const raw = s.raw;
      if (raw === undefined || typeof raw === 'number')
        throw new Error('setState expects { raw: Float64Array } as returned by state().raw');
      lab.set_state(Float64Array.from(raw));
      resetTrails();
      record();
    },
    actions: {
      sweep: async () => {
        const r = await sweep();
        return r;
      },
      hash: () => lab.trace_hash(),
      /** Step the core only (no plots, no readouts): what the benchmark times. */
      raw_step: (n: unknown) => {
        lab.step(Number(n));
        return lab.state()[3 * M];
      },
      broken: () => KEYS.map((_k, i) => Array.from(lab.broken(i))),
      limits: () => KEYS.map((_k, i) => lab.stability_limit(i)),
      truth: () => truth(),
      lastSweep: () => lastSweep,
      /** Run sweep.wgsl on a given grid (for comparisons with the native CPU twin): returns final x, v. */
      sweepWith: async (spec: unknown) => {
        const q = spec as {
          method: number;
          system: number;
          k_over_m: number;
          c_over_m: number;
          g_over_l: number;
          x0: number;
          v0: number;
          dt: number[];
          nsteps: number[];
        };
        const r = await kernel.run({
          method: q.method,
          system: q.system,
          kOverM: q.k_over_m,
          cOverM: q.c_over_m,
          gOverL: q.g_over_l,
          x0: q.x0,
          v0: q.v0,
          dt: Float32Array.from(q.dt),
          nsteps: Uint32Array.from(q.nsteps),
        });
        return { x: Array.from(r.x), v: Array.from(r.v) };
      },
    },
    dispose() {
      sweepRun++;
      lab.free();
    },
  };
  return inst;
}
