// Coverage of the demos themselves (after three.js' check-coverage): every demo in the registry
// opens and draws a non-blank canvas without errors; a ready demo without its own spec file,
// or a WGSL compute kernel without its kernels-cl port, fails.
import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { test, expect, load, noErrors } from './fixtures';

const ROOT = fileURLToPath(new URL('..', import.meta.url));

test('every ready demo opens and draws a non-blank canvas, with no errors', async ({ page, watch }) => {
  // one pass over every ready chapter (two simulated seconds each): its time grows with them
  test.slow();
  await load(page, './');
  const demos = await page.evaluate(() => window.pantin.demos());
  const ready = demos.filter((d) => d.status === 'ready');
  expect(ready.length).toBeGreaterThanOrEqual(2);
  for (const d of ready) {
    await page.evaluate((id) => window.pantin.open(id), d.id);
    await page.waitForTimeout(300);
    const px = await page.evaluate(() => window.pantin.pixels());
    expect(px.width, d.id).toBeGreaterThan(100);
    expect(px.distinctColors, `${d.id}: distinct colours`).toBeGreaterThan(20);
    expect(px.nonBackground, `${d.id}: drawn fraction`).toBeGreaterThan(0.2);
    expect(await page.evaluate(() => window.pantin.errors()), d.id).toEqual([]);
    // the defaults must be a stable scene: two simulated seconds (at most 4000 steps) without a blow-up
    const exploded = await page.evaluate(() => {
      window.pantin.pause();
      const n = Math.min(4000, Math.ceil(2 / window.pantin.dt()));
      for (let i = 0; i < n; i += 250) window.pantin.step(Math.min(250, n - i));
      return window.pantin.exploded();
    });
    expect(exploded, `${d.id} with its default parameters`).toBeNull();
    await page.screenshot({ path: join(ROOT, 'test-results', `demo-${d.id}.png`) });
  }
  noErrors(watch);
});

test('every ready demo has a spec, every WGSL compute kernel has its OpenCL port', async ({ page }) => {
  await load(page, './');
  const metas = await page.evaluate(() => window.pantin.demos());
  const specs = readdirSync(join(ROOT, 'tests'));
  for (const d of metas.filter((m) => m.status === 'ready')) {
    expect(specs, `tests/${d.id}.spec.ts`).toContain(`${d.id}.spec.ts`);
  }
  // every *.wgsl with a @compute entry point in a demo folder has kernels-cl/<id>/<stem>.cl
  const demoDir = join(ROOT, 'web', 'src', 'demos');
  let kernels = 0;
  for (const id of readdirSync(demoDir)) {
    for (const f of readdirSync(join(demoDir, id)).filter((f) => f.endsWith('.wgsl'))) {
      const src = readFileSync(join(demoDir, id, f), 'utf8');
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
