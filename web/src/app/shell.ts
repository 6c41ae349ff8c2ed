// The demo page: canvas, transport bar, parameter panel, plots, readouts and the slide.
// It owns the fixed-step loop: simulated time advances in steps of demo.dt(), decoupled from
// the display rate (accumulator), with a per-frame time budget so the tab never freezes, and it
// shows how much of real time the simulation keeps ("x % of real time" in the transport bar).
import type { Gpu, GpuLoss } from '../gpu';
import { Renderer } from '../gpu';
import { deviceLost } from './errors';
import { renderMath } from './formulas';
import { lang, t, tr } from './i18n';
import { ParamPanel } from './panel';
import { coerce, followDefaults, toQuery } from './params';
import { PlotHost } from './plots';
import type { DemoContext, DemoInstance, DemoModule, ParamValue, ParamValues, ResolvedMeta, Text } from './types';

export interface Timings {
  /** Mean wall time of one fixed step over the last frames (ms). */
  stepMs: number;
  /** Mean wall time of a displayed frame's simulation part (ms). */
  simMsPerFrame: number;
  /** Mean wall time between displayed frames (ms). */
  frameMs: number;
  /** Fixed steps taken since open/reset. */
  steps: number;
  /** Steps dropped because the frame budget was exceeded (the simulation then runs slower than real time). */
  droppedSteps: number;
  /** Simulated seconds per wall-clock second over the last two seconds of play (the transport
   * bar's "x % of real time"); null while paused and until 0.75 s of play. */
  realTime: number | null;
}

const FRAME_BUDGET_MS = 25;
/** The canvas's text alternative is rewritten at most this often (ms). */
const DESCRIBE_MS = 1000;
/** The real-time figure is measured over the last REAL_TIME_WINDOW_MS of play, once it spans at
 * least REAL_TIME_MIN_MS (a GPU demo submits its steps in bursts a few frames long). */
const REAL_TIME_WINDOW_MS = 2000;
const REAL_TIME_MIN_MS = 750;

export class DemoPage {
  demo!: DemoInstance;
  renderer!: Renderer;
  playing = true;
  speed = 1;
  /** Draw frames (off during benchmarks, so that a CPU WebGPU such as SwiftShader spends its time on the simulation). */
  rendering = true;
  private acc = 0;
  private last = 0;
  private raf = 0;
  private plots!: PlotHost;
  private panel!: ParamPanel;
  private stepMsAvg = 0;
  private simMsAvg = 0;
  private frameMsAvg = 16;
  private steps = 0;
  private dropped = 0;
  /** (wall ms, simulated s) of the frames of the last REAL_TIME_WINDOW_MS of play. */
  private rtSamples: [number, number][] = [];
  private explosion: HTMLElement | null = null;
  private noticeEl!: HTMLElement;
  private playBtn!: HTMLButtonElement;
  private clock!: HTMLElement;
  private perf!: HTMLElement;
  private realTimeEl!: HTMLElement;
  private canvas!: HTMLCanvasElement;
  private describedAt = 0;
  readonly notices: string[] = [];
  exploded: string | null = null;
  private keyHandler = (e: KeyboardEvent) => this.onKey(e);
  private disposed = false;
  private crashed = false;
  /** The device loss this page waits to restart from (the loop issues no GPU work meanwhile). */
  lost: GpuLoss | null = null;
  private removeLossBanner: (() => void) | null = null;
  private ctx!: DemoContext;

  constructor(
    private root: HTMLElement,
    readonly meta: ResolvedMeta,
    readonly params: ParamValues,
    private gpuNow: Gpu,
    private mod: DemoModule,
    private onUrl: () => void,
  ) {}

