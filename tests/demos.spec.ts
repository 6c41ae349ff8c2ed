// Coverage of the demos themselves (after three.js' check-coverage): every ready demo in the
// registry opens and draws a non-blank canvas without errors (one test per chapter); a ready
// chapter missing a piece of the chapter layout (LAYOUT below: page, Rust module and test,
// oracle, spec, bench, OpenCL ports, CLI), or a WGSL compute kernel without its kernels-cl port,
// fails.
import { spawnSync } from 'node:child_process';
import { existsSync, readdirSync, readFileSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { test, expect, load, noErrors } from './fixtures';

const ROOT = fileURLToPath(new URL('..', import.meta.url));

/** Ready chapters, read from their meta.ts files (one generated test each; checked against the registry below). */
const DEMO_DIR = join(ROOT, 'web', 'src', 'demos');
const READY = readdirSync(DEMO_DIR)
  .filter(
    (id) =>
      existsSync(join(DEMO_DIR, id, 'meta.ts')) &&
      /\bstatus:\s*'ready'/.test(readFileSync(join(DEMO_DIR, id, 'meta.ts'), 'utf8')),
  )
  .sort();

test('the generated per-chapter tests cover exactly the ready demos of the registry', async ({ page }) => {
  await load(page, './');
  const demos = await page.evaluate(() => window.pantin.demos());
  const ready = demos.filter((d) => d.status === 'ready').map((d) => d.id);
  expect(ready.length).toBeGreaterThanOrEqual(2);
  expect([...ready].sort()).toEqual(READY);
});

for (const id of READY) {
  test(`${id} opens and draws a non-blank canvas, with no errors`, async ({ page, watch }) => {
    await load(page, './');
    await page.evaluate((d) => window.pantin.open(d), id);
    await page.waitForTimeout(300);
    const px = await page.evaluate(() => window.pantin.pixels());
    expect(px.width, id).toBeGreaterThan(100);
    expect(px.distinctColors, `${id}: distinct colours`).toBeGreaterThan(20);
    expect(px.nonBackground, `${id}: drawn fraction`).toBeGreaterThan(0.2);
    expect(await page.evaluate(() => window.pantin.errors()), id).toEqual([]);
    // the defaults must be a stable scene: two simulated seconds (at most 4000 steps) without a blow-up
    const exploded = await page.evaluate(() => {
      window.pantin.pause();
      const n = Math.min(4000, Math.ceil(2 / window.pantin.dt()));
      for (let i = 0; i < n; i += 250) window.pantin.step(Math.min(250, n - i));
      return window.pantin.exploded();
    });
    expect(exploded, `${id} with its default parameters`).toBeNull();
    await page.screenshot({ path: join(ROOT, 'test-results', `demo-${id}.png`) });
    noErrors(watch);
  });
}

/** The demo folder has a WGSL file with a @compute entry point. */
function hasComputeWgsl(id: string): boolean {
  const dir = join(DEMO_DIR, id);
  if (!existsSync(dir)) return false;
  return readdirSync(dir).some((f) => f.endsWith('.wgsl') && readFileSync(join(dir, f), 'utf8').includes('@compute'));
}

/**
 * The chapter layout: what every ready chapter <id> must have. A path ending in '/' is a
 * directory; `when` limits a piece to the chapters it applies to.
 */
const LAYOUT: { piece: string; path: (id: string) => string; when?: (id: string) => boolean }[] = [
  { piece: 'page metadata', path: (id) => `web/src/demos/${id}/meta.ts` },
  { piece: 'page', path: (id) => `web/src/demos/${id}/main.ts` },
  { piece: 'Rust module', path: (id) => `core-rs/src/${id}/mod.rs` },
  { piece: 'Rust integration test', path: (id) => `core-rs/tests/${id}.rs` },
  { piece: 'Python oracle', path: (id) => `validation/${id}/` },
  { piece: 'Playwright spec', path: (id) => `tests/${id}.spec.ts` },
  { piece: 'benchmark', path: (id) => `tests/bench/${id}.bench.mjs` },
  { piece: 'OpenCL ports (the demo has WGSL compute)', path: (id) => `kernels-cl/${id}/`, when: hasComputeWgsl },
];

/** `target/debug/pantin <id> --help` (built by test-all's cli layer) exits 0; else why not. */
function cliHelpProblem(id: string): string | null {
  const exe = join(ROOT, 'target', 'debug', 'pantin');
  if (!existsSync(exe)) return 'target/debug/pantin is not built (cargo build --bin pantin)';
  const r = spawnSync(exe, [id, '--help'], { encoding: 'utf8', timeout: 60_000 });
  if (r.status === 0) return null;
  return `\`pantin ${id} --help\` exited ${r.status ?? r.signal ?? r.error}: ${(r.stderr ?? '').trim().split('\n')[0]}`;
}

test('every ready chapter has every piece of the chapter layout, and its CLI', async ({ page }) => {
  await load(page, './');
  const ready = (await page.evaluate(() => window.pantin.demos())).filter((d) => d.status === 'ready');
  expect(ready.length).toBeGreaterThanOrEqual(2);
  const missing: string[] = [];
  for (const { id } of ready) {
    for (const { piece, path, when } of LAYOUT) {
      if (when && !when(id)) continue;
      const rel = path(id);
      const abs = join(ROOT, rel);
      const found = rel.endsWith('/') ? existsSync(abs) && statSync(abs).isDirectory() : existsSync(abs);
      if (!found) missing.push(`${id}: ${piece} (${rel})`);
    }
    const cli = cliHelpProblem(id);
    if (cli) missing.push(`${id}: CLI (${cli})`);
  }
  expect(missing, 'pieces missing from ready chapters').toEqual([]);
});

test('every ready chapter takes its parameters from the core table, labelled in both languages', async ({ page }) => {
  // the page's parameters (names, units, kinds, ranges, defaults, options) must be the core's
  // table exactly, as the native CLI prints it (`pantin <id> params`), and meta.ts must label
  // every one of them: a name or range spelled twice cannot drift
  const exe = join(ROOT, 'target', 'debug', 'pantin');
  await load(page, './');
  for (const id of READY) {
    const r = spawnSync(exe, [id, 'params'], { encoding: 'utf8', timeout: 60_000 });
    expect(r.status, `pantin ${id} params: ${r.stderr}`).toBe(0);
    const core = (JSON.parse(r.stdout) as { params: Record<string, unknown>[] }).params;
    await page.evaluate((d) => window.pantin.open(d), id);
    const specs = await page.evaluate(() => window.pantin.paramSpecs());
    expect(specs.map((s) => s.key).sort(), id).toEqual(core.map((c) => c.name as string).sort());
    for (const c of core) {
      const s = specs.find((x) => x.key === c.name)!;
      const where = `${id}.${c.name as string}`;
      expect([s.unit, s.kind, s.default, s.min, s.max, s.resets], where).toEqual([
        c.unit,
        c.kind,
        c.default,
        c.min,
        c.max,
        c.resets,
      ]);
      if (c.kind === 'enum')
        expect(
          s.options?.map((o) => o.value),
          where,
        ).toEqual(c.options);
      expect(s.label.en.length > 0 && s.label.fr.length > 0, `${where} label`).toBe(true);
    }
    expect(await page.evaluate(() => window.pantin.errors()), id).toEqual([]);
  }
});

test('every WGSL compute kernel has its OpenCL port', async () => {
  // every *.wgsl with a @compute entry point in a demo folder has kernels-cl/<id>/<stem>.cl
  let kernels = 0;
  for (const id of readdirSync(DEMO_DIR)) {
    for (const f of readdirSync(join(DEMO_DIR, id)).filter((f) => f.endsWith('.wgsl'))) {
      const src = readFileSync(join(DEMO_DIR, id, f), 'utf8');
      if (!src.includes('@compute')) continue;
      kernels++;
      const cl = join(ROOT, 'kernels-cl', id, f.replace(/\.wgsl$/, '.cl'));
      expect(existsSync(cl), cl).toBe(true);
    }
  }
  expect(kernels).toBeGreaterThan(0);
});

test('planned chapters show their state instead of a demo', async ({ page, watch }) => {
  await load(page, './?demo=motion_graph');
  await expect(page.locator('.planned-notice')).toContainText('planned');
  noErrors(watch);
});
