// Collision lab steps per second (the five lanes: penalty, projection, back-tracking, discrete
// and swept wall), default scene: natively (`pantin collisions bench`, release), as WASM in
// Chromium through the page (the chapter's own step, as in integrators.bench.mjs) and as WASM in
// Node (the core alone, the native bench's loop).
// The native bench resets the scene every 100 000 steps (BENCH_BATCH of core-rs common::cli);
// both WASM runners do the same, so every runner times the same mix of falling, bouncing and
// resting particles.
// - WASM (Node): the wasm-bindgen build of web/src/pkg, CollisionLabJs with the core's default
//   parameters (collision_default_params, the native bench's scene), reset + step(100 000) per
//   batch, as natively. Its trace hash after 100 000 steps must equal native's (the core is
//   deterministic across targets): the same work, bit for bit.
// - WASM (Chromium): the collisions page has no step-the-core-only action, so this is
//   pantin.step(5000), the chapter's step as the transport's step button runs it: the core plus
//   the page's bookkeeping (held ball, apex tracking, one plot point per call), rendering off.
//   Its scene is the page's (ball radius 0.08 m, native 0.1 m), so no hash is compared.
import { readFileSync, existsSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';

export const name = 'collisions';
export const description =
  'CollisionLab steps/s (5 lanes, default scene): native vs WASM in Node (core) vs WASM in Chromium (page)';

/** Steps between resets, as in the native bench (core-rs common::cli BENCH_BATCH). */
const BATCH = 100_000;

/** The wasm-bindgen build the site uses (scripts/build-wasm.mjs), instantiated in Node. */
async function loadCore(root) {
  const dir = join(root, 'web', 'src', 'pkg');
  const js = join(dir, 'pantin_core.js');
  const wasm = join(dir, 'pantin_core_bg.wasm');
  if (!existsSync(js) || !existsSync(wasm))
    throw new Error(`${dir} has no WASM build: run node scripts/build-wasm.mjs`);
  const core = await import(pathToFileURL(js).href);
  core.initSync({ module: readFileSync(wasm) });
  return core;
}

function nodeRun(core, seconds) {
  const lab = new core.CollisionLabJs(core.collision_default_params());
  try {
    const batch = (n) => {
      lab.reset();
      lab.step(n);
      return lab.trace_hash();
    };
    // warm up: V8 tiers WASM up over the first seconds
    let end = performance.now() + 2500;
    while (performance.now() < end) batch(BATCH / 10);
    const hash = batch(BATCH);
    let steps = 0;
    const t0 = performance.now();
    end = t0 + seconds * 1000;
    while (performance.now() < end) {
      batch(BATCH);
      steps += BATCH;
    }
    return { steps_per_s: steps / ((performance.now() - t0) / 1000), hash };
  } finally {
    lab.free();
  }
}

export async function run(ctx) {
  const native = ctx.native(['collisions', 'bench', '--seconds', String(ctx.seconds)]);
  const nativeHash = ctx.native(['collisions', 'bench', '--steps', String(BATCH)]).trace_hash;

  const node = nodeRun(await loadCore(ctx.root), ctx.seconds);
  // the same trajectory: the core promises WASM = native bit for bit
  if (node.hash !== nativeHash)
    throw new Error(`WASM (Node) trace hash after ${BATCH} steps ${node.hash} differs from native ${nativeHash}`);

  await ctx.page.goto(`${ctx.base}?demo=collisions`);
  await ctx.page.waitForFunction(() => typeof window.pantin !== 'undefined');
  const web = await ctx.page.evaluate(
    async ([seconds, batch]) => {
      await window.pantin.ready();
      window.pantin.pause();
      window.pantin.rendering(false); // no frames while timing: a CPU WebGPU shares the cores with them
      const step = (n) => {
        if (window.pantin.step(n) !== n) throw new Error(`collisions stopped: ${window.pantin.exploded()}`);
      };
      // warm up: V8 tiers WASM up over the first seconds
      const until = (t) => performance.now() < t;
      let end = performance.now() + 2500;
      while (until(end)) step(2000);
      window.pantin.reset();
      let steps = 0;
      let sinceReset = 0;
      const t0 = performance.now();
      end = t0 + seconds * 1000;
      while (until(end)) {
        if (sinceReset >= batch) {
          window.pantin.reset();
          sinceReset = 0;
        }
        step(5000);
        steps += 5000;
        sinceReset += 5000;
      }
      return { steps_per_s: steps / ((performance.now() - t0) / 1000) };
    },
    [ctx.seconds, BATCH],
  );
  return [
    {
      case: '5 lanes, default scene',
      runner: 'native (release)',
      value: native.steps_per_s,
      unit: 'steps/s',
      ratio: 1,
      baseline: 'native',
    },
    {
      case: '5 lanes, default scene',
      runner: 'WASM (Node, core)',
      value: node.steps_per_s,
      unit: 'steps/s',
      ratio: node.steps_per_s / native.steps_per_s,
      baseline: 'native',
    },
    {
      case: '5 lanes, default scene',
      runner: 'WASM (Chromium, page step)',
      value: web.steps_per_s,
      unit: 'steps/s',
      ratio: web.steps_per_s / native.steps_per_s,
      baseline: 'native',
    },
  ];
}
