// The app shell: index, URL state, clamping, keyboard, language, errors, offline.
import { spawn } from 'node:child_process';
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import AxeBuilder from '@axe-core/playwright';
import { test, expect, load, openPaused, noErrors } from './fixtures';

const ROOT = fileURLToPath(new URL('..', import.meta.url));

test('the index lists every chapter in course order with its state', async ({ page, watch }) => {
  await load(page, './');
  const items = page.locator('#chapters > li');
  const demos = await page.evaluate(() => window.pantin.demos());
  expect(demos.length).toBeGreaterThanOrEqual(11);
  await expect(items).toHaveCount(demos.length);
  const ids = await items.evaluateAll((els) => els.map((e) => (e as HTMLElement).dataset.demo));
  expect(ids.slice(0, 4)).toEqual(['integrators', 'collisions', 'cloth', 'shallow_water']);
  const chapters = demos.map((d) => d.chapter);
  expect(chapters).toEqual([...chapters].sort((a, b) => a - b));
  // articulated bodies come between ragdolls and PD tracking (chapter 7)
  const num = Object.fromEntries(demos.map((d) => [d.id, d.chapter]));
  expect(['ragdoll', 'articulated', 'pd_tracking', 'motion_graph', 'balance', 'simbicon'].map((id) => num[id])).toEqual(
    [6, 7, 8, 9, 10, 11],
  );
  await expect(page.locator('li[data-demo=articulated] .badge')).toHaveText(/ready/i);
  await expect(page.locator('li[data-demo=integrators] .badge')).toHaveText(/ready/i);
  await expect(page.locator('li[data-demo=simbicon] .badge')).toHaveText(/ready/i);
  await expect(page.locator('li[data-demo=balance] .badge')).toHaveText(/ready/i);
  await expect(page.locator('li[data-demo=motion_graph] .badge')).toHaveText(/planned/i);
  // French
  await page.locator('[data-act=lang]').click();
  await expect(page.locator('li[data-demo=integrators] .title')).toHaveText('Intégrateurs de particules');
  expect(page.url()).toContain('lang=fr');
  // a ready chapter opens from the index
  await page.locator('li[data-demo=collisions] a.title').click();
  await page.evaluate(() => window.pantin.ready());
  await expect(page.locator('.demo-page h1')).toContainText('Collisions');
  expect(page.url()).toContain('demo=collisions');
  noErrors(watch);
});

test('moving a slider changes the URL and the state', async ({ page, watch }) => {
  await load(page, './?demo=integrators');
  await openPaused(page, 'integrators');
  const before = await page.evaluate(() => window.pantin.dt());
  // drive the real lil-gui control: type into the number box of the damping slider
  const c = page.locator('[data-param=c] input').first();
  await c.fill('0.5');
  await c.press('Enter');
  await expect.poll(() => page.url()).toContain('c=0.5');
  expect((await page.evaluate(() => window.pantin.params())).c).toBe(0.5);
  // the state follows: with damping the energy after 200 steps is lower than without
  const e1 = await page.evaluate(() => {
    window.pantin.step(200);
    return Array.from(window.pantin.state().energy as Float64Array);
  });
  await page.evaluate(() => window.pantin.set('c', 0));
  await expect.poll(() => page.url()).not.toContain('c=');
  const e0 = await page.evaluate(() => {
    window.pantin.reset();
    window.pantin.step(200);
    return Array.from(window.pantin.state().energy as Float64Array);
  });
  expect(e1[4]!).toBeLessThan(0.9 * e0[4]!);
  expect(before).toBe(0.02);
  // a link restores the demo exactly
  await page.evaluate(() => window.pantin.set('dt', 0.0123456789));
  const url = page.url();
  await load(page, url);
  expect(await page.evaluate(() => window.pantin.dt())).toBe(0.0123456789);
  noErrors(watch);
});

test('out-of-range URL values are clamped, with a visible notice', async ({ page, watch }) => {
  await load(page, './?demo=integrators&dt=99&k=-5&system=banana&x0=abc');
  const p = await page.evaluate(() => window.pantin.params());
  expect(p.dt).toBe(1.5);
  expect(p.k).toBe(0.1);
  expect(p.system).toBe('spring');
  expect(p.x0).toBe(1);
  const notices = await page.evaluate(() => window.pantin.notices());
  expect(notices.join('\n')).toMatch(/dt=99 is outside/);
  expect(notices.join('\n')).toMatch(/clamped to 0.1/);
  expect(notices.join('\n')).toMatch(/banana/);
  await expect(page.locator('#pantin-notices')).toContainText('clamped');
  // the clamped values are what the URL now says
  expect(page.url()).toContain('dt=1.5');
  noErrors(watch);
});

