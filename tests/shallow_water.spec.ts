// Chapter shallow_water in the browser: it renders; a brush stroke adds the expected volume; a
// preset link reproduces its state; the browser's WGSL matches the OpenCL oracle's golden
// fields (validation/shallow_water/scenarios/golden, written by
// `python -m validation.shallow_water.scenarios`).
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import type { Page } from '@playwright/test';
import { test, expect, load, openPaused, noErrors, pantinCli } from './fixtures';

const ROOT = fileURLToPath(new URL('..', import.meta.url));
const SCEN = join(ROOT, 'validation', 'shallow_water', 'scenarios');

/** A little-endian float32/float64 C-order .npy file as a flat number array. */
function readNpy(path: string): { shape: number[]; data: number[] } {
  const b = readFileSync(path);
  if (b.subarray(0, 6).toString('latin1') !== '\x93NUMPY') throw new Error(`${path}: not .npy`);
  const major = b[6]!;
  const hlen = major === 1 ? b.readUInt16LE(8) : b.readUInt32LE(8);
  const start = major === 1 ? 10 : 12;
  const header = b.subarray(start, start + hlen).toString('latin1');
  const descr = /'descr':\s*'([^']+)'/.exec(header)![1]!;
  const shape = /'shape':\s*\(([^)]*)\)/
    .exec(header)![1]!
    .split(',')
    .filter((s) => s.trim())
    .map(Number);
  const body = b.subarray(start + hlen);
  const n = shape.reduce((a, c) => a * c, 1);
  const data: number[] = [];
  for (let k = 0; k < n; k++) data.push(descr === '<f8' ? body.readDoubleLE(8 * k) : body.readFloatLE(4 * k));
  return { shape, data };
}

function scenario(name: string) {
  const j = JSON.parse(readFileSync(join(SCEN, `${name}.json`), 'utf8'));
  const fields: Record<string, number[]> = {};
  for (const [k, f] of Object.entries(j.fields as Record<string, string>)) fields[k] = readNpy(join(SCEN, f)).data;
  return { ...j, fields };
}

type Fields = { nx: number; ny: number; eta: number[]; g: number[]; v1: number[]; v2: number[] };
const volume = (f: Fields, dx: number) => f.eta.reduce((s, e) => s + e, 0) * dx * dx;

test('the chapter renders the water height field without errors', async ({ page, watch }) => {
  await load(page, './?demo=shallow_water');
  const r = await openPaused(page, 'shallow_water', { preset: 'drop', grid: 64 });
  expect(r.params.grid).toBe(64);
  await page.evaluate(() => window.pantin.step(20));
  const px = await page.evaluate(() => window.pantin.pixels());
  expect(px.distinctColors).toBeGreaterThan(50);
  expect(px.nonBackground).toBeGreaterThan(0.2);
  const st = (await page.evaluate(() => window.pantin.call('stats'))) as {
    volume: number;
    nonFinite: number;
    hmax: number;
  };
  expect(st.nonFinite).toBe(0);
  expect(st.volume).toBeGreaterThan(60); // 8 m × 8 m × 1 m pool plus the drop
  noErrors(watch);
});

test('a 2048² grid is drawn through every 4th grid point and covers what the 512² grid covers', async ({
  page,
  watch,
}) => {
  await load(page, './?demo=shallow_water');
  const seen: Record<number, { stride: number; vertices: number; nonBackground: number }> = {};
  for (const grid of [512, 2048]) {
    await openPaused(page, 'shallow_water', { preset: 'dam_break', grid });
    const d = (await page.evaluate(() => window.pantin.call('drawn'))) as { stride: number; vertices: number };
    const px = await page.evaluate(() => window.pantin.pixels());
    seen[grid] = { ...d, nonBackground: px.nonBackground };
  }
  expect(seen[512]).toMatchObject({ stride: 1, vertices: 6 * 511 * 511 });
  expect(seen[2048]).toMatchObject({ stride: 4, vertices: 6 * 512 * 512 });
  // the same terrain and water outline on screen: the strided mesh spans the whole field
  expect(seen[512]!.nonBackground).toBeGreaterThan(0.2);
  expect(Math.abs(seen[2048]!.nonBackground - seen[512]!.nonBackground)).toBeLessThan(0.01);
  noErrors(watch);
});

