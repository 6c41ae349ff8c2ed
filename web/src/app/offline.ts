// The offline cache: in a built site the page registers the service worker that the build writes
// (dist/sw.js, from web/sw.js): after the first visit every file of the build is cached, and the
// site keeps working with the network off. The dev server has none (import.meta.env.PROD).

/** What the active worker caches: its build's version, cache name and number of files. */
export interface OfflineInfo {
  version: string;
  cache: string;
  assets: number;
}

let registration: Promise<ServiceWorkerRegistration | null> | null = null;

/** Registers the worker once (built site only); a failure is reported, never thrown. */
export function registerOffline(): Promise<ServiceWorkerRegistration | null> {
  registration ??=
    import.meta.env.PROD && 'serviceWorker' in navigator
      ? navigator.serviceWorker.register('./sw.js').catch((e: unknown) => {
          console.warn(`[pantin] no offline cache: ${e instanceof Error ? e.message : String(e)}`);
          return null;
        })
      : Promise.resolve(null);
  return registration;
}

/** Resolves once a worker controls the site's cache, with what it caches (null: none here). */
export async function offlineInfo(): Promise<OfflineInfo | null> {
  if (!(await registerOffline())) return null;
  const reg = await navigator.serviceWorker.ready;
  const worker = reg.active;
  if (!worker) return null;
  return new Promise((resolve) => {
    const onMessage = (e: MessageEvent) => {
      const d = e.data as Partial<OfflineInfo> | null;
      if (!d || typeof d.version !== 'string') return;
      navigator.serviceWorker.removeEventListener('message', onMessage);
      resolve(d as OfflineInfo);
    };
    navigator.serviceWorker.addEventListener('message', onMessage);
    worker.postMessage('pantin-version');
  });
}