test('keyboard: space plays/pauses, s steps, r resets', async ({ page, watch }) => {
  await load(page, './?demo=collisions');
  await openPaused(page, 'collisions');
  await page.locator('#pantin-canvas').click();
  expect(await page.evaluate(() => window.pantin.playing())).toBe(false);
  await page.keyboard.press('s');
  await page.keyboard.press('s');
  expect(await page.evaluate(() => window.pantin.timings().steps)).toBe(2);
  await page.keyboard.press(' ');
  expect(await page.evaluate(() => window.pantin.playing())).toBe(true);
  await page.keyboard.press(' ');
  await page.keyboard.press('r');
  expect(await page.evaluate(() => window.pantin.time())).toBe(0);
  noErrors(watch);
});

test('without WebGPU the page says what to do', async ({ page }) => {
  await page.addInitScript(() => {
    Object.defineProperty(Navigator.prototype, 'gpu', { get: () => undefined, configurable: true });
  });
  await page.goto('./?demo=integrators');
  await expect(page.locator('#no-webgpu')).toBeVisible();
  await expect(page.locator('#no-webgpu')).toContainText('enable-unsafe-webgpu');
  await expect(page.locator('#no-webgpu')).toContainText('Chrome');
});

test('the built site works from a plain static server and makes no request outside localhost', async ({
  page,
  watch,
}) => {
  await load(page, './');
  const ready = (await page.evaluate(() => window.pantin.demos())).filter((d) => d.status === 'ready').map((d) => d.id);
  expect(ready.length).toBeGreaterThanOrEqual(2);
  for (const id of ready) {
    await page.evaluate((id) => window.pantin.open(id), id);
    await page.waitForTimeout(500);
  }
  // KaTeX fonts and the WASM module are served locally
  expect(await page.evaluate(() => document.querySelectorAll('.katex').length)).toBeGreaterThan(3);
  expect(watch.externalRequests).toEqual([]);
  noErrors(watch);
});

test('every chapter runs under the site’s Content-Security-Policy, from the page and from npm run preview', async ({
  page,
  watch,
}) => {
  // violations are collected from the first script on
  await page.addInitScript(() => {
    const w = window as unknown as { cspViolations: string[] };
    w.cspViolations = [];
    document.addEventListener('securitypolicyviolation', (e) =>
      w.cspViolations.push(`${e.violatedDirective}: ${e.blockedURI || e.sample}`),
    );
  });
  const violations = () => page.evaluate(() => (window as unknown as { cspViolations: string[] }).cspViolations);
  const openAll = async () => {
    const ready = (await page.evaluate(() => window.pantin.demos()))
      .filter((d) => d.status === 'ready')
      .map((d) => d.id);
    expect(ready.length).toBeGreaterThanOrEqual(2);
    for (const id of ready) {
      await page.evaluate((id) => window.pantin.open(id), id);
      await page.evaluate(() => window.pantin.step(5));
      await page.waitForTimeout(300);
    }
  };
  // 1. the built page's own <meta>, from a plain static server that sends no header
  await load(page, './');
  const meta = await page.evaluate(
    () => document.querySelector('meta[http-equiv="Content-Security-Policy"]')?.getAttribute('content') ?? '',
  );
  expect(meta).toContain("script-src 'self' 'wasm-unsafe-eval'");
  expect(meta).toContain("connect-src 'self'");
  // scripts: the site's own and WebAssembly, no inline script, no eval
  expect(meta.match(/script-src[^;]*/)![0].replace("'wasm-unsafe-eval'", '')).not.toContain('unsafe');
  await openAll();
  // an inline script is refused: the policy is in force, not only written
  await page.evaluate(() => {
    const s = document.createElement('script');
    s.textContent = 'window.inlineRan = true';
    document.body.appendChild(s);
  });
  expect(await page.evaluate(() => (window as unknown as { inlineRan?: boolean }).inlineRan)).toBeUndefined();
  const refused = await violations();
  expect(refused.length, refused.join('; ')).toBe(1);
  expect(refused[0]).toContain('script-src');
  // 2. `npm run preview` (scripts/serve.mjs --dist) sends the policy as a header too
  const port = 43000 + (process.pid % 1000);
  const server = spawn('node', ['scripts/serve.mjs', '--dist'], {
    cwd: ROOT,
    env: { ...process.env, PORT: String(port) },
  });
  try {
    const base = `http://127.0.0.1:${port}/`;
    let res: Response | null = null;
    for (let i = 0; i < 50 && !res; i++)
      res = await fetch(base).catch(() => new Promise<null>((r) => setTimeout(() => r(null), 100)));
    expect(res?.headers.get('content-security-policy')).toContain("frame-ancestors 'self'");
    const wasmUrl = await page.evaluate(() =>
      performance
        .getEntriesByType('resource')
        .map((e) => e.name)
        .find((n) => n.endsWith('.wasm')),
    );
    const wasm = await fetch(new URL(new URL(wasmUrl!).pathname, base));
    expect(wasm.headers.get('content-type')).toBe('application/wasm');
    expect((await fetch(`${base}../../etc/passwd`)).status).not.toBe(200);
    await load(page, base);
    await openAll();
    expect(await violations()).toEqual([]);
  } finally {
    server.kill();
  }
  noErrors({ ...watch, consoleErrors: watch.consoleErrors.filter((m) => !m.includes('Content Security Policy')) });
});

