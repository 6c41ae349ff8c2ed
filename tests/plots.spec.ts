// The plots' axis ranges against uPlot's own tick splitters, in a bare page: no data range may
// make a splitter run away. (The ragdoll drift plot once died with "RangeError: Invalid array
// length": its log range started at an unaligned minimum such as 0.00096, and uPlot's log splitter
// then pushes ticks until the array overflows. Which minimum the page met depended on how the
// animation loop batched steps, so the chapter test failed only under load.)
import { createRequire } from 'node:module';
import { test, expect, noErrors } from './fixtures';
import { linRange, logRange } from '../web/src/app/plot-ranges';

const UPLOT = createRequire(import.meta.url).resolve('uplot/dist/uPlot.iife.js');

/** Data ranges [lo, hi]: the ones seen to run away with a raw log range, then a fixed pseudo-random spread. */
function cases(): [number, number][] {
  const out: [number, number][] = [
    [0.0009602082654160556, 0.12282578283147758],
    [0.09554811886595703, 593.8314140725879],
    [9.501132867652236e-11, 4.150694281451854e-9],
    [0.000986469621684366, 0.04028848886941592],
    [1e-9, 1e-9],
    [1e-40, 1e40],
  ];
  let s = 12345;
  const rnd = () => (s = (Math.imul(s, 1103515245) + 12345) >>> 0) / 2 ** 32;
  for (let i = 0; i < 600; i++) {
    const lo = 10 ** (-12 + 14 * rnd());
    out.push([lo, i % 3 === 0 ? lo * (1 + 0.01 * rnd()) : lo * 10 ** (4 * rnd())]);
  }
  for (let i = 0; i < 200; i++) {
    const mid = (rnd() - 0.5) * 10 ** (-12 + 30 * rnd());
    const span = Math.abs(mid) * 10 ** (-16 + 17 * rnd());
    out.push([mid - span / 2, mid + span / 2]);
  }
  return out;
}

test("no data range makes uPlot's tick splitters run away (log and linear axes)", async ({ page, watch }) => {
  await page.setContent('<!doctype html><div id="p" style="width:640px"></div>');
  await page.addScriptTag({ path: UPLOT });
  const r = await page.evaluate(
    async ([logSrc, linSrc, cs]) => {
      const logR = new Function(`return ${logSrc}`)();
      const linR = new Function(`return ${linSrc}`)();
      const errors: string[] = [];
      window.addEventListener('error', (e) => errors.push(String(e.error?.stack ?? e.message)));
      const U = (
        window as unknown as {
          uPlot: new (
            o: object,
            d: unknown,
            el: HTMLElement,
          ) => { setData(d: unknown): void; axes: { _splits?: number[] }[]; destroy(): void };
        }
      ).uPlot;
      const el = document.getElementById('p')!;
      const mk = (log: boolean) =>
        new U(
          {
            width: 640,
            height: 170,
            series: [{}, { stroke: 'red' }],
            scales: { x: { time: false, range: linR }, y: log ? { distr: 3, log: 10, range: logR } : { range: linR } },
          },
          [[], []],
          el,
        );
      const plots = [mk(true), mk(false)];
      let most = 0;
      let checked = 0;
      for (const [lo, hi] of cs) {
        for (const u of plots) {
          u.setData([
            [0, 1, 2],
            [lo, hi, (lo + hi) / 2],
          ]);
          await Promise.resolve(); // uPlot commits in a microtask
          most = Math.max(most, u.axes[0]!._splits?.length ?? 0, u.axes[1]!._splits?.length ?? 0);
          checked++;
          if (errors.length) return { errors, most, checked, at: [lo, hi, plots.indexOf(u) ? 'linear' : 'log'] };
        }
      }
      for (const u of plots) u.destroy();
      return { errors, most, checked, at: null };
    },
    [logRange.toString(), linRange.toString(), cases()] as const,
  );
  expect(r.errors, `uPlot errors at data range ${JSON.stringify(r.at)}`).toEqual([]);
  expect(r.checked).toBe(2 * cases().length);
  expect(r.most, 'most ticks on one axis').toBeLessThan(400);
  noErrors(watch);
});

test('log ranges end on exact powers of ten and contain the data', () => {
  for (const [lo, hi] of cases().filter(([a]) => a > 0)) {
    const [a, b] = logRange(null, lo, hi);
    expect(Number(`1e${Math.round(Math.log10(a))}`)).toBe(a);
    expect(Number(`1e${Math.round(Math.log10(b))}`)).toBe(b);
    expect(b).toBeGreaterThan(a);
    if (lo >= 1e-20 && hi <= 1e20) {
      expect(a).toBeLessThanOrEqual(lo);
      expect(b).toBeGreaterThanOrEqual(hi);
    }
  }
  expect(logRange(null, null, null)).toEqual([1e-2, 1e-1]);
  expect(logRange(null, -3, 0)).toEqual([1e-2, 1e-1]);
});
