// Chapter 7: PD tracking. The ragdoll of the ragdoll chapter (rapier3d, Rust core) tracks a
// library clip: explicit PD torques τ = kp(θd ⊖ θ) + kd(θ̇d − θ̇) per joint (slide 26) or
// rapier's implicit joint motors, with the root held by the "hand of god" or left physical.
// Everything is computed by PdTrackerJs (core-rs/src/control, WASM); this file forwards the
// parameters, draws the ragdoll beside its mocap ghost and plots the errors and torques.
import type { DemoContext, DemoInstance, DemoState, ParamValue } from '../../app/types';
import { bvhPicker, loadFailure, readText } from '../../app/bvh-file';
import { libraryClip } from '../../app/motions';
import { loadCore } from '../../app/wasm';
import type { PdTrackerJs } from '../../pkg/pantin_core.js';
import { GROUPS } from './meta';

type Core = Awaited<ReturnType<typeof loadCore>>;

/** What the panel says of the clip being tracked. */
interface ClipInfo {
  name: string;
  source: string;
  licence: string;
}

/** Local files above this size are refused: the ragdoll is built from the text on the main thread (bytes). */
const MAX_FILE_BYTES = 32e6;

/** The mocap ghost walks this far (m) beside the ragdoll, along +z. */
const GHOST_OFFSET = 1.0;
const BODY: [number, number, number, number] = [0.93, 0.62, 0.3, 1];
const GHOST: [number, number, number, number] = [0.55, 0.75, 0.95, 1];
const COLORS = ['#ff9f43', '#5fb3ff', '#7bd389', '#e66', '#c9a0ff', '#f6d55c', '#3caea3', '#aaa'];

/** Core parameter values of the demo's keys (names of `pantin_core::control::params`). */
function coreParams(P: Record<string, ParamValue>): Record<string, number> {
  const out: Record<string, number> = {
    mode: P.mode === 'motors' ? 1 : 0,
    root: P.root === 'physical' ? 1 : 0,
    dt: Number(P.dt),
    gravity: Number(P.gravity),
    looped: 1,
    velocity_target: P.velocity_target ? 1 : 0,
    root_omega: Number(P.root_omega),
  };
  for (const g of GROUPS) for (const k of ['kp', 'kd', 'tau']) out[`${k}_${g}`] = Number(P[`${k}_${g}`]);
  return out;
}