test('after a first visit the site works offline, and a new build replaces the cache', async ({
  page,
  context,
  watch,
}) => {
  await load(page, './');
  const info = (await page.evaluate(() => window.pantin.offline())) as {
    version: string;
    cache: string;
    assets: number;
  };
  // every file of the build: scripts, styles, WASM, KaTeX fonts and the motion library
  const built = readdirSync(join(ROOT, process.env.PANTIN_DIST ?? 'dist'), {
    recursive: true,
    withFileTypes: true,
  }).filter((d) => d.isFile() && d.name !== 'sw.js').length;
  expect(info.assets).toBe(built);
  expect(info.cache).toBe(`pantin-${info.version}`);
  await context.setOffline(true);
  try {
    // chapters never opened before, straight from the cache: the page, its code, the WASM, a clip
    for (const url of ['./?demo=simbicon', './?demo=mocap&clip=run']) {
      await load(page, url);
      expect(await page.evaluate(() => window.pantin.step(20))).toBe(20);
      expect(await page.evaluate(() => window.pantin.time())).toBeGreaterThan(0);
    }
    expect(await page.evaluate(() => window.pantin.params().clip)).toBe('run');
    await page.reload();
    await page.waitForFunction(() => typeof window.pantin !== 'undefined');
    await page.evaluate(() => window.pantin.ready());
    expect(await page.evaluate(() => window.pantin.current())).toBe('mocap');
  } finally {
    await context.setOffline(false);
  }
  // the cache is named by the build's contents; a new worker (here the same build under another
  // script URL, which the browser installs as a new worker) deletes the caches of other builds
  const names = await page.evaluate(async () => {
    await caches.open('pantin-0123456789abcdef');
    const reg = await navigator.serviceWorker.register('./sw.js?again=1');
    const w = reg.installing ?? reg.waiting;
    if (w) await new Promise<void>((r) => w.addEventListener('statechange', () => w.state === 'activated' && r()));
    return caches.keys();
  });
  expect(names).not.toContain('pantin-0123456789abcdef');
  expect(names).toContain(info.cache);
  noErrors(watch);
});

/** A seeded generator (mulberry32): the same links every run, another set with PANTIN_FUZZ_SEED. */
function rng(seed: number) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** Hostile and odd query values: huge, tiny, non-finite, other numerals, markup, long, empty. */
const HOSTILE = [
  '1e308',
  '-1e400',
  '1e-320',
  'NaN',
  'Infinity',
  '-Infinity',
  '0x10',
  ' 3 ',
  '1,5',
  '３',
  '١٢',
  '½',
  '-0',
  '',
  '1e',
  '--1',
  'true',
  'yes',
  'on',
  '2',
  '<script>alert(1)</script>',
  '%00',
  '\u0000',
  '😀',
  'é',
  'walk\n',
  'x'.repeat(20_000),
  '9'.repeat(400),
  '__proto__',
  'constructor',
  'toString',
  '[object Object]',
];