test('a brush stroke adds the expected volume; outside the grid it is ignored', async ({ page, watch }) => {
  await load(page, './?demo=shallow_water');
  await openPaused(page, 'shallow_water', { preset: 'lake', grid: 64, scheme: 'volume' });
  const dx = 8 / 64;
  const before = (await page.evaluate(() => window.pantin.call('fields'))) as Fields;
  const [bx, by, r, amount] = [3.1, 4.2, 0.7, 0.15];
  await page.evaluate((a) => window.pantin.call('brush', 'water', ...a), [bx, by, r, amount]);
  const after = (await page.evaluate(() => window.pantin.call('fields'))) as Fields;
  let expected = 0;
  for (let j = 0; j < 64; j++)
    for (let i = 0; i < 64; i++) {
      const d2 = ((i + 0.5) * dx - bx) ** 2 + ((j + 0.5) * dx - by) ** 2;
      expected += amount * Math.max(0, 1 - d2 / (r * r)) * dx * dx;
    }
  const added = volume(after, dx) - volume(before, dx);
  expect(Math.abs(added / expected - 1)).toBeLessThan(1e-4);
  expect(expected).toBeGreaterThan(0.5 * Math.PI * r * r * amount * 0.9);
  // a stroke outside the grid changes nothing
  await page.evaluate(() => window.pantin.call('brush', 'water', -20, -20, 0.5, 1));
  const outside = (await page.evaluate(() => window.pantin.call('fields'))) as Fields;
  expect(outside.eta).toEqual(after.eta);
  // the mouse: Ctrl + drag over the middle of the canvas adds water where the ray hits
  const box = (await page.locator('canvas').first().boundingBox())!;
  await page.keyboard.down('Control');
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.waitForTimeout(300);
  await page.mouse.move(box.x + box.width / 2 + 20, box.y + box.height / 2, { steps: 4 });
  await page.waitForTimeout(300);
  await page.mouse.up();
  await page.keyboard.up('Control');
  const painted = (await page.evaluate(() => window.pantin.call('fields'))) as Fields;
  expect(volume(painted, dx)).toBeGreaterThan(volume(outside, dx) + 1e-3);
  noErrors(watch);
});

test('a preset link reproduces its state', async ({ page, watch }) => {
  await load(page, './?demo=shallow_water');
  await openPaused(page, 'shallow_water', {
    preset: 'dam_break',
    grid: 64,
    scheme: 'slides',
    auto_dt: false,
    dt: 0.01,
    gravity: 5,
  });
  await page.evaluate(() => window.pantin.step(30));
  const a = (await page.evaluate(() => window.pantin.call('fields'))) as Fields;
  const url = await page.evaluate(() => window.pantin.url());
  for (const p of ['preset=dam_break', 'grid=64', 'scheme=slides', 'gravity=5']) expect(url).toContain(p);
  await load(page, url);
  await page.evaluate(() => {
    window.pantin.pause();
    window.pantin.reset();
  });
  expect(await page.evaluate(() => window.pantin.params())).toMatchObject({
    preset: 'dam_break',
    grid: 64,
    scheme: 'slides',
    gravity: 5,
  });
  await page.evaluate(() => window.pantin.step(30));
  const b = (await page.evaluate(() => window.pantin.call('fields'))) as Fields;
  expect(b.eta).toEqual(a.eta);
  expect(b.v1).toEqual(a.v1);
  // the dam broke: water moved into the low side, and the volume is conserved? (slides: not exactly)
  expect(Math.max(...a.v1.map(Math.abs))).toBeGreaterThan(0.1);
  noErrors(watch);
});