  async mount(initialNotices: string[]): Promise<void> {
    const m = this.meta;
    this.root.innerHTML = '';
    const page = el('div', 'demo-page');
    page.innerHTML = `
      <header class="bar">
        <a class="back" href="./">${t('index')}</a>
        <h1><span class="chap">${t('chapter')} ${m.chapter}</span> ${tr(m.title)}</h1>
        <span class="spacer"></span>
        <button class="link" data-act="link">${t('copyLink')}</button>
        <button class="lang" data-act="lang">${lang() === 'en' ? 'FR' : 'EN'}</button>
      </header>
      <main class="body">
        <div class="stage">
          <canvas id="pantin-canvas" tabindex="0" role="img"></canvas>
          <div class="notices" id="pantin-notices"></div>
          <div class="transport">
            <button data-act="play" title="space"></button>
            <button data-act="step" title="s">${t('step')}</button>
            <button data-act="reset" title="r">${t('reset')}</button>
            <label>${t('speed')} <select data-act="speed">
              <option value="0.1">0.1×</option><option value="0.25">0.25×</option><option value="0.5">0.5×</option>
              <option value="1" selected>1×</option><option value="2">2×</option><option value="4">4×</option></select></label>
            <span class="clock"></span>
            <span class="perf" title="${t('stepMsHelp')}"></span>
            <span class="realtime" title="${t('realTimeHelp')}"></span>
            <span class="keys">${t('keys')}</span>
          </div>
        </div>
        <aside class="side">
          <div class="panel"></div>
          <div class="plots"></div>
          <div class="info"></div>
          <details class="slide" open><summary>${t('explanation')} <small>(${t('slides')} ${m.slides})</small></summary>
            <div class="explanation"></div></details>
        </aside>
      </main>`;
    this.root.appendChild(page);
    const canvas = page.querySelector('canvas') as HTMLCanvasElement;
    this.canvas = canvas;
    this.noticeEl = page.querySelector('.notices') as HTMLElement;
    this.playBtn = page.querySelector('[data-act=play]') as HTMLButtonElement;
    this.clock = page.querySelector('.clock') as HTMLElement;
    this.perf = page.querySelector('.perf') as HTMLElement;
    this.realTimeEl = page.querySelector('.realtime') as HTMLElement;
    (page.querySelector('.explanation') as HTMLElement).innerHTML = m.explanation ? renderMath(tr(m.explanation)) : '';
    page.querySelector('[data-act=play]')!.addEventListener('click', () => this.setPlaying(!this.playing));
    page.querySelector('[data-act=step]')!.addEventListener('click', () => this.stepN(1));
    page.querySelector('[data-act=reset]')!.addEventListener('click', () => this.reset());
    page.querySelector('[data-act=speed]')!.addEventListener('change', (e) => {
      this.speed = Number((e.target as HTMLSelectElement).value);
    });
    page.querySelector('[data-act=link]')!.addEventListener('click', () => {
      void navigator.clipboard?.writeText(location.href).then(
        () => this.notice(t('copied')),
        () => this.notice(location.href),
      );
    });
    page.querySelector('[data-act=lang]')!.addEventListener('click', () => {
      window.pantin.lang(lang() === 'en' ? 'fr' : 'en');
    });
    window.addEventListener('keydown', this.keyHandler);

    this.renderer = new Renderer(this.gpuNow, canvas);
    this.plots = new PlotHost(page.querySelector('.plots') as HTMLElement);
    this.panel = new ParamPanel(
      page.querySelector('.panel') as HTMLElement,
      m.params,
      this.params,
      (k, v) => this.setParam(k, v),
      t('parameters'),
    );
    const info = page.querySelector('.info') as HTMLElement;
    this.ctx = {
      gpu: this.gpuNow,
      renderer: this.renderer,
      canvas,
      params: this.params,
      lang,
      addPlot: (spec) => this.plots.add(spec),
      info,
      explode: (reason, title) => this.explode(reason, title),
      notice: (msg) => this.notice(tr(msg)),
    };
    this.demo = await this.mod.create(this.ctx);
    this.describeCanvas();
    this.notices.push(...initialNotices);
    if (initialNotices.length) this.notice(`${t('clamped')}: ${initialNotices.join('; ')}`);
    this.updatePlayButton();
    this.last = performance.now();
    this.raf = requestAnimationFrame((now) => this.loop(now));
  }

