// Sending the page's parameters to both cores and rebuilding the grids and their meshes.
import { coreParams, MAX_WORK, MESH_COLORS, PIN_CODES, SELF_MAX } from './params';
import type { Readouts } from './readouts';
import type { Scene } from './scene';

function notice(s: Scene, en: string, fr: string) {
  s.ctx.notice({ en, fr });
}

/** Sends every live parameter to both cores, keeping the work of one step under MAX_WORK. */
export function applyParams(s: Scene) {
  for (let c = 0; c < 2; c++) {
    const cl = s.cloths[c]!;
    const p = coreParams(s.ctx.params, c);
    for (const [k, v] of Object.entries(p)) cl.set_param(k, v);
    const links = cl.link_pairs().length / 2;
    if (cl.metrics().workPerStep > MAX_WORK) {
      const subs = Math.max(1, Math.min(p.substeps!, Math.floor(MAX_WORK / links)));
      const it = Math.max(1, Math.min(p.iterations!, Math.floor(MAX_WORK / (links * subs))));
      cl.set_param('substeps', subs);
      cl.set_param('iterations', it);
      notice(
        s,
        `work per step capped at ${MAX_WORK.toExponential(0)} projections: ${it} iterations × ${subs} substeps on ${links} links`,
        `travail par pas limité à ${MAX_WORK.toExponential(0)} projections : ${it} itérations × ${subs} sous-pas sur ${links} liens`,
      );
    }
  }
}

/** Rebuilds both grids (N, M, pinning) and their meshes. */
export function rebuild(s: Scene, readouts: Readouts) {
  const { ctx, cloths } = s;
  const P = ctx.params;
  const num = (k: string) => Number(P[k]);
  for (const cl of cloths) {
    for (const k of ['nx', 'ny'] as const) {
      const msg = cl.set_param(k, num(k));
      if (msg) ctx.notice(msg);
    }
    cl.set_param('pin', PIN_CODES[String(P.pin)] ?? 1);
    cl.reset();
  }
  if (P.self_collision && num('nx') * num('ny') > SELF_MAX) {
    notice(s, 'self-collision is off above 64² particles', 'l’auto-collision est coupée au-delà de 64² particules');
  }
  applyParams(s);
  for (const c of cloths) c.reset();
  for (const m of s.meshes) m.destroy();
  const tri = new Uint32Array(cloths[0]!.triangles());
  const n = cloths[0]!.nx() * cloths[0]!.ny();
  s.meshes = MESH_COLORS.map((color) =>
    ctx.renderer.createMesh(tri, n, { color, backColor: [color[0] * 0.6, color[1] * 0.6, color[2] * 0.6, 1] }),
  );
  s.grabbed = null;
  s.debugPairs = null;
  s.stepMs = [0, 0];
  readouts.clear();
}

/** Reports the first exploded cloth to the shell; false when one has. */
export function check(s: Scene): boolean {
  for (let c = 0; c < 2; c++) {
    const why = s.cloths[c]!.exploded();
    if (why) {
      const side = c === 0 ? ['left', 'gauche'] : ['right', 'droite'];
      s.ctx.explode({ en: `The ${side[0]} cloth: ${why}`, fr: `Le tissu de ${side[1]} : ${why}` });
      return false;
    }
  }
  return true;
}