test('an old link with scheme=course opens the slides scheme, says so, and shares scheme=slides', async ({
  page,
  watch,
}) => {
  // on the dam break, whose own scheme is momentum, so that the link must name the scheme
  await load(page, './?demo=shallow_water&preset=dam_break&scheme=course&grid=64');
  expect((await page.evaluate(() => window.pantin.params())).scheme).toBe('slides');
  expect((await page.evaluate(() => window.pantin.notices())).join(' ')).toMatch(/scheme=course is now scheme=slides/);
  await expect(page.locator('#pantin-notices')).toContainText('scheme=course');
  const url = await page.evaluate(() => window.pantin.url());
  expect(url).toContain('scheme=slides');
  expect(url).not.toContain('scheme=course');
  noErrors(watch);
});

test('a grid too large for the adapter falls back with a message; bad fields are refused', async ({ page, watch }) => {
  await load(page, './?demo=shallow_water');
  await openPaused(page, 'shallow_water', { grid: 64 });
  const lim = (await page.evaluate(() => window.pantin.call('limits'))) as { maxGrid: number };
  expect(lim.maxGrid).toBeGreaterThanOrEqual(2048); // WebGPU default limits allow 2048²
  const err = await page.evaluate(() =>
    window.pantin.call('loadScenario', { nx: 100000, ny: 4, dx: 1, dt: 0.1, fields: { eta: [] } }).then(
      () => '',
      (e) => String(e),
    ),
  );
  expect(err).toMatch(/nx = 100000 exceeds this adapter/);
  const bad = await page.evaluate(() =>
    window.pantin
      .call('loadScenario', { nx: 4, ny: 4, dx: 1, dt: 0.1, fields: { eta: new Array(16).fill(1), v1: [1, 2] } })
      .then(
        () => '',
        (e) => String(e),
      ),
  );
  expect(bad).toMatch(/v1 has 2 values, expected 20/);
  const neg = await page.evaluate(() => {
    try {
      window.pantin.setState({ eta: new Array(64 * 64).fill(-1) });
      return '';
    } catch (e) {
      return String(e);
    }
  });
  expect(neg).toMatch(/negative depth/);
  noErrors(watch);
});

test('open sides: a dropdown and a URL param select them (a bad value is reported); the drop’s waves take water out of an open box', async ({
  page,
  watch,
}) => {
  await load(page, './?demo=shallow_water&boundary=sponge');
  expect((await page.evaluate(() => window.pantin.params())).boundary).toBe('walls');
  expect((await page.evaluate(() => window.pantin.notices())).join(' ')).toMatch(
    /boundary=sponge is not one of walls, open/,
  );
  await expect(page.locator('[data-param="boundary"] select option')).toHaveCount(2);
  const drift: Record<string, number> = {};
  for (const boundary of ['walls', 'open']) {
    await openPaused(page, 'shallow_water', {
      preset: 'drop',
      grid: 64,
      scheme: 'volume',
      auto_dt: false,
      dt: 0.01,
      boundary,
    });
    const a = (await page.evaluate(() => window.pantin.call('fields'))) as Fields;
    await page.evaluate(() => window.pantin.step(300));
    const b = (await page.evaluate(() => window.pantin.call('fields'))) as Fields;
    drift[boundary] = volume(b, 1) / volume(a, 1) - 1;
  }
  // walls: the volume scheme keeps the volume; open: the waves that left took water with them
  expect(Math.abs(drift.walls!)).toBeLessThan(1e-5);
  expect(drift.open!).toBeLessThan(-1e-4);
  const bad = await page.evaluate(() =>
    window.pantin
      .call('loadScenario', {
        nx: 4,
        ny: 4,
        dx: 1,
        dt: 0.1,
        boundary: 'sponge',
        fields: { eta: new Array(16).fill(1) },
      })
      .then(
        () => '',
        (e) => String(e),
      ),
  );
  expect(bad).toMatch(/boundary = sponge is not walls or open/);
  noErrors(watch);
});