  private onKey(e: KeyboardEvent): void {
    const tag = (e.target as HTMLElement | null)?.tagName;
    if (tag === 'INPUT' || tag === 'SELECT' || tag === 'TEXTAREA') return;
    if (e.key === ' ') {
      e.preventDefault();
      this.setPlaying(!this.playing);
    } else if (e.key === 's') this.stepN(1);
    else if (e.key === 'r') this.reset();
  }

  setPlaying(p: boolean): void {
    if (p && this.exploded) return; // reset first
    this.playing = p;
    this.acc = 0;
    this.rtSamples = [];
    this.updatePlayButton();
  }

  private updatePlayButton(): void {
    this.playBtn.textContent = this.playing ? `‖ ${t('pause')}` : `▶ ${t('play')}`;
  }

  /** The GPU this page draws with (and, in a GPU chapter, simulates on). */
  get gpu(): Gpu {
    return this.gpuNow;
  }

  /**
   * The page's device was lost: the loop stops issuing GPU work (no steps, no frames: the
   * simulation waits where it was), and one banner says why and offers `restart`.
   */
  gpuLost(loss: GpuLoss, restart: () => void): void {
    this.lost = loss;
    this.removeLossBanner = deviceLost(loss, restart);
    this.describeCanvas();
  }

  /**
   * Carries on after a loss on `gpu`'s new device: the renderer makes its resources again, the
   * demo its own (DemoInstance.gpuRestored: a GPU solver's fields from its last read-back), and
   * the loop resumes where the simulation was.
   */
  async restartGpu(gpu: Gpu): Promise<void> {
    this.gpuNow = gpu;
    this.ctx.gpu = gpu;
    this.renderer.restart(gpu);
    await this.demo.gpuRestored?.(gpu);
    this.lost = null;
    this.removeLossBanner?.();
    this.removeLossBanner = null;
    this.acc = 0;
    this.rtSamples = [];
    this.last = performance.now();
    this.demo.frame();
    this.describeCanvas();
  }

  /** Advance exactly n fixed steps (transport "step" button and the automation API). */
  stepN(n: number): number {
    if (this.exploded || this.lost) return 0;
    const t0 = performance.now();
    this.demo.step(n);
    const ms = performance.now() - t0;
    this.steps += n;
    if (n > 0) this.stepMsAvg = ms / n;
    this.demo.frame();
    return n;
  }

  reset(): void {
    if (this.lost) return; // restart first: a reset builds on the GPU
    this.demo.reset();
    this.steps = 0;
    this.dropped = 0;
    this.acc = 0;
    this.rtSamples = [];
    this.exploded = null;
    this.explosion?.remove();
    this.explosion = null;
    this.demo.frame();
  }

  /** Set a parameter as the slider would: validated, clamped (with a notice), URL updated. */
  setParam(key: string, raw: unknown): ParamValue {
    const spec = this.meta.params.find((p) => p.key === key);
    if (!spec) throw new Error(`unknown parameter ${key} for demo ${this.meta.id}`);
    const c = coerce(spec, raw);
    if (c.notice) this.notice(c.notice, true);
    this.params[key] = c.value;
    // parameters whose default follows this one (a preset's scheme) take it first
    const follow = followDefaults(this.meta.params, this.params, key);
    this.panel.sync();
    for (const k of follow) this.demo.paramChanged(k, this.params[k]!);
    this.demo.paramChanged(key, c.value);
    this.onUrl();
    return c.value;
  }

