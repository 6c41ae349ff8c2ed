// Router: ?demo=<id>&<param>=<value>...&lang=fr. No demo → the course index.
import './app/style.css';
import { initGpu, liveGpuBuffers, NoWebGPUError, type Gpu, type GpuLoss } from './gpu';
import { pixelStats, requirePage, type PantinApi } from './app/api';
import { errors, installGlobalHandlers, noWebGPUPage, showError } from './app/errors';
import { initialLang, lang, setLang, t } from './app/i18n';
import { renderIndex } from './app/index-page';
import { resolveMeta } from './app/core-params';
import { offlineInfo, registerOffline } from './app/offline';
import { wasmMemoryBytes } from './app/wasm';
import { fromQuery } from './app/params';
import { demos, findDemo, loadDemo } from './app/registry';
import { DemoPage } from './app/shell';
import type { Lang, ParamValue, ResolvedMeta } from './app/types';

installGlobalHandlers();
const root = document.getElementById('app')!;
let page: DemoPage | null = null;
let gpu: Gpu | null = null;
let readyPromise: Promise<void> = Promise.resolve();

async function getGpu(): Promise<Gpu> {
  if (!gpu) {
    const g: Gpu = await initGpu(
      (loss) => onLost(g, loss),
      (msg) => showError(`GPU validation: ${msg}`),
    );
    gpu = g;
  }
  return gpu;
}

/** One place for a device loss: the open page that draws with `g` stops and offers restart;
 * the next chapter opened asks for a new device anyway. */
function onLost(g: Gpu, loss: GpuLoss): void {
  if (gpu === g) gpu = null;
  const p = page;
  if (p && p.gpu === g) p.gpuLost(loss, () => void restartGpu(p));
  else console.warn(`[pantin] a GPU device no page uses was lost (${loss.reason}): ${loss.message}`);
}

/** "Restart" of the loss banner: a new adapter and device, and the page carries on with them. */
async function restartGpu(p: DemoPage): Promise<void> {
  try {
    const g = await getGpu();
    if (page === p) await p.restartGpu(g);
  } catch (e) {
    showError(`${t('restartFailed')}: ${e instanceof Error ? e.message : String(e)}`, { reload: true });
  }
}

function writeUrl(query: string, push: boolean): void {
  const url = `${location.pathname}?${query}`;
  if (push) history.pushState(null, '', url);
  else history.replaceState(null, '', url);
}

function showIndex(push: boolean): void {
  page?.dispose();
  page = null;
  document.title = `Pantin — ${t('course')}`;
  renderIndex(root, demos, openFromIndex);
  if (push) writeUrl(lang() === 'en' ? '' : `lang=${lang()}`, true);
}

function openFromIndex(id: string): void {
  readyPromise = openDemo(id, {}, true).then(() => undefined);
}

async function openDemo(
  id: string,
  query: URLSearchParams | Record<string, unknown>,
  push: boolean,
): Promise<{ id: string; params: Record<string, ParamValue>; notices: string[] }> {
  const found = findDemo(id);
  if (!found) {
    showIndex(false);
    showError(`unknown demo "${id}"; known: ${demos.map((d) => d.id).join(', ')}`);
    throw new Error(`unknown demo ${id}`);
  }
  let meta: ResolvedMeta;
  try {
    meta = await resolveMeta(found);
  } catch (e) {
    showError(e instanceof Error ? e.message : String(e));
    throw e;
  }
  const { values, notices } = fromQuery(meta.params, query);
  page?.dispose();
  page = null;
  document.title = `Pantin — ${meta.title[lang()]}`;
  const mod = meta.status === 'ready' ? await loadDemo(id) : null;
  if (!mod) {
    renderIndex(root, demos, openFromIndex, id);
    return { id, params: values, notices };
  }
  let g: Gpu;
  try {
    g = await getGpu();
  } catch (e) {
    noWebGPUPage(root, e instanceof NoWebGPUError ? e.reason : String(e));
    throw e;
  }
  const p = new DemoPage(root, meta, values, g, mod, () => writeUrl(p.query(), false));
  page = p;
  await p.mount(notices);
  writeUrl(p.query(), push);
  return { id, params: { ...values }, notices };
}

function route(push: boolean): Promise<void> {
  const q = new URLSearchParams(location.search);
  const id = q.get('demo');
  if (!id) {
    showIndex(push);
    return Promise.resolve();
  }
  return openDemo(id, q, push).then(
    () => undefined,
    (e: unknown) => {
      if (!(e instanceof NoWebGPUError)) console.error(e);
    },
  );
}