test('NaN in the fields pauses the demo, explains and offers a reset', async ({ page, watch }) => {
  await load(page, './?demo=shallow_water');
  await openPaused(page, 'shallow_water', { grid: 64, auto_dt: false, dt: 0.5 });
  // dt far past the CFL limit: the course of events is a blow-up
  await page.evaluate(() => window.pantin.step(200));
  await page.evaluate(() => window.pantin.call('sync'));
  await expect.poll(() => page.evaluate(() => window.pantin.exploded()), { timeout: 20_000 }).toMatch(/blew up/);
  await expect(page.locator('#pantin-explosion')).toBeVisible();
  await page.locator('#pantin-explosion button').click();
  expect(await page.evaluate(() => window.pantin.exploded())).toBeNull();
  watch.consoleErrors = watch.consoleErrors.filter((m) => !m.includes('blew up'));
  noErrors(watch);
});

// Tolerances: those of core-rs/tests/water_oracle.rs (scaled by max η and √(a·max η)).
const tolAt = (n: number) => (n <= 1 ? 1e-6 : n <= 10 ? 1e-5 : 1e-4);
for (const name of ['drop_bump', 'dam_break', 'flood_island', 'wave_open']) {
  test(`browser WGSL matches the OpenCL oracle: ${name}, every scheme, 1/10/200 steps`, async ({ page, watch }) => {
    const s = scenario(name);
    await load(page, './?demo=shallow_water');
    await openPaused(page, 'shallow_water', { grid: 64 });
    for (const scheme of ['slides', 'volume', 'momentum']) {
      await page.evaluate((sc) => window.pantin.call('loadScenario', sc), { ...s, scheme });
      let done = 0;
      for (const n of s.checkpoints as number[]) {
        await page.evaluate((k) => window.pantin.step(k), n - done);
        done = n;
        const f = (await page.evaluate(() => window.pantin.call('fields'))) as Fields;
        const dir = join(SCEN, 'golden', name, scheme, `step_${n}`);
        const eta = readNpy(join(dir, 'eta.npy')).data;
        const hmax = Math.max(...eta);
        const c = Math.sqrt(s.gravity * hmax);
        for (const [k, scale] of [
          ['eta', hmax],
          ['v1', c],
          ['v2', c],
        ] as const) {
          const ref = k === 'eta' ? eta : readNpy(join(dir, `${k}.npy`)).data;
          const got = f[k];
          expect(got.length, `${k} size`).toBe(ref.length);
          let d = 0;
          for (let q = 0; q < ref.length; q++) d = Math.max(d, Math.abs(got[q]! - ref[q]!));
          expect(d, `${name} ${scheme} step ${n} max |Δ${k}|`).toBeLessThanOrEqual(tolAt(n) * scale);
        }
      }
    }
    noErrors(watch);
  });
}

test('each preset opens with its scheme; a link that names one keeps it; old names still open', async ({
  page,
  watch,
}) => {
  await load(page, './?demo=shallow_water&preset=dam_break&grid=64');
  expect(await page.evaluate(() => window.pantin.params().scheme)).toBe('momentum');
  // the link stays short: the preset's own scheme is not written into it
  expect(await page.evaluate(() => window.pantin.url())).not.toMatch(/scheme=/);
  // choosing a preset sets its scheme
  await page.evaluate(() => window.pantin.set('preset', 'drop'));
  expect(await page.evaluate(() => window.pantin.params().scheme)).toBe('slides');
  await page.evaluate(() => window.pantin.set('preset', 'flood'));
  expect(await page.evaluate(() => window.pantin.params().scheme)).toBe('momentum');
  // the dry bed, auto dt: the front leaves the dam at x = 2 m and the volume stays to rounding;
  // the page's time is the kernels' clock once the reductions have run
  await openPaused(page, 'shallow_water', { preset: 'dry_dam_break', grid: 64 });
  expect(await page.evaluate(() => window.pantin.params().scheme)).toBe('momentum');
  const before = (await page.evaluate(() => window.pantin.call('fields'))) as Fields;
  await page.evaluate(() => window.pantin.step(60));
  const after = (await page.evaluate(() => window.pantin.call('fields'))) as Fields;
  const st = (await page.evaluate(() => window.pantin.call('stats'))) as { time: number; dtAuto: number };
  const t = await page.evaluate(() => window.pantin.time());
  expect(t).toBe(st.time);
  // 60 steps of at most the auto dt of the first one (the flow speeds up)
  expect(t).toBeGreaterThan(0.05);
  expect(t).toBeLessThan((60 * 0.4 * (8 / 64)) / Math.sqrt(9.81));
  let front = 0;
  for (let i = 0; i < after.nx; i++) if (after.eta[32 * after.nx + i]! > 1e-3) front = (i + 1) * (8 / after.nx);
  // Ritter: the front runs at 2√(a·h) = 6.3 m/s; a first-order scheme's 1 mm contour lags it
  expect(front).toBeGreaterThan(2 + 0.5 * 6.26 * t);
  expect(front).toBeLessThan(2 + 6.26 * t + 0.25);
  expect(Math.abs(volume(after, 1) / volume(before, 1) - 1)).toBeLessThan(1e-5);
  // a scheme named in the link wins over the preset's, and goes into the link
  await openPaused(page, 'shallow_water', { preset: 'dam_break', grid: 64, scheme: 'volume' });
  expect(await page.evaluate(() => window.pantin.params().scheme)).toBe('volume');
  expect(await page.evaluate(() => window.pantin.url())).toMatch(/scheme=volume/);
  await openPaused(page, 'shallow_water', { preset: 'drop', grid: 64, scheme: 'conservative' });
  expect(await page.evaluate(() => window.pantin.params().scheme)).toBe('volume');
  expect((await page.evaluate(() => window.pantin.notices())).join(' ')).toMatch(/conservative.*volume/);
  noErrors(watch);
});