  notice(msg: string, record = false): void {
    if (record) this.notices.push(msg);
    // the same notice again (a slider dragged past its end) counts on the one shown
    const same = [...this.noticeEl.children].find((c) => (c as HTMLElement).dataset.msg === msg) as
      HTMLElement | undefined;
    const n = same ?? el('div', 'notice');
    if (same) {
      const count = Number(same.dataset.count ?? '1') + 1;
      same.dataset.count = String(count);
      same.textContent = `${msg} (×${count})`;
      clearTimeout(Number(same.dataset.timer));
    } else {
      n.dataset.msg = msg;
      n.textContent = msg;
      n.setAttribute('role', 'status');
      this.noticeEl.appendChild(n);
    }
    n.dataset.timer = String(setTimeout(() => n.remove(), 9000));
  }

  explode(reason: Text, title?: Text): void {
    if (this.exploded) return;
    this.exploded = tr(reason);
    this.playing = false;
    this.updatePlayButton();
    console.warn(`[pantin] ${this.meta.id}: ${this.exploded}`);
    const box = el('div', 'explosion');
    box.id = 'pantin-explosion';
    box.setAttribute('role', 'alert');
    const h = el('b');
    h.textContent = title ? tr(title) : t('exploded');
    const p = el('p');
    p.textContent = this.exploded;
    const b = el('button');
    b.textContent = t('resetNow');
    b.onclick = () => this.reset();
    box.append(h, p, b);
    this.root.querySelector('.stage')!.appendChild(box);
    this.explosion = box;
  }

  cameraPose(): { target: [number, number, number]; distance: number; yaw: number; pitch: number } {
    const c = this.renderer.camera;
    return { target: [...c.target] as [number, number, number], distance: c.distance, yaw: c.yaw, pitch: c.pitch };
  }

  setCameraPose(p: { target: [number, number, number]; distance: number; yaw: number; pitch: number }): void {
    const c = this.renderer.camera;
    c.target = [...p.target];
    c.distance = p.distance;
    c.yaw = p.yaw;
    c.pitch = p.pitch;
  }

  timings(): Timings {
    return {
      stepMs: this.stepMsAvg,
      simMsPerFrame: this.simMsAvg,
      frameMs: this.frameMsAvg,
      steps: this.steps,
      droppedSteps: this.dropped,
      realTime: this.realTime(),
    };
  }

  /** Simulated seconds per wall-clock second over the last seconds of play, or null. */
  private realTime(): number | null {
    const a = this.rtSamples[0];
    const b = this.rtSamples[this.rtSamples.length - 1];
    if (!a || !b || b[0] - a[0] < REAL_TIME_MIN_MS) return null;
    return (b[1] - a[1]) / ((b[0] - a[0]) / 1000);
  }

  /** Records this frame's simulated time for the real-time figure (play only). */
  private sampleRealTime(now: number): void {
    if (!this.playing || this.exploded) {
      this.rtSamples = [];
      return;
    }
    const t = this.demo.time();
    // back before the window began: the demo started again (a rebuild); a clock corrected by a
    // little (a GPU demo's time read back) keeps the window
    if (this.rtSamples.length && t < this.rtSamples[0]![1]) this.rtSamples = [];
    this.rtSamples.push([now, t]);
    // keep the newest sample at least a window old as the start: slow frames still span a window
    while (this.rtSamples.length > 2 && now - this.rtSamples[1]![0] >= REAL_TIME_WINDOW_MS) this.rtSamples.shift();
  }

  private showRealTime(): void {
    const r = this.realTime();
    if (r === null) {
      this.realTimeEl.textContent = '';
      return;
    }
    const pct = 100 * r;
    this.realTimeEl.textContent = `${pct < 9.95 ? pct.toFixed(1) : pct.toFixed(0)}\u00a0% ${t('ofRealTime')}`;
    // slower than the speed asked for: the steps real time needs do not fit in the frames
    this.realTimeEl.classList.toggle('slow', r < 0.9 * this.speed);
  }