test('hostile links are clamped or refused with short notices, never thrown, in every chapter', async ({
  page,
  watch,
}) => {
  const seed = Number(process.env.PANTIN_FUZZ_SEED ?? 20261220);
  const rounds = Number(process.env.PANTIN_FUZZ_ROUNDS ?? 2);
  const rand = rng(seed);
  const pick = <T>(xs: T[]) => xs[Math.floor(rand() * xs.length)]!;
  await load(page, './');
  const ready = (await page.evaluate(() => window.pantin.demos())).filter((d) => d.status === 'ready').map((d) => d.id);
  for (let round = 0; round < rounds; round++)
    for (const id of ready) {
      await openPaused(page, id);
      const specs = (await page.evaluate(() => window.pantin.paramSpecs())) as {
        key: string;
        kind: string;
        min?: number;
        max?: number;
        options?: { value: string }[];
        resets?: boolean;
      }[];
      const q = new URLSearchParams({ demo: id });
      for (let i = 0; i < 8; i++) {
        const s = pick(specs);
        const v = rand() < 0.6 ? pick(HOSTILE) : String((rand() - 0.5) * 10 ** Math.floor(rand() * 12));
        q.append(s.key, v);
      }
      q.append(pick(['__proto__', 'x'.repeat(5000), 'é', 'demo2']), pick(HOSTILE));
      const url = `./?${q.toString()}`;
      await load(page, url);
      const what = `${id}, seed ${seed}, round ${round}: ${url.slice(0, 300)}`;
      expect(await page.evaluate(() => window.pantin.current()), what).toBe(id);
      const values = (await page.evaluate(() => window.pantin.params())) as Record<string, unknown>;
      for (const s of specs) {
        const v = values[s.key];
        if (s.kind === 'bool') expect(typeof v, `${what}: ${s.key}`).toBe('boolean');
        else if (s.kind === 'enum')
          expect(
            s.options!.map((o) => o.value),
            `${what}: ${s.key}`,
          ).toContain(v);
        else {
          expect(Number.isFinite(v), `${what}: ${s.key} = ${String(v)}`).toBe(true);
          expect(v as number, `${what}: ${s.key}`).toBeGreaterThanOrEqual(s.min!);
          expect(v as number, `${what}: ${s.key}`).toBeLessThanOrEqual(s.max!);
        }
      }
      const notices = (await page.evaluate(() => window.pantin.notices())) as string[];
      for (const n of notices) expect(n.length, `${what}: ${n.slice(0, 80)}`).toBeLessThan(300);
      expect(await page.evaluate(() => window.pantin.errors()), what).toEqual([]);
      // and the same values through the API, on the parameters that do not rebuild the scene
      for (const s of specs.filter((s) => !s.resets).slice(0, 6)) {
        const applied = await page.evaluate(([k, v]) => window.pantin.set(k!, v!), [s.key, pick(HOSTILE)]);
        expect(applied === undefined || applied === null, `${what}: set ${s.key}`).toBe(false);
      }
      // it steps, or (extreme but valid values: dt at its largest) pauses itself and says why
      const [n, why] = await page.evaluate(() => [window.pantin.step(2), window.pantin.exploded()] as const);
      if (n !== 2) expect(why, `${what}: stepped ${n} of 2 without a reason`).toBeTruthy();
    }
  noErrors(watch);
});

/** A seeded mutation of BVH text, and what it did (for the failure message). `line` is the
 * 1-based line of a number made bad, when that is what it did: the message must name it. */
