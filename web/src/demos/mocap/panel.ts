// The mocap panel: the clip's description, the load status, the scrubber and time, the file picker, export fields.
import { bvhPicker } from '../../app/bvh-file';
import type { DemoContext } from '../../app/types';
import type { Player } from './playback';

export interface MocapPanel {
  /** The panel's element named `data-k="k"`. */
  el<T extends HTMLElement>(k: string): T;
  /** The picker's progress bar (local loads). */
  progress: HTMLProgressElement;
  /** Writes the labels in the current language. */
  labels(): void;
  /** What the clip is: name, size, units, source, warnings; sets the scrubber's and export fields' ranges. */
  describe(): void;
  /** The status line: the last load error, else what is loading. */
  status(error: string, loading: string): void;
  /** Time and frame, and the scrubber's position. */
  readouts(): void;
  dispose(): void;
}

/** The panel, in ctx.info; choosing or dropping a file calls `open`, the scrubber moves `player`. */
export function mocapPanel(ctx: DemoContext, player: Player, open: (file: Blob, name: string) => void): MocapPanel {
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
  const picker = bvhPicker(ctx.canvas, ctx.lang, open);
  el('picker').replaceWith(picker.element);

  scrub.addEventListener('input', () => {
    if (!player.clip) return;
    player.t = Number(scrub.value) * player.clip.frame_time();
    player.pose();
  });

  return {
    el,
    progress: picker.progress,
    labels() {
      picker.labels();
      el('rangeLabel').textContent = fr() ? 'Images' : 'Frames';
      el('scrub').setAttribute('aria-label', fr() ? 'Image du clip' : 'Frame of the clip');
      el('from').setAttribute('aria-label', fr() ? 'Première image exportée' : 'First frame to export');
      el('to').setAttribute('aria-label', fr() ? 'Dernière image exportée' : 'Last frame to export');
      el('exportRange').textContent = fr() ? 'Exporter la sélection' : 'Export selection';
      el('exportAll').textContent = fr() ? 'Exporter le clip' : 'Export clip';
    },
    describe() {
      const f = fr();
      const { clip, info } = player;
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
    },
    status(error, loading) {
      const s = el('status');
      s.className = error ? 'bad' : '';
      s.textContent = error || loading;
    },
    readouts() {
      const clip = player.clip;
      if (!clip) return;
      const f = player.frameIndex();
      scrub.value = String(f);
      el('time').textContent = `t = ${player.t.toFixed(3)} s, ${fr() ? 'image' : 'frame'} ${f} / ${clip.frames() - 1}`;
    },
    dispose: () => picker.dispose(),
  };
}