  /** The canvas's text alternative: the chapter, what its scene shows now, the time, a pause. */
  describeCanvas(now = performance.now()): void {
    this.describedAt = now;
    const what = this.demo.describe ? ` ${tr(this.demo.describe())}` : '';
    const paused = this.lost
      ? ` (${t('pause')}) ${t('deviceLost')}.`
      : this.exploded
        ? ` (${t('pause')}) ${this.exploded}`
        : this.playing
          ? ''
          : ` (${t('pause')})`;
    this.canvas.setAttribute(
      'aria-label',
      `${tr(this.meta.title)}.${what} t = ${this.demo.time().toFixed(2)} s.${paused} ${t('canvasKeys')}`,
    );
  }

  query(): string {
    return toQuery(this.meta.id, this.meta.params, this.params, lang());
  }

  private loop(now: number): void {
    if (this.disposed) return;
    if (this.lost) {
      // no GPU work until the restart; the wall clock does not pile up steps meanwhile
      this.last = now;
      this.raf = requestAnimationFrame((t2) => this.loop(t2));
      return;
    }
    // A frame makes up for at most four mean frame intervals (at least 0.25 s): after a hidden
    // tab the simulation does not try to catch up in one burst, while a page whose frames are
    // slow or come in bursts (drawing on a CPU WebGPU) still asks for the steps of real time.
    const frameMs = Math.max(0, Math.min(now - this.last, Math.max(250, 4 * this.frameMsAvg)));
    const wall = frameMs / 1000;
    this.frameMsAvg = 0.9 * this.frameMsAvg + 0.1 * frameMs;
    this.last = now;
    try {
      if (this.playing && !this.exploded) {
        const dt = this.demo.dt();
        if (dt > 0 && Number.isFinite(dt)) {
          this.acc += wall * this.speed;
          let n = Math.floor(this.acc / dt);
          // Budget: never spend more than FRAME_BUDGET_MS simulating in one frame, nor more steps
          // than the demo can take now (a GPU demo: what its GPU finishes in a frame).
          const cpuN = Math.max(1, Math.floor(FRAME_BUDGET_MS / Math.max(1e-4, this.stepMsAvg)));
          const maxN = Math.min(cpuN, this.demo.stepBudget?.(frameMs) ?? Infinity);
          if (n > maxN) {
            this.dropped += n - maxN;
            n = maxN;
            this.acc = 0;
          } else this.acc -= n * dt;
          if (n > 0) {
            const t0 = performance.now();
            this.demo.step(n);
            const ms = performance.now() - t0;
            this.steps += n;
            this.stepMsAvg = 0.8 * this.stepMsAvg + 0.2 * (ms / n);
            this.simMsAvg = 0.9 * this.simMsAvg + 0.1 * ms;
          }
        } else this.acc = 0; // no step known now: ask again next frame
      }
      this.sampleRealTime(now);
      this.demo.frame();
      this.plots.flush();
      if (this.rendering) {
        this.renderer.beginFrame();
        this.demo.render();
        this.renderer.endFrame();
      }
      this.clock.textContent = `t = ${this.demo.time().toFixed(3)} s`;
      if (now - this.describedAt > DESCRIBE_MS) this.describeCanvas(now);
      this.perf.textContent = `${t('stepMs')} ${this.stepMsAvg.toFixed(3)} ms`;
      this.showRealTime();
    } catch (e) {
      // Stop the loop (no flood of identical errors); the global handler shows the banner.
      this.playing = false;
      this.updatePlayButton();
      this.crashed = true;
      throw e;
    } finally {
      if (!this.crashed) this.raf = requestAnimationFrame((t2) => this.loop(t2));
    }
  }

  dispose(): void {
    this.disposed = true;
    cancelAnimationFrame(this.raf);
    this.removeLossBanner?.();
    window.removeEventListener('keydown', this.keyHandler);
    this.demo?.dispose();
    this.plots?.destroy();
    this.panel?.destroy();
    this.renderer?.destroy();
  }
}

function el(tag: string, cls?: string): HTMLElement {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  return e;
}