// The page's analytic comparison against the native CLI's profile (the same core, another build)
// and norms computed here from the read-back fields: what the student reads is what it says.
// The bowl's depth off the centre line y = 4 m: its ground rises by 0.08·(y − 4)² under a plane.
for (const [preset, c, set, across] of [
  ['dam_break', 'stoker', 'hl=1.5,hr=0.3,x0=2.5', (h: number) => h],
  ['dry_dam_break', 'ritter', 'hl=1,x0=2', (h: number) => h],
  ['bowl', 'bowl', 'k=0.08,level=1,slope=0.05,xc=4', (h: number, y: number) => Math.max(0, h - 0.08 * (y - 4) ** 2)],
] as const) {
  test(`the ${preset} cut is compared with ${c}'s solution at the kernels' time`, async ({ page, watch }) => {
    const n = 128;
    await load(page, `./?demo=shallow_water&preset=${preset}&grid=${n}`);
    await openPaused(page, 'shallow_water', { preset, grid: n });
    await page.evaluate(() => window.pantin.step(80));
    const cmp = (await page.evaluate(() => window.pantin.call('compare'))) as {
      case: string;
      row: number;
      t: number;
      y: number;
      validUntil: number | null;
      l1: number;
      l2: number;
      linf: number;
    };
    expect(cmp.case).toBe(c);
    const st = (await page.evaluate(() => window.pantin.call('stats'))) as { time: number };
    expect(cmp.t).toBe(st.time);
    // still the solution of the endless channel (dam breaks; the bowl's holds for ever: null)
    expect(cmp.t).toBeLessThan(cmp.validUntil ?? Infinity);
    const f = (await page.evaluate(() => window.pantin.call('fields'))) as Fields;
    const cli = pantinCli([
      'shallow_water',
      'analytic',
      '--case',
      c,
      '--set',
      set,
      '--t',
      String(cmp.t),
      '--n',
      String(n),
    ]);
    const exact = cli.depth as number[];
    const dx = 8 / n;
    let l1 = 0;
    let linf = 0;
    for (let i = 0; i < n; i++) {
      const e = Math.abs(f.eta[cmp.row * n + i]! - across(exact[i]!, cmp.y));
      l1 += e * dx;
      linf = Math.max(linf, e);
    }
    expect(Math.abs(cmp.l1 - l1)).toBeLessThanOrEqual(1e-9 + 1e-6 * l1);
    expect(Math.abs(cmp.linf - linf)).toBeLessThanOrEqual(1e-9 + 1e-6 * linf);
    // the momentum scheme at 128 cells: L1 within a few percent of the depth × length
    expect(l1 / (8 * 1)).toBeLessThan(0.03);
    // and the student reads the same numbers
    await expect(page.locator('.analytic')).toContainText(`L1 = ${cmp.l1.toExponential(2)}`);
    noErrors(watch);
  });
}