const api: PantinApi = {
  version: __PANTIN_VERSION__,
  ready: () => readyPromise,
  demos: () =>
    demos.map((d) => ({ id: d.id, chapter: d.chapter, title: d.title[lang()], status: d.status, slides: d.slides })),
  open: (id, params = {}) => {
    const r = openDemo(id, params, true);
    readyPromise = r.then(() => undefined);
    return r;
  },
  index: () => showIndex(true),
  current: () => page?.meta.id ?? null,
  params: () => ({ ...requirePage(page).params }),
  paramSpecs: () => structuredClone(requirePage(page).meta.params),
  set: (k, v) => requirePage(page).setParam(k, v),
  play: () => requirePage(page).setPlaying(true),
  pause: () => requirePage(page).setPlaying(false),
  playing: () => requirePage(page).playing,
  step: (n = 1) => requirePage(page).stepN(n),
  reset: () => requirePage(page).reset(),
  time: () => requirePage(page).demo.time(),
  dt: () => requirePage(page).demo.dt(),
  state: () => requirePage(page).demo.getState(),
  setState: (s) => requirePage(page).demo.setState(s),
  timings: () => requirePage(page).timings(),
  call: async (name, ...args) => {
    const a = requirePage(page).demo.actions?.[name];
    if (!a) throw new Error(`demo ${page?.meta.id} has no action "${name}"`);
    return await a(...args);
  },
  actions: () => Object.keys(requirePage(page).demo.actions ?? {}),
  rendering: (on?: boolean) => {
    const p = requirePage(page);
    if (on !== undefined) p.rendering = on;
    return p.rendering;
  },
  pixels: () => {
    const p = requirePage(page);
    if (p.lost) return Promise.reject(new Error('pantin.pixels(): the GPU device was lost; restart first'));
    if (!p.rendering)
      return Promise.reject(new Error('pantin.pixels(): rendering is off; call pantin.rendering(true) first'));
    return pixelStats(p);
  },
  errors,
  loseGpu: async () => {
    const g = requirePage(page).gpu;
    g.device.destroy();
    await g.device.lost;
  },
  restartGpu: async () => {
    const p = requirePage(page);
    if (!p.lost) throw new Error('pantin.restartGpu(): the GPU device was not lost');
    await restartGpu(p);
    if (p.lost) throw new Error('pantin.restartGpu(): the restart failed (see errors())');
  },
  gpuLost: () => (page?.lost ? { ...page.lost } : null),
  notices: () => [...(page?.notices ?? [])],
  exploded: () => page?.exploded ?? null,
  offline: offlineInfo,
  memory: () => ({ wasmBytes: wasmMemoryBytes(), gpuBuffers: liveGpuBuffers() }),
  lang: (l?: Lang) => {
    if (l && l !== lang()) {
      setLang(l);
      const q = new URLSearchParams(location.search);
      if (l === 'en') q.delete('lang');
      else q.set('lang', l);
      writeUrl(q.toString(), false);
      // The page is rebuilt in the new language; the simulation state, the transport and the
      // camera carry over (plots restart from the current state).
      const snap = page ? { state: page.demo.getState(), playing: page.playing, cam: page.cameraPose() } : null;
      readyPromise = route(false).then(() => {
        if (!snap || !page) return;
        const raw = snap.state.raw;
        if (raw !== undefined && typeof raw !== 'number') page.demo.setState({ raw });
        page.setCameraPose(snap.cam);
        page.setPlaying(snap.playing);
      });
    }
    return lang();
  },
  url: () => location.href,
  selfTest: async (kind) => {
    if (kind !== 'gpu-validation') throw new Error(`unknown self-test ${String(kind)}`);
    const g = await getGpu();
    // MAP_READ may only be combined with COPY_DST: this buffer is invalid, outside any error
    // scope, so the device raises 'uncapturederror', which must reach the banner.
    g.device.createBuffer({
      size: 16,
      usage: GPUBufferUsage.MAP_READ | GPUBufferUsage.STORAGE,
      label: 'self-test: invalid usage',
    });
    await g.device.queue.onSubmittedWorkDone();
  },
};
window.pantin = api;
void registerOffline();

setLang(initialLang(new URLSearchParams(location.search)));
document.documentElement.lang = lang();
window.addEventListener('popstate', () => {
  readyPromise = route(false);
});
readyPromise = route(false);
