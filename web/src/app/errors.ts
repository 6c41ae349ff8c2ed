// One visible place for every error (after webgpu-samples' fail()): a banner that also goes
// to console.error, the no-WebGPU page, and the device-lost message with a reload button.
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

/** Show an error banner and log it. */
export function showError(msg: string, opts: { reload?: boolean } = {}): void {
  recorded.push(msg);
  console.error(`[pantin] ${msg}`);
  const b = document.createElement('div');
  b.className = 'banner banner-error';
  b.setAttribute('role', 'alert');
  const span = document.createElement('span');
  span.textContent = `${t('error')}: ${msg}`;
  b.appendChild(span);
  if (opts.reload) {
    const r = document.createElement('button');
    r.textContent = t('reload');
    r.onclick = () => location.reload();
    b.appendChild(r);
  }
  const x = document.createElement('button');
  x.textContent = '×';
  x.title = t('dismiss');
  x.onclick = () => b.remove();
  b.appendChild(x);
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

export function deviceLost(msg: string): void {
  showError(`${t('deviceLost')}: ${msg}`, { reload: true });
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
