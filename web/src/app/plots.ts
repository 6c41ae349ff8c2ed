// Plots with uPlot: time series (rolling window), phase portraits (xy, uPlot mode 2) and
// static curves (e.g. a stability sweep) with an optional vertical marker.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import { tr } from './i18n';
import { linRange, logRange } from './plot-ranges';
import type { Plot, PlotSpec } from './types';

class TimePlot implements Plot {
  private xs: number[] = [];
  private ys: number[][];
  private dirty = false;
  private markerX: number | null = null;
  private staticData: number[][] | null = null;
  private xyData: [number[], number[]][] | null = null;

  constructor(
    private spec: PlotSpec,
    private u: uPlot,
  ) {
    this.ys = spec.series.map(() => []);
  }

  push(x: number, ys: number[]): void {
    const w = this.spec.window ?? 2000;
    this.xs.push(x);
    ys.forEach((y, i) => this.ys[i]?.push(Number.isFinite(y) ? y : NaN));
    if (this.xs.length > w) {
      const cut = this.xs.length - w;
      this.xs.splice(0, cut);
      for (const s of this.ys) s.splice(0, cut);
    }
    this.dirty = true;
  }

  set(data: number[][] | [number[], number[]][]): void {
    if (this.spec.mode === 'xy') this.xyData = data as [number[], number[]][];
    else this.staticData = data as number[][];
    this.dirty = true;
  }

  setMarker(x: number | null): void {
    this.markerX = x;
    this.u.redraw(false, false);
  }

  marker(): number | null {
    return this.markerX;
  }

  clear(): void {
    this.xs = [];
    this.ys = this.spec.series.map(() => []);
    this.xyData = this.spec.mode === 'xy' ? this.spec.series.map(() => [[], []]) : null;
    this.staticData = null;
    this.dirty = true;
  }

  flush(): void {
    if (!this.dirty) return;
    this.dirty = false;
    if (this.spec.mode === 'time') {
      this.u.setData([this.xs, ...this.ys] as uPlot.AlignedData);
    } else if (this.spec.mode === 'static') {
      if (this.staticData) this.u.setData(this.staticData as uPlot.AlignedData);
    } else if (this.xyData) {
      // uPlot mode 2: data[0] is null, then one [xs, ys] per series.
      this.u.setData([null, ...this.xyData] as unknown as uPlot.AlignedData);
    }
  }
}

export class PlotHost {
  private plots: { plot: TimePlot; u: uPlot; el: HTMLElement }[] = [];
  private ro: ResizeObserver;

  constructor(private root: HTMLElement) {
    this.ro = new ResizeObserver(() => this.resize());
    this.ro.observe(root);
  }