function mutateBvh(text: string, rand: () => number): { text: string; what: string; line?: number } {
  const lines = text.split('\n');
  const at = (n: number) => Math.floor(rand() * n);
  const frame0 = lines.findIndex((l) => l.startsWith('Frame Time')) + 1;
  switch (at(10)) {
    case 0: {
      const cut = at(text.length);
      return { text: text.slice(0, cut), what: `cut at byte ${cut}` };
    }
    case 1: {
      // a bad number in a frame: the message must name the line
      const k = frame0 + at(lines.length - frame0 - 1);
      const vals = lines[k]!.trim().split(/\s+/);
      vals[at(vals.length)] = ['NaN', '1e309', '1.5x', '-', '0x10', '∞'][at(6)]!;
      lines[k] = vals.join(' ');
      return { text: lines.join('\n'), what: `bad number on line ${k + 1}`, line: k + 1 };
    }
    case 2: {
      const k = at(frame0);
      lines.splice(k, 1);
      return { text: lines.join('\n'), what: `line ${k + 1} of the hierarchy deleted` };
    }
    case 3: {
      const k = at(lines.length);
      lines.splice(k, 0, lines[k] ?? '');
      return { text: lines.join('\n'), what: `line ${k + 1} doubled` };
    }
    case 4: {
      const k = at(text.length);
      const junk = ['\0\0\0', '\u{1F600}', '{', '}', 'JOINT', '\r', '\uFFFD'.repeat(50)][at(7)]!;
      return { text: text.slice(0, k) + junk + text.slice(k), what: `junk at byte ${k}` };
    }
    case 5: {
      const v = ['0', '-3', '1e12', 'many', '99999999999999999999'][at(5)]!;
      return { text: text.replace(/^Frames:.*$/m, `Frames: ${v}`), what: `Frames: ${v}` };
    }
    case 6: {
      const v = ['0', '-0.03', 'NaN', '1e-300', ''][at(5)]!;
      return { text: text.replace(/^Frame Time:.*$/m, `Frame Time: ${v}`), what: `Frame Time: ${v}` };
    }
    case 7: {
      // a skeleton thousands of joints deep (a recursive reader would overflow its stack)
      const depth = 3000;
      const open = Array.from(
        { length: depth },
        (_, i) => `JOINT j${i}\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n`,
      );
      const body = `HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n${open.join('')}${'}\n'.repeat(depth)}}\nMOTION\nFrames: 1\nFrame Time: 0.03\n${'0 '.repeat(6 + 3 * depth)}\n`;
      return { text: body, what: `${depth} joints deep` };
    }
    case 8:
      return { text: ['', ' ', '\n\n', '{"frames": []}', 'MOTION\nFrames: 1'][at(5)]!, what: 'not a BVH at all' };
    default: {
      const bytes = Array.from({ length: 2000 }, () => String.fromCharCode(at(256))).join('');
      return { text: bytes, what: 'random bytes' };
    }
  }
}

test('files dropped on the canvas are loaded or refused with a message, in every chapter that takes one', async ({
  page,
  watch,
}) => {
  const seed = Number(process.env.PANTIN_FUZZ_SEED ?? 20261220);
  const rounds = Number(process.env.PANTIN_FUZZ_DROPS ?? 6);
  test.setTimeout(60_000 + rounds * 30_000);
  const rand = rng(seed);
  const good = readFileSync(
    join(process.env.PANTIN_SHARED ?? join(ROOT, '..', 'shared'), 'data', 'mocap', 'games105_run_forward.bvh'),
    'utf8',
  );
  await load(page, './');
  const ready = (await page.evaluate(() => window.pantin.demos())).filter((d) => d.status === 'ready').map((d) => d.id);
  const takers: string[] = [];
  for (const id of ready) {
    await openPaused(page, id);
    if ((await page.locator('input[type=file]').count()) === 0) continue;
    takers.push(id);
    for (let i = 0; i < rounds; i++) {
      const m = mutateBvh(good, rand);
      const name = `fuzz-${i}.bvh`;
      const what = `${id}, seed ${seed}, drop ${i}: ${m.what}`;
      await page.evaluate(
        ([text, name]) => {
          const dt = new DataTransfer();
          dt.items.add(new File([text!], name!, { type: 'text/plain' }));
          const canvas = document.querySelector('#pantin-canvas')!;
          canvas.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
        },
        [m.text, name],
      );
      // handled either way: the page names the file (the clip now shown, or why it was refused)
      await expect(page.locator('body'), what).toContainText(name, { timeout: 20_000 });
      await expect(page.locator('progress:not([hidden])'), what).toHaveCount(0, { timeout: 20_000 });
      if (m.line !== undefined) await expect(page.locator('body'), what).toContainText(`line ${m.line}`);
      expect(watch.pageErrors, what).toEqual([]);
      expect(await page.evaluate(() => window.pantin.errors()), what).toEqual([]);
      // and the chapter still steps (or has paused itself and says why)
      const [n, why] = await page.evaluate(() => [window.pantin.step(3), window.pantin.exploded()] as const);
      if (n !== 3) expect(why, `${what}: stepped ${n} of 3 without a reason`).toBeTruthy();
    }
  }
  expect(takers.length, 'chapters with a file input').toBeGreaterThanOrEqual(3);
  noErrors(watch);
});

