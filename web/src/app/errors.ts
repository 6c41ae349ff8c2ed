// One visible place for every error (after webgpu-samples' fail()): a banner that also goes
// to console.error, the no-WebGPU page, and the device-lost message with a reload button.
import type { GpuLoss } from '../gpu';
import { t } from './i18n';

const recorded: string[] = [];

export function errors(): string[] {
  return [...recorded];
}

function bannerHost(): HTMLElement {
  let host = document.getElementById('pantin-banners');
  if (!host) {
    host = document.createElement('div');
    host.id = 'pantin-banners';
    document.body.appendChild(host);
  }
  return host;
}

/** The count shown on a banner that stands for several identical errors. */
function setCount(b: HTMLElement, n: number): void {
  b.dataset.count = String(n);
  const c = b.querySelector('.count') as HTMLElement;
  c.textContent = n > 1 ? `×${n}` : '';
}

function banner(text: string, key: string): { b: HTMLElement; fresh: boolean } {
  // identical errors collapse into one banner with a count (a flood of the same failure, frame
  // after frame, says no more than the first)
  for (const old of bannerHost().querySelectorAll<HTMLElement>('.banner')) {
    if (old.dataset.key === key) {
      setCount(old, Number(old.dataset.count ?? '1') + 1);
      return { b: old, fresh: false };
    }
  }
  const b = document.createElement('div');
  b.className = 'banner banner-error';
  b.dataset.key = key;
  b.setAttribute('role', 'alert');
  const span = document.createElement('span');
  span.textContent = text;
  const count = document.createElement('b');
  count.className = 'count';
  b.append(span, count);
  setCount(b, 1);
  return { b, fresh: true };
}

function dismissButton(b: HTMLElement): HTMLButtonElement {
  const x = document.createElement('button');
  x.textContent = '×';
  x.title = t('dismiss');
  x.setAttribute('aria-label', t('dismiss'));
  x.onclick = () => b.remove();
  return x;
}

/** Show an error banner (one per distinct message, with a count) and log it. */
export function showError(msg: string, opts: { reload?: boolean } = {}): void {
  recorded.push(msg);
  console.error(`[pantin] ${msg}`);
  const { b, fresh } = banner(`${t('error')}: ${msg}`, `error:${msg}`);
  if (!fresh) return;
  if (opts.reload) {
    const r = document.createElement('button');
    r.textContent = t('reload');
    r.onclick = () => location.reload();
    b.appendChild(r);
  }
  b.appendChild(dismissButton(b));
  bannerHost().appendChild(b);
}

export function installGlobalHandlers(): void {
  window.addEventListener('error', (e) => {
    showError(e.message || String(e.error));
  });
  window.addEventListener('unhandledrejection', (e) => {
    const r = e.reason as unknown;
    showError(r instanceof Error ? r.message : String(r));
  });
}

/** How a device loss reads in the banner and in errors(). */
export function lossText(loss: GpuLoss): string {
  return `${t('deviceLost')} (${loss.reason}): ${loss.message}`;
}

/**
 * The one banner of a device loss: what was lost and why (the loss's reason and message), and
 * "restart" (`onRestart`; without one, "reload"). A second loss before the restart counts on the
 * same banner. Returns a function that removes it.
 */
export function deviceLost(loss: GpuLoss, onRestart?: () => void): () => void {
  const text = lossText(loss);
  recorded.push(text);
  console.error(`[pantin] ${text}`);
  const { b, fresh } = banner(`${text.replace(/\.+$/, '')}. ${onRestart ? t('gpuLostWhat') : ''}`, 'gpu-lost');
  if (fresh) {
    b.id = 'pantin-gpu-lost';
    const r = document.createElement('button');
    r.className = 'restart';
    r.textContent = onRestart ? t('restartGpu') : t('reload');
    r.onclick = () => {
      r.disabled = true;
      if (onRestart) onRestart();
      else location.reload();
    };
    b.append(r, dismissButton(b));
    bannerHost().appendChild(b);
  }
  return () => b.remove();
}

/** The page shown instead of a blank canvas when WebGPU is missing. */
export function noWebGPUPage(root: HTMLElement, reason: string): void {
  recorded.push(`no WebGPU: ${reason}`);
  console.error(`[pantin] no WebGPU: ${reason}`);
  root.innerHTML = '';
  const div = document.createElement('div');
  div.className = 'nowebgpu';
  div.id = 'no-webgpu';
  div.innerHTML = `
    <h1>${t('noWebGPU')}</h1>
    <p class="reason"></p>
    <h2>What works / Ce qui marche</h2>
    <ul>
      <li><b>Chrome or Edge ≥ 113</b> on Windows, macOS, ChromeOS and Android: WebGPU is on by default.</li>
      <li><b>Chrome on Linux</b>: open <code>chrome://flags</code>, enable <code>#enable-unsafe-webgpu</code> and <code>#enable-vulkan</code>, restart.</li>
      <li><b>Firefox ≥ 141</b> (Windows) and Firefox Nightly: <code>dom.webgpu.enabled</code> in <code>about:config</code>.</li>
      <li><b>Safari 26</b> (macOS, iOS): on by default; older Safari: Develop → Feature Flags → WebGPU.</li>
      <li><b>No GPU at all</b> (headless, CI): Chromium with
        <code>--enable-unsafe-webgpu --enable-features=Vulkan --use-vulkan=swiftshader --use-angle=swiftshader</code>
        runs everything on the CPU (slowly).</li>
    </ul>
    <p>The page must be served from <code>localhost</code> or over HTTPS (WebGPU needs a secure context).</p>
    <p>Fr : utilisez Chrome/Edge récent, ou activez WebGPU dans les options indiquées ci-dessus.</p>`;
  (div.querySelector('.reason') as HTMLElement).textContent = reason;
  root.appendChild(div);
}