  add(spec: PlotSpec): Plot {
    const el = document.createElement('div');
    el.className = 'plot';
    const h = document.createElement('div');
    h.className = 'plot-title';
    h.textContent = tr(spec.title);
    el.appendChild(h);
    this.root.appendChild(el);
    const xy = spec.mode === 'xy';
    let self: TimePlot | null = null;
    const series: uPlot.Series[] = xy
      ? [
          {} as uPlot.Series,
          ...spec.series.map(
            (s) =>
              ({
                label: s.label,
                stroke: s.color,
                width: 1.5,
                dash: s.dash,
                paths: uPlot.paths.linear!(),
                points: { show: false },
                facets: [
                  { scale: 'x', auto: true },
                  { scale: 'y', auto: true },
                ],
              }) as unknown as uPlot.Series,
          ),
        ]
      : [
          { label: spec.xLabel },
          ...spec.series.map((s) => ({
            label: s.label,
            stroke: s.color,
            width: 1.5,
            dash: s.dash,
            points: { show: false },
            value: (_u: uPlot, v: number | null) => (v == null || !Number.isFinite(v) ? '—' : v.toPrecision(4)),
          })),
        ];
    const opts: uPlot.Options = {
      mode: xy ? 2 : 1,
      width: Math.max(200, this.root.clientWidth - 8),
      height: 170,
      series,
      legend: { show: true, live: !xy },
      cursor: { show: !xy, drag: { x: false, y: false } },
      scales: {
        x: spec.logX
          ? { time: false, auto: true, distr: 3, log: 10, range: logRange }
          : { time: false, auto: true, range: linRange },
        y: spec.logY ? { auto: true, distr: 3, log: 10, range: logRange } : { auto: true, range: linRange },
      },
      axes: [
        { label: spec.xLabel, size: 36, labelSize: 16, stroke: '#9aa4b2', grid: { stroke: '#2a3140' } },
        {
          label: spec.yLabel,
          size: 72,
          labelSize: 16,
          stroke: '#9aa4b2',
          grid: { stroke: '#2a3140' },
          values: spec.logY ? logTickLabels : tickLabels,
        },
      ],
      hooks: {
        draw: [
          (u: uPlot) => {
            const m = self?.marker();
            if (m == null || !Number.isFinite(m)) return;
            const x = u.valToPos(m, 'x', true);
            const ctx = u.ctx;
            ctx.save();
            ctx.strokeStyle = '#f5c542';
            ctx.lineWidth = 2;
            ctx.setLineDash([6, 4]);
            ctx.beginPath();
            ctx.moveTo(x, u.bbox.top);
            ctx.lineTo(x, u.bbox.top + u.bbox.height);
            ctx.stroke();
            ctx.restore();
          },
        ],
      },
    };
    const empty = xy
      ? ([null, ...spec.series.map(() => [[], []])] as unknown as uPlot.AlignedData)
      : ([[], ...spec.series.map(() => [])] as uPlot.AlignedData);
    const u = new uPlot(opts, empty, el);
    const plot = new TimePlot(spec, u);
    self = plot;
    this.plots.push({ plot, u, el });
    return plot;
  }

  /** Push pending data to the canvases (once per displayed frame). */
  flush(): void {
    for (const p of this.plots) p.plot.flush();
  }

  resize(): void {
    const w = Math.max(200, this.root.clientWidth - 8);
    for (const p of this.plots) p.u.setSize({ width: w, height: 170 });
  }

  destroy(): void {
    this.ro.disconnect();
    for (const p of this.plots) {
      p.u.destroy();
      p.el.remove();
    }
    this.plots = [];
  }
}

/** Log-axis tick labels: 0.01…1000 written out, smaller or larger as 1e-7; with many ticks only
 * the powers of ten are labelled (uPlot's own formatter rounds tiny values to "0"). */
export function logTickLabels(_u: uPlot | null, splits: number[]): string[] {
  const many = splits.length > 6;
  return splits.map((v) => {
    if (!(v > 0) || !Number.isFinite(v)) return '';
    const e = Math.floor(Math.log10(v) + 1e-9);
    const m = v / 10 ** e;
    if (many && Math.abs(m - 1) > 1e-6) return '';
    return e >= -2 && e < 4 ? String(Number(v.toPrecision(2))) : `${Number(m.toPrecision(2))}e${e}`;
  });
}

/** Tick labels with as many digits as the tick spacing needs (tiny drifts such as 1e-8 included). */
function tickLabels(_u: uPlot, splits: number[]): string[] {
  if (splits.length < 2) return splits.map((v) => String(v));
  const step = Math.abs(splits[1]! - splits[0]!);
  const big = Math.max(...splits.map((v) => Math.abs(v)));
  if (big > 0 && (big < 1e-3 || big >= 1e6))
    return splits.map((v) => (v === 0 ? '0' : v.toExponential(Math.max(0, Math.ceil(Math.log10(big / step)) - 1))));
  const d = Math.max(0, Math.min(12, -Math.floor(Math.log10(step) + 1e-9)));
  return splits.map((v) => v.toFixed(d));
}
