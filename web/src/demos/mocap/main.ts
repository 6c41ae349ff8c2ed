// Chapter 5: motion capture. BVH parsing, forward kinematics and slerp sampling run in the
// Rust core (MocapClipJs, WASM); local files are parsed in a worker (parse.worker.ts) with
// progress. This file plays the clip, draws it as capsules, and handles load / export.
import type { DemoContext, DemoInstance, DemoState, ParamValue } from '../../app/types';
import { bvhPicker, loadFailure } from '../../app/bvh-file';
import { library, libraryClip } from '../../app/motions';
import { coreModule, loadCore } from '../../app/wasm';
import type { MocapClipJs } from '../../pkg/pantin_core.js';
import type { WorkerReply, WorkerRequest } from './parse.worker';

type Core = Awaited<ReturnType<typeof loadCore>>;

interface ClipInfo {
  name: string;
  source: string;
  licence: string;
}

const DT = 1 / 60;
const TRAIL = 240;
const BONE: [number, number, number, number] = [0.85, 0.78, 0.62, 1];
const AXES: [number, number, number, number][] = [
  [1, 0.3, 0.3, 1],
  [0.3, 1, 0.3, 1],
  [0.35, 0.55, 1, 1],
];

/** Building a clip from a worker's parts: at most about this long between two animation frames
 * (ms), the time checked after every piece of work, */
const BUILD_SLICE_MS = 8;
/** … the frames built this many at a time (~0.5 ms), */
const BUILD_STEP_FRAMES = 128;
/** … after copying the values into the core (and checking them) this many at a time (1 MB, ~1 ms). */
const BUILD_COPY_VALUES = 1 << 17;