export async function create(ctx: DemoContext): Promise<DemoInstance> {
  const core: Core = await loadCore();
  const P = ctx.params;
  const fr = () => ctx.lang() === 'fr';
  let tracker: PdTrackerJs | null = null;
  let clipText = '';
  let about: ClipInfo | null = null;
  let lastError = '';
  /** Counts local loads: a load that a newer one overtook drops its result. */
  let loadSeq = 0;

  const box = document.createElement('div');
  box.className = 'pd-panel';
  box.innerHTML = `<div><b data-k="name"></b></div><div data-k="source" class="small"></div><div data-k="status"></div>
    <div data-k="picker"></div><table data-k="errors"></table><details><summary data-k="gainsTitle"></summary><table data-k="gains" class="small"></table></details>`;
  ctx.info.appendChild(box);
  const el = (k: string) => box.querySelector(`[data-k="${k}"]`) as HTMLElement;
  const picker = bvhPicker(ctx.canvas, ctx.lang, (f, name) => void loadFile(f, name));
  el('picker').replaceWith(picker.element);

  const series = GROUPS.map((g, i) => ({ label: g, color: COLORS[i]! }));
  const errPlot = ctx.addPlot({
    title: { en: 'Tracking error per joint group', fr: 'Erreur de suivi par groupe' },
    xLabel: 't [s]',
    yLabel: '°',
    mode: 'time',
    window: 900,
    series,
  });
  const tauPlot = ctx.addPlot({
    title: { en: 'Applied torque per joint group (mean |τ|)', fr: 'Couple appliqué par groupe (|τ| moyen)' },
    xLabel: 't [s]',
    yLabel: 'N·m',
    mode: 'time',
    window: 900,
    series,
  });

  function applyParams(t: PdTrackerJs) {
    for (const [k, v] of Object.entries(coreParams(P))) {
      const n = t.set_param(k, v);
      if (n) ctx.notice(n);
    }
  }

  function fail(what: string, message: string) {
    lastError = loadFailure(what, message, tracker !== null, ctx.lang());
    ctx.notice(lastError);
    describe();
  }

  /** Builds the ragdoll and its controller for the BVH text; the previous one stays on failure. */
  function build(text: string, info: ClipInfo | null, what: string): boolean {
    try {
      const next = new core.PdTrackerJs(text);
      applyParams(next);
      next.reset();
      tracker?.free();
      tracker = next;
      clipText = text;
      about = info;
      lastError = '';
      for (const w of next.warnings()) ctx.notice(w);
      errPlot.clear();
      tauPlot.clear();
      record();
      describe();
      fitCamera();
      return true;
    } catch (e) {
      fail(what, e instanceof Error ? e.message : String(e));
      return false;
    }
  }

  async function loadLibrary(name: string): Promise<boolean> {
    try {
      const { entry, text } = await libraryClip(name);
      return build(
        text,
        { name: `${entry.title} (${entry.file})`, source: entry.source, licence: entry.licence },
        entry.name,
      );
    } catch (e) {
      fail(name, e instanceof Error ? e.message : String(e));
      return false;
    }
  }

  /** Reads a local file (never uploaded) with progress, then builds from it; true once built. */
  async function loadFile(file: Blob, name: string): Promise<boolean> {
    const seq = ++loadSeq;
    const progress = picker.progress;
    if (file.size > MAX_FILE_BYTES) {
      fail(
        name,
        fr()
          ? `${(file.size / 1e6).toFixed(0)} Mo : au-delà de ${MAX_FILE_BYTES / 1e6} Mo, ouvrez-le au chapitre mocap`
          : `${(file.size / 1e6).toFixed(0)} MB: above ${MAX_FILE_BYTES / 1e6} MB, open it in the mocap chapter`,
      );
      return false;
    }
    progress.hidden = false;
    progress.value = 0;
    try {
      const text = await readText(file, (bytes, total) => {
        if (seq === loadSeq) progress.value = total > 0 ? bytes / total : 1;
      });
      if (seq !== loadSeq) return false; // a newer load started meanwhile: it wins
      return build(
        text,
        {
          name,
          source: fr() ? 'fichier local' : 'local file',
          licence: fr() ? 'celle du fichier' : 'that of the file',
        },
        name,
      );
    } catch (e) {
      if (seq === loadSeq) fail(name, e instanceof Error ? e.message : String(e));
      return false;
    } finally {
      if (seq === loadSeq) progress.hidden = true;
    }
  }

  function describe() {
    el('name').textContent = about?.name ?? '';
    el('source').textContent = about ? `Source: ${about.source} — licence: ${about.licence}` : '';
    el('status').className = lastError ? 'bad' : '';
    el('status').textContent = lastError;
    el('gainsTitle').textContent = fr()
      ? 'Gains par articulation (kp, kd, τmax, I, dt max du PD explicite)'
      : 'Gains per joint (kp, kd, τmax, I, explicit-PD dt limit)';
    if (!tracker) return;
    const rows = JSON.parse(tracker.gains_json()) as {
      name: string;
      group: string;
      kind: string;
      kp: number;
      kd: number;
      tau_max: number;
      inertia: number;
      dt_limit: number;
    }[];
    el('gains').innerHTML =
      `<tr><th>${fr() ? 'articulation' : 'joint'}</th><th>${fr() ? 'groupe' : 'group'}</th><th>kp [N·m/rad]</th><th>kd [N·m·s/rad]</th><th>τmax [N·m]</th><th>I [kg·m²]</th><th>dt max [ms]</th></tr>` +
      rows
        .map(
          (r) =>
            `<tr><td>${r.name} (${r.kind})</td><td>${r.group}</td><td>${r.kp.toFixed(1)}</td><td>${r.kd.toFixed(2)}</td><td>${r.tau_max.toFixed(0)}</td><td>${r.inertia.toFixed(4)}</td><td>${(1000 * r.dt_limit).toFixed(2)}</td></tr>`,
        )
        .join('');
  }

  function readouts() {
    if (!tracker) return;
    const last = tracker.errors_last();
    const mean = tracker.errors_mean();
    const tq = tracker.torques_last();
    const present = tracker.groups();
    const cell = (x: number) => (Number.isFinite(x) ? x.toFixed(2) : '—');
    el('errors').innerHTML =
      `<tr><th>${fr() ? 'groupe' : 'group'}</th><th>${fr() ? 'erreur' : 'error'} [°]</th><th>${fr() ? 'moyenne' : 'mean'} [°]</th><th>|τ| [N·m]</th></tr>` +
      GROUPS.map((g, i) =>
        present.includes(g)
          ? `<tr><td><span class="swatch" style="background:${COLORS[i]}"></span>${g}</td><td>${cell(last[i]!)}</td><td>${cell(mean[i]!)}</td><td>${cell(tq[i]!)}</td></tr>`
          : '',
      ).join('') +
      `<tr><td><b>${fr() ? 'toutes' : 'all'}</b></td><td></td><td><b>${cell(tracker.mean_error())}</b></td><td></td></tr>` +
      `<tr><td>${fr() ? 'hauteur de la racine' : 'root height'}</td><td colspan="3">${tracker.root_height().toFixed(3)} m</td></tr>`;
  }

  function record() {
    if (!tracker) return;
    const t = tracker.time();
    errPlot.push(t, Array.from(tracker.errors_last()).slice(0, GROUPS.length));
    tauPlot.push(t, Array.from(tracker.torques_last()).slice(0, GROUPS.length));
  }

  function check() {
    if (!tracker) return;
    const why = tracker.exploded();
    if (!why) return;
    const mode = P.mode === 'motors' ? 'motors' : 'explicit PD';
    ctx.explode({
      en: `${why} (${mode}, dt = ${(1000 * Number(P.dt)).toFixed(3)} ms). ${tracker.stability_hint()} Lower dt, lower kp or kd, or switch to rapier motors, then reset.`,
      fr: `${why} (${mode}, dt = ${(1000 * Number(P.dt)).toFixed(3)} ms). ${tracker.stability_hint()} Réduisez dt, kp ou kd, ou passez aux moteurs rapier, puis réinitialisez.`,
    });
  }

  function fitCamera() {
    if (!tracker) return;
    const p = tracker.body_poses();
    ctx.renderer.camera.fit([p[0]!, 0.9, p[2]! + GHOST_OFFSET / 2], 2.2);
  }

  ctx.renderer.camera.yaw = 0.9;
  ctx.renderer.camera.pitch = 0.25;
  await loadLibrary(String(P.clip));
  if (!tracker) throw new Error(lastError || 'the default clip did not load');

  let frames = 0;
  const inst: DemoInstance = {
    dt: () => Number(P.dt),
    step(n) {
      if (!tracker) return;
      // record about 60 plot points per simulated second whatever dt is
      const every = Math.max(1, Math.round(1 / 60 / Number(P.dt)));
      let left = n;
      while (left > 0) {
        const k = Math.min(left, every);
        const done = tracker.step(k);
        left -= k;
        record();
        if (done < k) break;
      }
      check();
    },
    reset() {
      tracker?.reset();
      errPlot.clear();
      tauPlot.clear();
      record();
      readouts();
    },
    paramChanged(key: string, value: ParamValue) {
      if (key === 'clip') {
        void loadLibrary(String(value));
        return;
      }
      if (tracker) applyParams(tracker);
      describe();
    },
    frame() {
      if (++frames % 10 === 0) readouts();
    },
    render() {
      const r = ctx.renderer;
      r.ground({ size: 30, gridStep: 0.5 });
      if (!tracker) return;
      const poses = tracker.body_poses();
      const radius = tracker.body_radius();
      const half = tracker.body_half_height();
      const nb = tracker.body_count();
      const a = new Float32Array(3 * nb);
      const b = new Float32Array(3 * nb);
      for (let i = 0; i < nb; i++) {
        const [x, y, z, qx, qy, qz, qw] = Array.from(poses.subarray(7 * i, 7 * i + 7));
        // the capsule axis is the body's +Y: column 1 of the rotation matrix
        const ax = 2 * (qx! * qy! - qw! * qz!);
        const ay = 1 - 2 * (qx! * qx! + qz! * qz!);
        const az = 2 * (qy! * qz! + qw! * qx!);
        const h = half[i]!;
        a.set([x! - h * ax, y! - h * ay, z! - h * az], 3 * i);
        b.set([x! + h * ax, y! + h * ay, z! + h * az], 3 * i);
      }
      r.capsules(a, b, radius, BODY);
      const cam = r.camera;
      cam.target = [
        cam.target[0] + 0.05 * (poses[0]! - cam.target[0]),
        cam.target[1],
        cam.target[2] + 0.05 * (poses[2]! + GHOST_OFFSET / 2 - cam.target[2]),
      ];
      if (!P.ghost) return;
      const w = tracker.ghost();
      const parents = tracker.parents();
      const ends = tracker.end_site_parents();
      const nj = parents.length;
      const ga: number[] = [];
      const gb: number[] = [];
      const seg = (i: number, j: number) => {
        const d = Math.hypot(w[3 * i]! - w[3 * j]!, w[3 * i + 1]! - w[3 * j + 1]!, w[3 * i + 2]! - w[3 * j + 2]!);
        if (d < 1e-6) return;
        ga.push(w[3 * i]!, w[3 * i + 1]!, w[3 * i + 2]! + GHOST_OFFSET);
        gb.push(w[3 * j]!, w[3 * j + 1]!, w[3 * j + 2]! + GHOST_OFFSET);
      };
      for (let j = 0; j < nj; j++) if (parents[j]! >= 0) seg(parents[j]!, j);
      for (let e = 0; e < ends.length; e++) seg(ends[e]!, nj + e);
      if (ga.length) r.capsules(new Float32Array(ga), new Float32Array(gb), 0.03, GHOST);
    },
    time: () => tracker?.time() ?? 0,
    getState(): DemoState {
      if (!tracker) return { t: 0 };
      return {
        t: tracker.time(),
        steps: tracker.steps(),
        /** 7 per body: x y z (m), qx qy qz qw */
        bodies: tracker.body_poses(),
        /** the mocap ghost: joints (3·J) then end sites (3·E), m, without the display offset */
        ghost: tracker.ghost(),
        errorsLast: tracker.errors_last(),
        errorsMean: tracker.errors_mean(),
        torques: tracker.torques_last(),
        meanError: tracker.mean_error(),
        rootHeight: tracker.root_height(),
      };
    },
    setState(s) {
      if (typeof s.t !== 'number' || !tracker)
        throw new Error('setState expects { t: seconds } (the ragdoll restarts on the mocap at t)');
      tracker.restart_at(s.t);
      errPlot.clear();
      tauPlot.clear();
    },
    actions: {
      /** Loads a library clip by name; resolves true when built. */
      load: (name: unknown) => loadLibrary(String(name)),
      /** Builds from BVH text; false (the previous ragdoll kept) on error. */
      loadText: (text: unknown) => build(String(text), null, 'clip'),
      /** The clip being tracked: { name, source, licence } (null for text given to loadText). */
      clip: () => about && { ...about },
      error: () => lastError,
      /** The same JSON as `pantin pd_tracking track` prints (errors per group, root heights, hash). */
      summary: () => (tracker ? JSON.parse(tracker.summary_json()) : null),
      /** FNV-1a hash of the body states after every step (equal to the native CLI's). */
      hash: () => tracker?.hash() ?? '',
      /** Core parameters, ready for `pantin pd_tracking track --params`. */
      coreParams: () =>
        tracker ? Object.fromEntries(core.pd_param_names().map((n: string) => [n, tracker!.param(n)])) : {},
      gains: () => (tracker ? JSON.parse(tracker.gains_json()) : []),
      groups: () => tracker?.groups() ?? [],
      clipText: () => clipText,
      exploded: () => tracker?.exploded() ?? '',
    },
    dispose() {
      picker.dispose();
      tracker?.free();
      tracker = null;
    },
  };
  readouts();
  return inst;
}
