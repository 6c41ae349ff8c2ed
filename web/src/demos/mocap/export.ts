// Exporting the clip as BVH text: the panel's two buttons, and the range the automation asks for.
import type { DemoContext } from '../../app/types';
import type { MocapPanel } from './panel';
import type { Player } from './playback';

function download(text: string, name: string) {
  const url = URL.createObjectURL(new Blob([text], { type: 'text/plain' }));
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/** Wires the panel's export buttons; returns the BVH text of frames [from, to) of the clip. */
export function clipExport(ctx: DemoContext, player: Player, panel: MocapPanel): (from: number, to: number) => string {
  const el = panel.el;
  const baseName = () => (player.info.name.match(/[\w.-]+\.bvh/i)?.[0] ?? 'clip.bvh').replace(/\.bvh$/i, '');
  function exportRange(from: number, to: number): string {
    if (!player.clip) throw new Error('no clip loaded');
    return player.clip.export(from, to);
  }
  el('exportAll').addEventListener('click', () => {
    if (player.clip) download(exportRange(0, player.clip.frames()), `${baseName()}.bvh`);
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
  return exportRange;
}