test('the index and every chapter pass axe-core in both languages; the view answers the keyboard', async ({
  page,
  watch,
}) => {
  await load(page, './');
  const ready = (await page.evaluate(() => window.pantin.demos())).filter((d) => d.status === 'ready').map((d) => d.id);
  const found: string[] = [];
  for (const lang of ['en', 'fr'] as const) {
    await page.evaluate((l) => window.pantin.lang(l), lang);
    for (const id of [null, ...ready]) {
      if (id) await page.evaluate((id) => window.pantin.open(id), id);
      else await page.evaluate(() => window.pantin.index());
      await page.evaluate(() => window.pantin.ready());
      await page.waitForTimeout(300);
      const r = await new AxeBuilder({ page }).analyze();
      for (const v of r.violations)
        found.push(
          `${lang} ${id ?? 'index'}: ${v.impact} ${v.id} (${v.nodes.map((n) => n.target.join(' ')).join('; ')})`,
        );
    }
  }
  // none at all, the moderate ones included (landmarks, regions)
  expect(found).toEqual([]);
  // the canvas: a text alternative kept current, orbit and zoom from the keyboard
  await page.evaluate(() => window.pantin.lang('en'));
  await load(page, './?demo=simbicon');
  await openPaused(page, 'simbicon');
  await page.evaluate(() => window.pantin.step(5000));
  await page.waitForFunction(() =>
    (document.querySelector('#pantin-canvas')?.getAttribute('aria-label') ?? '').includes('t = 0.50 s'),
  );
  const label = await page.locator('#pantin-canvas').getAttribute('aria-label');
  expect(label).toContain('SIMBICON walking.');
  expect(label).toContain('in state ');
  expect(label).toContain('(Pause)');
  expect(label).toContain('arrows orbit');
  // paused: the picture changes only by the camera (simbicon's follows the walker, which stands still)
  await page.locator('#pantin-canvas').focus();
  const before = await page.screenshot({ clip: { x: 0, y: 60, width: 600, height: 600 } });
  await page.keyboard.press('ArrowLeft');
  await page.keyboard.press('ArrowLeft');
  await page.keyboard.press('-');
  await page.waitForTimeout(600);
  const after = await page.screenshot({ clip: { x: 0, y: 60, width: 600, height: 600 } });
  expect(before.equals(after)).toBe(false);
  noErrors(watch);
});

test('soak: every chapter plays, then rounds of switching leave the heap, WASM and GPU buffers flat', async ({
  page,
  watch,
}) => {
  // short in npm test; PANTIN_SOAK_SECONDS=60 PANTIN_SOAK_ROUNDS=50 for the long run
  const seconds = Number(process.env.PANTIN_SOAK_SECONDS ?? 2);
  const rounds = Number(process.env.PANTIN_SOAK_ROUNDS ?? 3);
  test.setTimeout(120_000 + 30_000 * rounds + 20_000 * seconds);
  const cdp = await page.context().newCDPSession(page);
  /** After a forced garbage collection: JS heap (bytes), WASM memory (bytes), live GPU buffers. */
  const measure = async () => {
    await cdp.send('HeapProfiler.collectGarbage');
    await page.waitForTimeout(200); // finalizers run after the collection
    await cdp.send('HeapProfiler.collectGarbage');
    const heap = (await cdp.send('Runtime.getHeapUsage')).usedSize;
    const m = (await page.evaluate(() => window.pantin.memory())) as { wasmBytes: number; gpuBuffers: number };
    return { heap, ...m };
  };
  await load(page, './');
  const ready = (await page.evaluate(() => window.pantin.demos())).filter((d) => d.status === 'ready').map((d) => d.id);
  const visit = async (id: string, play: number) => {
    await page.evaluate((id) => window.pantin.open(id), id);
    await page.evaluate(() => window.pantin.play());
    await page.waitForTimeout(play);
    expect(await page.evaluate(() => window.pantin.errors()), id).toEqual([]);
  };
  // play each chapter, then one round of switching: the warm-up (caches, pipelines, WASM growth)
  for (const id of ready) await visit(id, 1000 * seconds);
  for (const id of ready) await visit(id, 200);
  const base = await measure();
  const levels = [base];
  for (let r = 0; r < rounds; r++) {
    for (const id of ready) await visit(id, 200);
    levels.push(await measure());
  }
  const last = levels[levels.length - 1]!;
  const mb = (x: number) => (x / 2 ** 20).toFixed(1);
  console.log(
    `soak: ${ready.length} chapters, ${rounds} rounds: heap ${levels.map((l) => mb(l.heap)).join(' → ')} MB, ` +
      `WASM ${levels.map((l) => mb(l.wasmBytes)).join(' → ')} MB, GPU buffers ${levels.map((l) => l.gpuBuffers).join(' → ')}`,
  );
  expect(last.heap - base.heap, 'JS heap growth after the warm-up').toBeLessThan(4 * 2 ** 20);
  expect(last.wasmBytes - base.wasmBytes, 'WASM memory growth after the warm-up').toBeLessThanOrEqual(8 * 2 ** 20);
  expect(last.gpuBuffers - base.gpuBuffers, 'live GPU buffers after the warm-up').toBeLessThanOrEqual(8);
  noErrors(watch);
});