/** Steps/s of the solver alone (drawing off), measured as tests/bench/shallow_water.bench.mjs does. */
async function throughput(page: Page, seconds: number): Promise<number> {
  return page.evaluate(async (seconds) => {
    const p = window.pantin;
    p.pause();
    await p.call('draw', false);
    p.rendering(false);
    await p.call('timeSteps', 4); // warm-up
    let batch = 1;
    let steps = 0;
    let secs = 0;
    while (secs < seconds) {
      const perStep = (await p.call('timeSteps', batch)) as number;
      secs += perStep * batch;
      steps += batch;
      if (perStep * batch < 0.2) batch = Math.min(batch * 2, 256);
    }
    await p.call('draw', true);
    p.rendering(true);
    return steps / secs;
  }, seconds);
}

/** Plays the preset from its start with drawing on; after `warm` s, the simulated seconds per
 * wall second over `seconds` s, the mean step, the footer's figure and the pacing's state. */
async function livePace(page: Page, warm: number, seconds: number) {
  return page.evaluate(
    async ([warm, seconds]) => {
      const p = window.pantin;
      p.reset();
      p.play();
      const sleep = (s: number) => new Promise((r) => setTimeout(r, 1000 * s));
      await sleep(warm!);
      const a = { t: p.time(), w: performance.now(), n: p.state().steps as number };
      await sleep(seconds!);
      const b = { t: p.time(), w: performance.now(), n: p.state().steps as number };
      const footer = document.querySelector('.transport .realtime')?.textContent ?? '';
      const shown = p.timings().realTime;
      p.pause();
      return {
        pace: (b.t - a.t) / ((b.w - a.w) / 1000),
        dt: (b.t - a.t) / Math.max(1, b.n - a.n),
        footer,
        shown,
        pacing: (await p.call('pacing')) as {
          source: string;
          msPerStep: number;
          probing: boolean;
          peakInFlight: number;
        },
      };
    },
    [warm, seconds],
  );
}

test('playing with drawing on, the page keeps at least half the real-time pace its throughput allows', async ({
  page,
  watch,
}) => {
  // the default preset at 64² (128² on SwiftShader takes 10× longer for the same check)
  await load(page, './?demo=shallow_water&grid=64');
  for (const source of ['timestamps', 'completions']) {
    const used = ((await page.evaluate((s) => window.pantin.call('pacing', s), source)) as { source: string }).source;
    const thr = await throughput(page, 1.5);
    const live = await livePace(page, 2, 4);
    // what the solver alone allows: throughput × dt simulated seconds per second, at most real time
    const allowed = Math.min(1, thr * live.dt);
    const msg = `${used}: ${live.pace.toFixed(3)} s/s with drawing, solver alone ${thr.toFixed(1)} steps/s × dt ${live.dt.toPrecision(3)} s`;
    expect(live.pace, msg).toBeGreaterThanOrEqual(0.5 * allowed);
    // timestamps time a step; completions do where they come apart, else the budget probes
    if (used === 'timestamps') expect(live.pacing.msPerStep, msg).toBeGreaterThan(0);
    else expect(live.pacing.probing || live.pacing.msPerStep > 0, msg).toBe(true);
    // the queue stays bounded: at most MAX_IN_FLIGHT (4) step submissions wait on the GPU
    expect(live.pacing.peakInFlight, msg).toBeLessThanOrEqual(4);
    // the footer shows the page's own figure, near what the test measured
    expect(live.footer).toMatch(/^\d+(\.\d)?\u00a0% of real time$/);
    expect(live.shown!, msg).toBeGreaterThan(0.5 * live.pace);
    expect(live.shown!, msg).toBeLessThan(2 * live.pace);
  }
  noErrors(watch);
});
