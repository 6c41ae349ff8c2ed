// Chapter 1: particle integrators. The physics runs in the Rust core (IntegratorLab, WASM);
// this file assembles the page that draws it (render.ts), plots it (plots.ts, readouts.ts) and
// runs the GPU stability sweep (stability.ts); state.ts reads the lab's flat state.
import type { DemoContext, DemoInstance, DemoState, ParamValue } from '../../app/types';
import { loadCore } from '../../app/wasm';
import { integratorActions } from './actions';
import { createPlots } from './plots';
import { createReadouts } from './readouts';
import { render } from './render';
import { createStability } from './stability';
import { labState } from './state';
import { buildLab, KEYS, omega, placeCamera, truthOf, type Scene } from './system';

/** Reports a divergence when every shown integrator broke. */
function checkAllBroken(s: Scene) {
  const P = s.ctx.params;
  const shown = KEYS.map((k, i) => [P[k], i] as const).filter(([on]) => on);
  if (shown.length && shown.every(([, i]) => s.lab.broken(i).length > 0)) {
    const wdt = (omega(P) * Number(P.dt)).toFixed(3);
    s.ctx.explode({
      en: `Every selected integrator diverged (non-finite state or energy above 100·E0). ω·Δt = ${wdt}: lower dt below the stability limits in the table (2/ω for symplectic Euler and Verlet, 2√2/ω for RK4), then reset.`,
      fr: `Tous les intégrateurs choisis ont divergé (état non fini ou énergie au-delà de 100·E0). ω·Δt = ${wdt} : réduisez dt sous les limites du tableau (2/ω pour Euler symplectique et Verlet, 2√2/ω pour RK4), puis réinitialisez.`,
    });
  }
}

export async function create(ctx: DemoContext): Promise<DemoInstance> {
  const core = await loadCore();
  const P = ctx.params;
  const dt = () => Number(P.dt);
  const s: Scene = { ctx, core, lab: buildLab(core, P) };
  placeCamera(ctx);
  const truth = truthOf(s);
  const plots = createPlots(s, truth);
  const readouts = createReadouts(s, (m) => stability.measuredLimit(m));
  plots.resetTrails();
  const stability = createStability(s, plots.sweepPlot);
  void stability.run();
  plots.record();
  readouts();

  let frames = 0;
  const inst: DemoInstance = {
    dt,
    step(n) {
      // Record at most ~200 plot points per call, whatever n is.
      const chunk = Math.max(1, Math.ceil(n / 200));
      for (let done = 0; done < n;) {
        const k = Math.min(chunk, n - done);
        s.lab.step(k);
        done += k;
        if (n <= 2000) plots.record();
      }
      if (n > 2000) plots.record();
      checkAllBroken(s);
    },
    reset() {
      s.lab.free();
      s.lab = buildLab(core, P);
      plots.resetTrails();
      plots.record();
      readouts();
    },
    paramChanged(key: string, _v: ParamValue) {
      if (key === 'dt') {
        s.lab.set_dt(dt());
        plots.sweepPlot.setMarker(omega(P) * dt());
      } else if (KEYS.includes(key as (typeof KEYS)[number])) {
        /* display only */
      } else {
        inst.reset();
        if (key === 'system') placeCamera(ctx);
        void stability.run();
      }
      readouts();
    },
    frame() {
      if (++frames % 10 === 0) readouts();
      plots.flushPhase();
    },
    render: () => render(s, truth),
    time: () => labState(s.lab).t(),
    getState(): DemoState {
      const st = labState(s.lab);
      return { x: st.xs(), v: st.vs(), energy: st.energies(), t: st.t(), e0: st.e0(), raw: st.raw };
    },
    setState(st) {
      const raw = st.raw;
      if (raw === undefined || typeof raw === 'number')
        throw new Error('setState expects { raw: Float64Array } as returned by state().raw');
      s.lab.set_state(Float64Array.from(raw));
      plots.resetTrails();
      plots.record();
    },
    actions: integratorActions(s, stability, truth),
    gpuRestored(gpu) {
      // the lab is WASM (intact); the sweep runs again on the new device
      stability.restart(gpu.device);
      void stability.run();
    },
    dispose() {
      stability.cancel();
      s.lab.free();
    },
  };
  return inst;
}