test('a lost GPU device gives one banner, and restart carries every chapter on from its state', async ({
  page,
  watch,
}) => {
  test.setTimeout(240_000);
  await load(page, './');
  const ready = (await page.evaluate(() => window.pantin.demos())).filter((d) => d.status === 'ready').map((d) => d.id);
  const time = () => page.evaluate(() => window.pantin.time());
  const pixels = () => page.evaluate(() => window.pantin.pixels());
  for (const id of ready) {
    await page.evaluate((id) => window.pantin.open(id), id);
    await page.evaluate(() => window.pantin.play());
    // past the first second: the water has been read back once
    await page.waitForFunction(() => window.pantin.time() > 0.05 && performance.now() > 0, null, { timeout: 30_000 });
    await page.waitForTimeout(1500);
    const before = await pixels();
    await page.evaluate(() => window.pantin.loseGpu());
    const banner = page.locator('#pantin-gpu-lost');
    await expect(banner, id).toBeVisible();
    await expect(banner, id).toContainText('GPU device was lost (destroyed)');
    const lost = await page.evaluate(() => window.pantin.gpuLost());
    expect(lost?.reason, id).toBe('destroyed');
    // the loop issues no GPU work: the simulation waits where it was, and says so
    const tLost = await time();
    await page.waitForTimeout(400);
    expect(await time(), `${id}: time while lost`).toBe(tLost);
    expect(await page.evaluate(() => window.pantin.step(3)), `${id}: steps while lost`).toBe(0);
    expect(await page.locator('#pantin-canvas').getAttribute('aria-label'), id).toContain('GPU device was lost');
    await expect(page.locator('.banner'), `${id}: one banner`).toHaveCount(1);
    await banner.locator('button.restart').click();
    await page.waitForFunction(() => window.pantin.gpuLost() === null, null, { timeout: 30_000 });
    await expect(page.locator('.banner'), `${id}: no banner after the restart`).toHaveCount(0);
    const tBack = await time();
    // WASM chapters carry on exactly where they were; the water from its last read-back (≤ 1 s
    // of real time older), never from the preset's start
    if (id === 'shallow_water') expect(tBack, `${id}: restored time`).toBeGreaterThan(0);
    else expect(tBack, `${id}: restored time`).toBeGreaterThanOrEqual(tLost);
    await page.waitForFunction((t0) => window.pantin.time() > t0, tBack, { timeout: 30_000 });
    // and the canvas draws again, much as it did before
    const after = await pixels();
    expect(after.distinctColors, `${id}: colours after the restart`).toBeGreaterThan(1);
    expect(after.nonBackground, `${id}: drawn share after the restart`).toBeGreaterThan(0.5 * before.nonBackground);
  }
  expect(watch.pageErrors, 'page errors').toEqual([]);
  // the losses themselves are logged (one line each), nothing else
  expect(watch.consoleErrors.filter((e) => !e.includes('GPU device was lost (destroyed)'))).toEqual([]);
  expect(watch.consoleErrors.length).toBe(ready.length);
});

test('identical errors collapse into one banner with a count', async ({ page, watch }) => {
  await load(page, './?demo=collisions');
  await page.evaluate(() => {
    for (let i = 0; i < 5; i++)
      setTimeout(() => {
        throw new Error('the same failure');
      }, 0);
    setTimeout(() => {
      throw new Error('another failure');
    }, 0);
  });
  const same = page.locator('.banner-error', { hasText: 'the same failure' });
  await expect(same).toHaveCount(1);
  await expect(same.locator('.count')).toHaveText('×5');
  await expect(page.locator('.banner-error', { hasText: 'another failure' })).toHaveCount(1);
  expect((await page.evaluate(() => window.pantin.errors())).length).toBe(6);
  expect(watch.pageErrors.length).toBe(6);
  // and the same notice twice (a value past a slider's end, twice) is one notice, counted
  const key = await page.evaluate(() => window.pantin.paramSpecs().find((p) => p.kind === 'float' && !p.resets)!.key);
  await page.evaluate((k) => [window.pantin.set(k, 1e30), window.pantin.set(k, 1e30)], key);
  const clamped = page.locator('#pantin-notices .notice', { hasText: '1e+30' });
  await expect(clamped).toHaveCount(1);
  await expect(clamped).toContainText('(×2)');
});

