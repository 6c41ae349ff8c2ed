// Chapter 10: balance. The DeepMimic ragdoll stands in the Rust core (WASM, core-rs/src/balance/,
// on simbicon's 3D biped and its penalty ground): the indicators of the slide (centre of mass,
// support polygon, centre of pressure, capture point, margins), five balance controllers, the
// slide's state machine that stands on one foot, pushes and the push test. This page forwards
// the parameters (live, or a new character for those that reset), draws (draw.ts), fills the
// panel and plots (panel.ts), pauses and explains a fall, and runs the push test in slices.
import type { DemoContext, DemoInstance, DemoState, ParamValue } from '../../app/types';
import { libraryClip } from '../../app/motions';
import { closestPointIndex } from '../../gpu';
import { loadCore } from '../../app/wasm';
import type { BalanceLabJs, BalanceReadout } from '../../pkg/pantin_core.js';
import { drawScene } from './draw';
import { createPanel, type PushTestResult } from './panel';

/** Plot points per simulated second. */
const PLOT_RATE = 60;
/** Steps of the push test per slice (one slice per timer tick keeps the page responsive). */
const PUSH_TEST_SLICE = 3000;

export async function create(ctx: DemoContext): Promise<DemoInstance> {
  const core = await loadCore();
  const P = ctx.params;
  const table = JSON.parse(core.chapterParams('balance')) as { params: { name: string; resets: boolean }[] };
  const resets = new Set(table.params.filter((p) => p.resets).map((p) => p.name));
  const walk = (await libraryClip('walk')).text;
  let lab: BalanceLabJs | null = null;
  let last: BalanceReadout | null = null;
  /** The push being drawn: the pushed body's point and the force, until it ends. */
  let pushShown: { until: number; at: number[]; force: number[] } | null = null;
  let frames = 0;
  let disposed = false;
  let pushTestRun: Promise<PushTestResult> | null = null;
  let lastPushTest: PushTestResult | null = null;

  const build = () => {
    lab?.free();
    lab = null;
    lab = new core.BalanceLabJs(JSON.stringify(P), 'walk', walk);
    for (const n of lab.notes()) ctx.notice(n);
    last = lab.readout();
    pushShown = null;
  };

  /** Pauses with the reason once it fell or stopped. */
  function check() {
    if (!lab || !last || !lab.ended()) return;
    const r = last;
    if (r.stopped) {
      ctx.explode({
        en: `${r.stopped} (dt = ${(1000 * Number(P.dt)).toFixed(3)} ms, ground stiffness ${Number(P.ground_stiffness).toExponential(1)} N/m). Lower dt or the ground stiffness, then reset.`,
        fr: `${r.stopped} (dt = ${(1000 * Number(P.dt)).toFixed(3)} ms, raideur du sol ${Number(P.ground_stiffness).toExponential(1)} N/m). Réduisez dt ou la raideur du sol, puis réinitialisez.`,
      });
      return;
    }
    const pushes = (JSON.parse(lab.summary_json()) as { pushes?: { time: number; force: number[] }[] }).pushes ?? [];
    const before = pushes.filter((p) => p.time <= r.fallTime).pop();
    const pn = before ? Math.hypot(...before.force).toFixed(0) : '';
    ctx.explode(
      {
        en: `It fell at t = ${r.fallTime.toFixed(2)} s (${r.fallReason}), controller ${r.controller}${before ? `, after the push of ${pn} N at ${before.time.toFixed(2)} s` : ''}; the smallest margins were ${(100 * r.minMarginCom).toFixed(1)} cm (COM) and ${(100 * r.minMarginCapture).toFixed(1)} cm (capture point). Reset to stand again.`,
        fr: `Tombé à t = ${r.fallTime.toFixed(2)} s (${r.fallReason}), contrôleur ${r.controller}${before ? `, après la poussée de ${pn} N à ${before.time.toFixed(2)} s` : ''} ; les plus petites marges étaient ${(100 * r.minMarginCom).toFixed(1)} cm (CdM) et ${(100 * r.minMarginCapture).toFixed(1)} cm (point de capture). Réinitialisez pour se relever.`,
      },
      { en: 'The character fell: paused', fr: 'Le personnage est tombé : pause' },
    );
  }

  /** A push now on `body` (the panel's force, direction and duration). */
  function push(body = String(P.push_body)) {
    if (!lab) return;
    const a = (Number(P.push_direction) * Math.PI) / 180;
    const f = Number(P.push_force);
    const force = [f * Math.cos(a), 0, f * Math.sin(a)];
    lab.push(force[0]!, force[1]!, force[2]!, Number(P.push_duration), body);
    const at = lab.body_point(body);
    pushShown = { until: lab.time() + Number(P.push_duration), at: Array.from(at), force };
  }

  function oneFoot() {
    if (!lab) return false;
    const ok = lab.one_foot();
    if (!ok)
      ctx.notice({
        en: 'Standing on one foot starts from double support: wait until both feet are down.',
        fr: 'Tenir sur un pied part du double appui : attendez que les deux pieds soient posés.',
      });
    return ok;
  }

  /** The push test on fresh characters of the same parameters, in slices. */
  function pushTest(): Promise<PushTestResult> {
    if (pushTestRun) return pushTestRun;
    const t = new core.BalancePushTestJs(JSON.stringify(P), 'walk', walk, Number(P.push_duration), String(P.push_body));
    pushTestRun = new Promise<PushTestResult>((resolve, reject) => {
      const slice = () => {
        if (disposed) {
          t.free();
          reject(new Error('the page was closed'));
          return;
        }
        try {
          if (!t.run(PUSH_TEST_SLICE)) {
            panel.pushTest(t.progress(), null);
            setTimeout(slice, 0);
            return;
          }
          const r = JSON.parse(t.result_json()) as {
            controller: string;
            duration: number;
            body: string;
            directions: { direction: number; largest: number }[];
          };
          const result: PushTestResult = {
            controller: r.controller,
            duration: r.duration,
            body: r.body,
            directions: r.directions.map((d) => d.direction),
            largest: r.directions.map((d) => d.largest),
          };
          lastPushTest = result;
          panel.pushTest(null, result);
          resolve(result);
        } catch (e) {
          reject(e instanceof Error ? e : new Error(String(e)));
        } finally {
          if (t.done() || disposed) t.free();
        }
      };
      setTimeout(slice, 0);
    }).finally(() => (pushTestRun = null));
    return pushTestRun;
  }

  build();
  const panel = createPanel(ctx, {
    push: () => push(),
    oneFoot: () => void oneFoot(),
    pushTest: () => void pushTest().catch((e: Error) => ctx.notice(e.message)),
  });
  const onKey = (e: KeyboardEvent) => {
    const tag = (e.target as HTMLElement | null)?.tagName;
    if (tag === 'INPUT' || tag === 'SELECT' || tag === 'TEXTAREA') return;
    if (e.key === 'p') push();
  };
  window.addEventListener('keydown', onKey);
  // a click on a body part pushes it (a plain click: a drag orbits)
  let down: [number, number] | null = null;
  const onDown = (e: PointerEvent) => (down = [e.clientX, e.clientY]);
  const onUp = (e: PointerEvent) => {
    if (!down || !lab || e.ctrlKey || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4) return;
    down = null;
    const ray = ctx.renderer.pickRay(e.clientX, e.clientY);
    const names = lab.body_names();
    const centres = new Float32Array(lab.body_centres());
    const k = closestPointIndex(ray.origin, ray.dir, centres, 0.15);
    if (k >= 0) push(names[k]);
  };
  ctx.canvas.addEventListener('pointerdown', onDown);
  ctx.canvas.addEventListener('pointerup', onUp);

  const cam = ctx.renderer.camera;
  cam.yaw = 0.7;
  cam.pitch = 0.35;
  cam.distance = 3.2;
  cam.target = [0, 0.8, 0];

  const inst: DemoInstance = {
    dt: () => Number(P.dt),
    step(n) {
      const l = lab;
      if (!l) return;
      const every = Math.max(1, Math.round(1 / PLOT_RATE / Number(P.dt)));
      let left = n;
      while (left > 0) {
        const k = l.step(Math.min(left, every));
        left -= k;
        last = l.readout();
        panel.record(last);
        if (l.ended() || k === 0) break;
      }
      check();
    },
    reset() {
      build();
      panel.clearPlots();
      if (lab && last) panel.update(lab, last);
    },
    paramChanged(key: string, value: ParamValue) {
      if (resets.has(key)) {
        build();
        panel.clearPlots();
      } else if (lab) {
        const note = lab.set(key, JSON.stringify(value));
        if (note) ctx.notice(note);
        last = lab.readout();
      }
      if (lab && last) panel.update(lab, last);
    },
    frame() {
      if (lab && last && ++frames % 6 === 0) panel.update(lab, last);
    },
    render() {
      if (!lab || !last) return;
      if (pushShown && last.time > pushShown.until) pushShown = null;
      drawScene(ctx, lab, last, pushShown ? [...pushShown.at, ...pushShown.force] : null);
    },
    time: () => lab?.time() ?? 0,
    describe() {
      const r = last;
      if (!r) return { en: '', fr: '' };
      if (r.fallTime >= 0)
        return {
          en: `The character fell at ${r.fallTime.toFixed(2)} s.`,
          fr: `Le personnage est tombé à ${r.fallTime.toFixed(2)} s.`,
        };
      const m = (x: number) => (Number.isFinite(x) ? `${(100 * x).toFixed(1)} cm` : '—');
      return {
        en: `The character stands under the ${r.controller} controller in ${r.state.replace('_', ' ')}; margins: COM ${m(r.marginCom)}, capture point ${m(r.marginCapture)}.`,
        fr: `Le personnage tient debout sous le contrôleur ${r.controller}, en ${r.state}; marges : CdM ${m(r.marginCom)}, point de capture ${m(r.marginCapture)}.`,
      };
    },
    getState(): DemoState {
      const r = last;
      if (!r) return { t: 0 };
      return {
        t: r.time,
        steps: r.steps,
        com: new Float64Array(r.com),
        projection: new Float64Array(r.projection),
        capturePoint: new Float64Array(r.capturePoint),
        cop: new Float64Array(r.cop),
        polygon: new Float64Array(r.polygon),
        marginCom: r.marginCom,
        marginCapture: r.marginCapture,
        fallTime: r.fallTime,
      };
    },
    setState() {
      throw new Error('balance: the state lives in the core; reset, or change a parameter');
    },
    actions: {
      /** The core's read-out (BalanceReadout), arrays as plain arrays. */
      readout: () => {
        const r = lab?.readout();
        if (!r) return null;
        return Object.fromEntries(
          Object.entries(r).map(([k, v]) => [k, v instanceof Float64Array ? Array.from(v) : (v as unknown)]),
        );
      },
      /** The same JSON as `pantin balance run` prints (without the wall clock). */
      summary: () => (lab ? JSON.parse(lab.summary_json()) : null),
      /** FNV-1a 64 of every step's state (the CLI's `hash` for the same parameters and steps). */
      hash: () => lab?.hash() ?? '',
      /** A push now with the panel's force, direction and duration, on `body` (default the panel's). */
      push: (body?: unknown) => push(body === undefined ? undefined : String(body)),
      /** Starts the one-foot sequence; false when not in double support. */
      oneFoot: () => oneFoot(),
      /** The push test on fresh characters; resolves with the largest recovered push per direction. */
      pushTest: () => pushTest(),
      lastPushTest: () => lastPushTest,
      /** The bodies a push may name. */
      bodies: () => lab?.body_names() ?? [],
      plotPoints: () => panel.points(),
    },
    dispose() {
      disposed = true;
      window.removeEventListener('keydown', onKey);
      ctx.canvas.removeEventListener('pointerdown', onDown);
      ctx.canvas.removeEventListener('pointerup', onUp);
      lab?.free();
      lab = null;
    },
  };
  if (lab && last) panel.update(lab, last);
  return inst;
}