export async function create(ctx: DemoContext): Promise<DemoInstance> {
  const core: Core = await loadCore();
  const P = ctx.params;
  const num = (k: string) => Number(P[k]);

  let clip: MocapClipJs | null = null;
  let info: ClipInfo = { name: '', source: '', licence: '' };
  let t = 0;
  let lastError = '';
  let loading = '';
  /** Counts local loads: a load that a newer one overtook drops its result. */
  let loadSeq = 0;
  let trails: number[][] = [];
  let world: Float32Array = new Float32Array(0);

  // ---- the panel: source, file picker, scrubber, export -----------------------------------
  const box = document.createElement('div');
  box.className = 'mocap-panel';
  box.innerHTML = `
    <div><b data-k="name"></b> <span data-k="meta"></span></div>
    <div data-k="source" class="small"></div>
    <div data-k="status"></div>
    <div><input type="range" data-k="scrub" min="0" max="1" step="1" value="0" style="width:100%"></div>
    <div><span data-k="time"></span></div>
    <div data-k="picker"></div>
    <div><span data-k="rangeLabel"></span> <input type="number" data-k="from" min="0" value="0" style="width:6em"> – <input type="number" data-k="to" min="1" value="1" style="width:6em">
      <button data-k="exportRange"></button> <button data-k="exportAll"></button></div>
    <div data-k="warnings" class="small warn"></div>`;
  ctx.info.appendChild(box);
  const el = <T extends HTMLElement>(k: string) => box.querySelector(`[data-k="${k}"]`) as T;
  const fr = () => ctx.lang() === 'fr';
  const scrub = el<HTMLInputElement>('scrub');
  const picker = bvhPicker(ctx.canvas, ctx.lang, (f, name) => void loadFile(f, name));
  el('picker').replaceWith(picker.element);
  const progress = picker.progress;

  function labels() {
    picker.labels();
    el('rangeLabel').textContent = fr() ? 'Images' : 'Frames';
    el('exportRange').textContent = fr() ? 'Exporter la sélection' : 'Export selection';
    el('exportAll').textContent = fr() ? 'Exporter le clip' : 'Export clip';
  }

  /** What the core detected for the current clip. */
  let detected = { unit: 'm', up: 'Y' };
  function applyUnits() {
    if (!clip) return;
    const u = String(P.unit);
    const up = String(P.up);
    clip.set_units(u === 'auto' ? detected.unit : u, up === 'auto' ? detected.up : up);
  }

  function describe() {
    const f = fr();
    if (!clip) {
      el('name').textContent = f ? 'aucun clip' : 'no clip';
      return;
    }
    el('name').textContent = info.name;
    el('meta').textContent =
      `${clip.joint_count()} ${f ? 'articulations' : 'joints'}, ${clip.frames()} ${f ? 'images' : 'frames'} @ ${(1 / clip.frame_time()).toFixed(3)} fps (${clip.duration().toFixed(2)} s); ${f ? 'unité' : 'unit'} ${clip.unit()}, ${clip.up()}-up, ${f ? 'taille' : 'height'} ${(clip.height() * clip.scale()).toFixed(2)} m`;
    el('source').textContent =
      `${f ? 'Source' : 'Source'}: ${info.source} — ${f ? 'licence' : 'licence'}: ${info.licence}`;
    const w = clip.warnings();
    el('warnings').textContent = w.length ? `${f ? 'Avertissements' : 'Warnings'}: ${w.join('; ')}` : '';
    scrub.max = String(Math.max(0, clip.frames() - 1));
    el<HTMLInputElement>('to').value = String(clip.frames());
    el<HTMLInputElement>('to').max = String(clip.frames());
    el<HTMLInputElement>('from').max = String(Math.max(0, clip.frames() - 1));
  }

  function status() {
    const s = el('status');
    s.className = lastError ? 'bad' : '';
    s.textContent = lastError || loading;
  }

  /** Replaces the clip (the previous one is kept when loading fails: callers only get here on success). */
  function setClip(next: MocapClipJs, about: ClipInfo) {
    clip?.free();
    clip = next;
    info = about;
    lastError = '';
    detected = { unit: next.unit(), up: next.up() };
    applyUnits();
    t = 0;
    resetTrails();
    pose();
    fitCamera();
    describe();
    status();
  }

  function fail(what: string, message: string) {
    lastError = loadFailure(what, message, clip !== null, ctx.lang());
    loading = '';
    status();
    ctx.notice(lastError);
  }

  function loadText(text: string, about: ClipInfo): boolean {
    try {
      setClip(core.MocapClipJs.parse(text), about);
      return true;
    } catch (e) {
      fail(about.name, e instanceof Error ? e.message : String(e));
      return false;
    }
  }

  async function loadLibrary(name: string): Promise<boolean> {
    try {
      const { entry, text } = await libraryClip(name);
      return loadText(text, { name: `${entry.title} (${entry.file})`, source: entry.source, licence: entry.licence });
    } catch (e) {
      fail(name, e instanceof Error ? e.message : String(e));
      return false;
    }
  }

  /** Parses a local file in a worker, with progress; resolves true once the clip is shown. */
  function loadFile(file: Blob, name: string): Promise<boolean> {
    const seq = ++loadSeq;
    return new Promise((resolve) => {
      const worker = new Worker(new URL('./parse.worker.ts', import.meta.url), { type: 'module' });
      loading = `${fr() ? 'lecture de' : 'reading'} ${name} …`;
      lastError = '';
      status();
      progress.hidden = false;
      progress.value = 0;
      const done = (ok: boolean) => {
        worker.terminate();
        if (seq === loadSeq) {
          progress.hidden = true;
          loading = '';
          status();
        }
        resolve(ok);
      };
      // an overtaken load reports nothing: the newer one owns the status line
      const failed = (message: string) => {
        if (seq === loadSeq) fail(name, message);
        done(false);
      };
      worker.onerror = (e) => failed(e.message || 'worker failed');
      worker.onmessage = (e: MessageEvent<WorkerReply>) => {
        const m = e.data;
        if (m.kind === 'progress') {
          if (seq !== loadSeq) return;
          progress.value = m.total > 0 ? m.bytes / m.total : 1;
          loading = `${fr() ? 'lecture de' : 'reading'} ${name}: ${(m.bytes / 1e6).toFixed(1)} / ${(m.total / 1e6).toFixed(1)} MB`;
          status();
        } else if (m.kind === 'error') {
          failed(m.message);
        } else {
          void build(m).then(
            (next) => {
              if (seq !== loadSeq) {
                next?.free(); // a newer load started meanwhile: it wins
                done(false);
              } else if (next) {
                setClip(next, {
                  name,
                  source: fr() ? 'fichier local' : 'local file',
                  licence: fr() ? 'celle du fichier' : 'that of the file',
                });
                done(true);
              } else done(false);
            },
            (err: unknown) => failed(err instanceof Error ? err.message : String(err)),
          );
        }
      };
      /** The clip from the worker's parts, built in slices of about BUILD_SLICE_MS between frames. */
      async function build(m: Extract<WorkerReply, { kind: 'done' }>): Promise<MocapClipJs | null> {
        const b = new core.MocapClipBuilderJs(m.header, m.motion.length, m.warnings);
        // one slice per displayed frame, right after it is painted (or after 100 ms where no frame
        // comes, e.g. in a hidden tab): back-to-back timer slices would leave a loaded machine's
        // compositor no CPU to paint with
        const pause = () =>
          new Promise<void>((r) => {
            let go = 0;
            const next = () => {
              clearTimeout(go);
              go = window.setTimeout(r, 0);
            };
            const frame = requestAnimationFrame(next);
            go = window.setTimeout(() => {
              cancelAnimationFrame(frame);
              r();
            }, 100);
          });
        const show = (done: number, what: string) => {
          progress.value = done;
          loading = `${fr() ? 'construction du clip' : 'building the clip'} ${name}: ${what}`;
          status();
        };
        try {
          // every call below is a piece of about a millisecond; a slice runs pieces until
          // BUILD_SLICE_MS have passed (wall time, so a loaded machine gets shorter slices)
          await pause(); // the builder's reservation (the whole motion) gets a frame of its own
          const n = m.motion.length;
          // the values, in chunks (a copy into the core's memory, checked finite there) …
          for (let i = 0; i < n && seq === loadSeq;) {
            const t0 = performance.now();
            for (; i < n && performance.now() - t0 < BUILD_SLICE_MS; i += BUILD_COPY_VALUES)
              b.push_values(m.motion.subarray(i, i + BUILD_COPY_VALUES));
            show(i / n, `${Math.round((100 * Math.min(i, n)) / n)} %`);
            await pause();
          }
          if (seq === loadSeq) b.seal();
          // … then the frames
          const total = b.frames();
          for (let finished = false; !finished && seq === loadSeq;) {
            await pause();
            const t0 = performance.now();
            while (!finished && performance.now() - t0 < BUILD_SLICE_MS) finished = b.step(BUILD_STEP_FRAMES);
            show(total > 0 ? b.built() / total : 1, `${b.built()} / ${total} ${fr() ? 'trames' : 'frames'}`);
          }
        } catch (e) {
          b.free();
          throw e;
        }
        if (seq !== loadSeq) {
          b.free();
          return null;
        }
        return b.finish();
      }
      void coreModule().then(
        (module) => worker.postMessage({ file, module } satisfies WorkerRequest),
        (err: unknown) => failed(err instanceof Error ? err.message : String(err)),
      );
    });
  }

  scrub.addEventListener('input', () => {
    if (!clip) return;
    t = Number(scrub.value) * clip.frame_time();
    pose();
  });

  function download(text: string, name: string) {
    const url = URL.createObjectURL(new Blob([text], { type: 'text/plain' }));
    const a = document.createElement('a');
    a.href = url;
    a.download = name;
    a.click();
    setTimeout(() => URL.revokeObjectURL(url), 1000);
  }
  const baseName = () => (info.name.match(/[\w.-]+\.bvh/i)?.[0] ?? 'clip.bvh').replace(/\.bvh$/i, '');
  function exportRange(from: number, to: number): string {
    if (!clip) throw new Error('no clip loaded');
    return clip.export(from, to);
  }
  el('exportAll').addEventListener('click', () => {
    if (clip) download(exportRange(0, clip.frames()), `${baseName()}.bvh`);
  });
  el('exportRange').addEventListener('click', () => {
    const a = Number(el<HTMLInputElement>('from').value);
    const b = Number(el<HTMLInputElement>('to').value);
    try {
      download(exportRange(a, b), `${baseName()}_${a}-${b}.bvh`);
    } catch (e) {
      ctx.notice(e instanceof Error ? e.message : String(e));
    }
  });

  // ---- playback ---------------------------------------------------------------------------
  function frameIndex(): number {
    if (!clip) return 0;
    const d = clip.duration();
    const local = P.loop && d > 0 ? t - Math.floor(t / d) * d : Math.min(t, d);
    return Math.min(clip.frames() - 1, Math.round(local / clip.frame_time()));
  }

  function pose() {
    if (!clip) return;
    if (P.interpolate) {
      world = clip.sample_world(t, Boolean(P.loop));
    } else {
      // whole frames only (no slerp), keeping the looped root motion
      const d = clip.duration();
      const cycles = P.loop && d > 0 ? Math.floor(t / d) : 0;
      world = clip.sample_world(cycles * d + frameIndex() * clip.frame_time(), Boolean(P.loop));
    }
  }

  function trailPoints(): number[] {
    if (!clip) return [];
    const nj = clip.joint_count();
    const ne = clip.end_site_count();
    switch (String(P.trails)) {
      case 'ends':
        return Array.from({ length: ne }, (_, e) => nj + e);
      case 'root':
        return [0];
      case 'all':
        return Array.from({ length: nj }, (_, j) => j);
      default:
        return [];
    }
  }
  function resetTrails() {
    trails = trailPoints().map(() => []);
  }
  function recordTrails() {
    const pts = trailPoints();
    if (pts.length !== trails.length) resetTrails();
    pts.forEach((p, i) => {
      const tr = trails[i]!;
      tr.push(world[3 * p]!, world[3 * p + 1]!, world[3 * p + 2]!);
      if (tr.length > 3 * TRAIL) tr.splice(0, 3);
    });
  }

  function fitCamera() {
    if (!clip || world.length === 0) return;
    const n = clip.joint_count() + clip.end_site_count();
    const lo = [Infinity, Infinity, Infinity];
    const hi = [-Infinity, -Infinity, -Infinity];
    for (let i = 0; i < n; i++) {
      for (let k = 0; k < 3; k++) {
        lo[k] = Math.min(lo[k]!, world[3 * i + k]!);
        hi[k] = Math.max(hi[k]!, world[3 * i + k]!);
      }
    }
    const c: [number, number, number] = [(lo[0]! + hi[0]!) / 2, (lo[1]! + hi[1]!) / 2, (lo[2]! + hi[2]!) / 2];
    const r = Math.max(0.5, Math.hypot(hi[0]! - lo[0]!, hi[1]! - lo[1]!, hi[2]! - lo[2]!) * 0.9);
    ctx.renderer.camera.fit(c, r);
  }

  function readouts() {
    if (!clip) return;
    const f = frameIndex();
    scrub.value = String(f);
    el('time').textContent = `t = ${t.toFixed(3)} s, ${fr() ? 'image' : 'frame'} ${f} / ${clip.frames() - 1}`;
  }

  labels();
  ctx.renderer.camera.yaw = 0.6;
  ctx.renderer.camera.pitch = 0.2;
  await loadLibrary(String(P.clip));
  if (!clip) throw new Error(lastError || 'the default clip did not load');
  readouts();

  let frames = 0;
  const inst: DemoInstance = {
    dt: () => DT,
    step(n) {
      if (!clip) return;
      for (let i = 0; i < n; i++) {
        t += DT * num('speed');
        if (!P.loop) t = Math.min(t, clip.duration());
        if (n <= 600 || i % Math.ceil(n / 600) === 0) {
          pose();
          recordTrails();
        }
      }
      pose();
    },
    reset() {
      t = 0;
      resetTrails();
      pose();
      readouts();
    },
    paramChanged(key: string, value: ParamValue) {
      if (key === 'clip') {
        void loadLibrary(String(value));
        return;
      }
      if (key === 'unit' || key === 'up') {
        applyUnits();
        resetTrails();
        pose();
        fitCamera();
        describe();
      }
      if (key === 'trails') resetTrails();
      if (key === 'loop' || key === 'interpolate') pose();
    },
    frame() {
      if (++frames % 6 === 0) readouts();
    },
    render() {
      const r = ctx.renderer;
      r.ground({ size: 12, gridStep: 0.5 });
      if (!clip || world.length === 0) return;
      if (P.follow) {
        // keep the character in view as root motion carries it away (x, z only; orbit and zoom stay the user's)
        const cam = r.camera;
        cam.target = [
          cam.target[0] + 0.1 * (world[0]! - cam.target[0]),
          cam.target[1],
          cam.target[2] + 0.1 * (world[2]! - cam.target[2]),
        ];
      }
      const nj = clip.joint_count();
      const ne = clip.end_site_count();
      const parents = clip.parents();
      const endParents = clip.end_site_parents();
      const a: number[] = [];
      const b: number[] = [];
      const seg = (i: number, j: number) => {
        const d = Math.hypot(
          world[3 * i]! - world[3 * j]!,
          world[3 * i + 1]! - world[3 * j + 1]!,
          world[3 * i + 2]! - world[3 * j + 2]!,
        );
        if (d < 1e-6) return; // zero-length bone (e.g. a root at the hips)
        a.push(world[3 * i]!, world[3 * i + 1]!, world[3 * i + 2]!);
        b.push(world[3 * j]!, world[3 * j + 1]!, world[3 * j + 2]!);
      };
      for (let j = 0; j < nj; j++) if (parents[j]! >= 0) seg(parents[j]!, j);
      for (let e = 0; e < ne; e++) seg(endParents[e]!, nj + e);
      if (a.length) r.capsules(new Float32Array(a), new Float32Array(b), num('radius'), BONE);
      r.spheres(world.subarray(0, 3 * nj), num('radius') * 1.25, [0.95, 0.55, 0.3, 1]);
      if (P.frames) {
        const L = Math.max(0.05, 3 * num('radius'));
        const rot0 = 3 * (nj + ne);
        for (let k = 0; k < 3; k++) {
          const lines = new Float32Array(6 * nj);
          for (let j = 0; j < nj; j++) {
            const [x, y, z, w] = [
              world[rot0 + 4 * j]!,
              world[rot0 + 4 * j + 1]!,
              world[rot0 + 4 * j + 2]!,
              world[rot0 + 4 * j + 3]!,
            ];
            // column k of the rotation matrix of q = (x, y, z, w)
            const col =
              k === 0
                ? [1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)]
                : k === 1
                  ? [2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)]
                  : [2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)];
            for (let c = 0; c < 3; c++) {
              lines[6 * j + c] = world[3 * j + c]!;
              lines[6 * j + 3 + c] = world[3 * j + c]! + L * col[c]!;
            }
          }
          r.lines(lines, AXES[k]!);
        }
      }
      for (const tr of trails) if (tr.length >= 6) r.polyline(new Float32Array(tr), [0.4, 0.8, 1, 0.7]);
    },
    time: () => t,
    getState(): DemoState {
      if (!clip) return { t };
      return {
        t,
        frame: frameIndex(),
        frames: clip.frames(),
        joints: clip.joint_count(),
        endSites: clip.end_site_count(),
        frameTime: clip.frame_time(),
        scale: clip.scale(),
        /** joints (3·J) then end sites (3·E), metres, Y-up; then joint quaternions (4·J) */
        world: world.slice(),
      };
    },
    setState(s) {
      if (typeof s.t !== 'number') throw new Error('setState expects { t: seconds }');
      t = s.t;
      pose();
      readouts();
    },
    actions: {
      /** Loads a library clip by name; resolves true when shown. */
      load: (name: unknown) => loadLibrary(String(name)),
      /** Parses BVH text on the main thread; false (and the previous clip kept) on error. */
      loadText: (text: unknown, name: unknown = 'text') =>
        loadText(String(text), { name: String(name), source: 'automation', licence: '—' }),
      /** Parses BVH text in the worker, as a dropped file would be. */
      loadFileText: (text: unknown, name: unknown = 'file.bvh') => loadFile(new Blob([String(text)]), String(name)),
      /** The last load error ("" when none). */
      error: () => lastError,
      info: () =>
        clip && {
          name: info.name,
          source: info.source,
          licence: info.licence,
          names: clip.names(),
          parents: Array.from(clip.parents()),
          frames: clip.frames(),
          frameTime: clip.frame_time(),
          unit: clip.unit(),
          up: clip.up(),
          detected: { ...detected },
          height: clip.height(),
          scale: clip.scale(),
          warnings: clip.warnings(),
        },
      /** BVH text of frames [from, to). */
      export: (from: unknown, to: unknown) => exportRange(Number(from), Number(to)),
      /** World pose of frame f: same layout as state().world. */
      frameWorld: (f: unknown) => (clip ? clip.frame_world(Number(f)) : new Float32Array(0)),
      /** Parse throughput of the WASM core on `text` for about `seconds`: { mb_per_s, parses }. */
      benchParse: (text: unknown, seconds: unknown) => {
        const s = String(text);
        const bytes = new TextEncoder().encode(s).length;
        core.bvh_parse_frames(s); // warm-up
        const t0 = performance.now();
        let parses = 0;
        while (performance.now() - t0 < 1000 * Number(seconds)) {
          core.bvh_parse_frames(s);
          parses++;
        }
        const dt = (performance.now() - t0) / 1000;
        return { mb_per_s: (bytes * parses) / dt / 1e6, parses };
      },
      library: async () =>
        (await library()).map((c) => ({
          name: c.name,
          frames: c.frames,
          fps: c.fps,
          licence: c.licence,
          source: c.source,
        })),
    },
    dispose() {
      picker.dispose();
      clip?.free();
      clip = null;
    },
  };
  return inst;
}
