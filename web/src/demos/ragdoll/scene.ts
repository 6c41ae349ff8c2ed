// The chapter's actions on both worlds: build from the clip, play the mocap, go limp, drop, step.
import type { DemoContext } from '../../app/types';
import type { Panel } from './panel';
import { clipText, DT, FORMULATIONS, LIVE_PARAMS, num, type Core, type RagdollState } from './state';

export interface Scene {
  /** Forwards the live parameters to both worlds. */
  applyParams(): void;
  /** Rebuilds both worlds from the clip and the scenery parameters, then resets. */
  rebuild(): Promise<void>;
  /** Back to the start of the mocap, the automatic hand-over on. */
  resetScene(): void;
  /** Back to the mocap, the automatic hand-over off. */
  play(): void;
  goLimp(at?: number): void;
  drop(h?: number): void;
  /** Plays the mocap, hands over at limp_at, then steps both worlds n steps in all. */
  step(n: number): void;
}

export function createScene(ctx: DemoContext, core: Core, s: RagdollState, panel: Panel): Scene {
  const P = ctx.params;

  function applyParams() {
    for (const r of s.rags) {
      for (const k of LIVE_PARAMS) r.set_param(k, num(P, k));
    }
  }

  async function rebuild() {
    const name = String(P.clip);
    const text = await clipText(name);
    for (const r of s.rags) r.free();
    s.rags = [];
    try {
      s.rags = FORMULATIONS.map((_, i) => {
        const r = new core.RagdollJs(name, text, num(P, 'radius_scale'));
        r.set_param('formulation', i);
        r.set_scenery(Boolean(P.stairs), Boolean(P.obstacles));
        return r;
      });
    } catch (e) {
      ctx.notice(`${name}: ${e instanceof Error ? e.message : String(e)}`);
      throw e;
    }
    s.clipName = name;
    applyParams();
    resetScene();
    panel.massTable();
    fitCamera();
  }

  function resetScene() {
    for (const r of s.rags) r.play();
    s.t = 0;
    s.autoLimp = true;
    s.exploded = '';
    s.stepMs = [0, 0];
    s.selected = -1;
    panel.clearPlots();
    panel.status();
    panel.readout();
  }

  function play() {
    resetScene();
    s.autoLimp = false;
  }

  function goLimp(at = s.t) {
    for (const r of s.rags) r.go_limp(at);
    s.t = at;
    s.autoLimp = false;
    s.exploded = '';
    panel.clearPlots();
    panel.status();
  }

  function drop(h = num(P, 'drop_height')) {
    for (const r of s.rags) r.drop_from(s.t, h);
    s.autoLimp = false;
    s.exploded = '';
    panel.clearPlots();
    panel.status();
  }

  function fitCamera() {
    const r = s.rags[0];
    if (!r) return;
    const c = r.mocap_capsules(0);
    let hi = 0;
    for (let i = 1; i < c.length; i += 3) hi = Math.max(hi, c[i]!);
    ctx.renderer.camera.fit([0, hi / 2, 0], Math.max(1.2, hi * 1.3));
  }

  /** Pauses the page (ctx.explode) if a world blew up; false then. */
  function check(): boolean {
    if (!s.exploded) return true;
    const f = FORMULATIONS[s.explodedIn]!;
    ctx.explode({
      en: `The ${f} ragdoll: ${s.exploded}. Lower the ball speed, ball mass or restitution, raise the solver iterations, then reset.`,
      fr: `La poupée ${f} : ${s.exploded}. Réduisez la vitesse ou la masse des balles ou la restitution, augmentez les itérations, puis remettez à zéro.`,
    });
    return false;
  }

  function step(n: number) {
    const r0 = s.rags[0];
    if (!r0) return;
    let left = n;
    if (!r0.limp()) {
      // the mocap plays; the automatic hand-over happens at limp_at
      while (left > 0 && !s.rags[0]!.limp()) {
        s.t += DT;
        left--;
        if (s.autoLimp && s.t >= num(P, 'limp_at') - 1e-9) goLimp(s.t);
      }
      if (left === 0) return;
    }
    for (let i = 0; i < s.rags.length; i++) {
      const t0 = performance.now();
      const why = s.rags[i]!.step(left);
      s.stepMs[i] = (performance.now() - t0) / left;
      if (why && !s.exploded) {
        s.exploded = why;
        s.explodedIn = i;
      }
    }
    panel.record();
    check();
  }

  return { applyParams, rebuild, resetScene, play, goLimp, drop, step };
}