test('uncaught errors and GPU validation errors show a banner and go to console.error', async ({ page, watch }) => {
  await load(page, './?demo=collisions');
  await page.evaluate(() =>
    setTimeout(() => {
      throw new Error('boom from a test');
    }, 0),
  );
  await expect(page.locator('.banner-error').first()).toContainText('boom from a test');
  await page.evaluate(() => window.pantin.selfTest('gpu-validation'));
  await expect(page.locator('.banner-error', { hasText: 'GPU validation' })).toBeVisible();
  const errs = await page.evaluate(() => window.pantin.errors());
  expect(errs.some((e) => e.includes('boom from a test'))).toBe(true);
  expect(errs.some((e) => e.startsWith('GPU validation'))).toBe(true);
  expect(watch.consoleErrors.some((e) => e.includes('boom from a test'))).toBe(true);
  expect(watch.consoleErrors.some((e) => e.includes('GPU validation'))).toBe(true);
});

test('switching the language keeps the simulation state', async ({ page, watch }) => {
  await load(page, './?demo=integrators');
  await openPaused(page, 'integrators', { dt: 0.01 });
  const before = await page.evaluate(() => {
    window.pantin.step(123);
    return Array.from(window.pantin.state().x as Float64Array);
  });
  await page.locator('[data-act=lang]').click();
  await page.evaluate(() => window.pantin.ready());
  await expect(page.locator('.demo-page h1')).toContainText('Intégrateurs');
  const after = await page.evaluate(() => ({
    x: Array.from(window.pantin.state().x as Float64Array),
    playing: window.pantin.playing(),
    dt: window.pantin.dt(),
  }));
  expect(after.x).toEqual(before);
  expect(after.playing).toBe(false);
  expect(after.dt).toBe(0.01);
  noErrors(watch);
});

test('the transport bar shows the share of real time the simulation keeps, in both languages', async ({
  page,
  watch,
}) => {
  await load(page, './?demo=integrators');
  const rt = page.locator('.transport .realtime');
  // paused: no figure
  await page.evaluate(() => window.pantin.pause());
  await expect(rt).toHaveText('');
  // playing: the page's own figure, near the simulated seconds per wall second the test measures
  const pct = (s: string) => Number(/^([\d.]+)\u00a0% /.exec(s)?.[1] ?? NaN);
  const measure = async () =>
    page.evaluate(async () => {
      const p = window.pantin;
      p.play();
      await new Promise((r) => setTimeout(r, 1500)); // the figure spans the last two seconds
      const a = { t: p.time(), w: performance.now() };
      await new Promise((r) => setTimeout(r, 2000));
      const pace = (p.time() - a.t) / ((performance.now() - a.w) / 1000);
      return { pace, shown: p.timings().realTime, text: document.querySelector('.transport .realtime')!.textContent! };
    });
  const m = await measure();
  expect(m.text).toMatch(/^\d+(\.\d)?\u00a0% of real time$/);
  expect(pct(m.text) / 100).toBeCloseTo(m.shown!, 1);
  // a mass on a spring at 0.02 s steps costs nothing: real time, within the frames' jitter
  expect(m.pace).toBeGreaterThan(0.8);
  expect(m.shown!).toBeGreaterThan(0.8 * m.pace);
  expect(m.shown!).toBeLessThan(1.25 * m.pace);
  // half speed: half of real time
  await page.locator('[data-act=speed]').selectOption('0.5');
  const half = await measure();
  expect(half.shown!).toBeGreaterThan(0.4);
  expect(half.shown!).toBeLessThan(0.6);
  // French
  await page.locator('[data-act=lang]').click();
  await page.evaluate(() => window.pantin.ready());
  await expect(rt).toHaveText(/^\d+(\.\d)?\u00a0% du temps réel$/, { timeout: 5000 });
  noErrors(watch);
});
