// Coverage of the demos themselves (after three.js' check-coverage): every ready demo in the
// registry opens and draws a non-blank canvas without errors (one test per chapter); a ready
// demo without its own spec file, or a WGSL compute kernel without its kernels-cl port, fails.
import { existsSync, readdirSync, readFileSync } from 'node:fs';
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

test('every ready demo has a spec, every WGSL compute kernel has its OpenCL port', async ({ page }) => {
  await load(page, './');
  const metas = await page.evaluate(() => window.pantin.demos());
  const specs = readdirSync(join(ROOT, 'tests'));
  for (const d of metas.filter((m) => m.status === 'ready')) {
    expect(specs, `tests/${d.id}.spec.ts`).toContain(`${d.id}.spec.ts`);
  }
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
  await load(page, './?demo=simbicon');
  await expect(page.locator('.planned-notice')).toContainText('planned');
  noErrors(watch);
});
