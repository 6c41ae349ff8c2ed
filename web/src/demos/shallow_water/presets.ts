// Initial fields of the chapter's presets, on an n × n grid covering a SIDE × SIDE basin.
import type { Fields } from './sim';

/** Side of the basin (m), whatever the grid. */
export const SIDE = 8;

export const PRESETS = ['drop', 'dam_break', 'dry_dam_break', 'lake', 'channel', 'flood', 'bowl'] as const;
export type Preset = (typeof PRESETS)[number];

/** The dam of the dam_break preset: depth hl (m) behind x0 (m), hr in front. */
export const DAM = { x0: 2.5, hl: 1.5, hr: 0.3 };
/** The dam of the dry_dam_break preset: depth hl (m) behind x0 (m), dry in front. */
export const DRY_DAM = { x0: 2, hl: 1 };

/** The bowl preset: ground k·r² about (xc, xc) (m), a plane lake level + slope·(x − xc) at
 * rest, which is Thacker's planar solution at t = 0 (its shore stays inside the box). */
export const BOWL = { k: 0.08, level: 1, slope: 0.05, xc: 4 };

/** Fields of a preset; every value is a pure function of (preset, n). */
export function presetFields(preset: Preset, n: number): Fields {
  const dx = SIDE / n;
  const eta = new Float32Array(n * n);
  const g = new Float32Array(n * n);
  const gauss = (x: number, y: number, cx: number, cy: number, r2: number) =>
    Math.exp(-((x - cx) ** 2 + (y - cy) ** 2) / r2);
  for (let j = 0; j < n; j++) {
    for (let i = 0; i < n; i++) {
      const k = j * n + i;
      const x = (i + 0.5) * dx;
      const y = (j + 0.5) * dx;
      let gk = 0;
      let surface = 1;
      switch (preset) {
        case 'drop': // a pool 1 m deep, a Gaussian drop 0.4 m high
          surface = 1 + 0.4 * gauss(x, y, 3, 4.5, 0.15);
          break;
        case 'dam_break': // 1.5 m behind the dam at x = 2.5 m, 0.3 m in front (Stoker's solution)
          surface = x < DAM.x0 ? DAM.hl : DAM.hr;
          break;
        case 'dry_dam_break': // 1 m behind the dam at x = 2 m, dry in front (Ritter's solution)
          surface = x < DRY_DAM.x0 ? DRY_DAM.hl : 0;
          break;
        case 'lake': // still water over a submerged bump and an island that sticks out
          gk = 0.6 * gauss(x, y, 2.8, 4, 0.8) + 1.4 * gauss(x, y, 5.5, 4, 0.4);
          surface = 1;
          break;
        case 'channel': {
          // a channel between banks, with a hump of water at its entrance
          const bank = Math.abs(y - SIDE / 2) > 1.2;
          gk = bank ? 1.2 : 0;
          surface = 0.6 + 0.3 * Math.exp(-((x - 1) ** 2) / 0.3);
          break;
        }
        case 'flood': // a reservoir above a dry valley that slopes down along x
          gk = 0.6 * (1 - x / SIDE) + (0.5 * Math.abs(y - SIDE / 2)) / (SIDE / 2) + 0.8 * gauss(x, y, 5.5, 4, 0.3);
          surface = x < 1.8 ? 1.3 : 0;
          break;
        case 'bowl': // a paraboloid bowl holding a tilted lake that sloshes (Thacker's planar solution)
          gk = BOWL.k * ((x - BOWL.xc) ** 2 + (y - BOWL.xc) ** 2);
          surface = BOWL.level + BOWL.slope * (x - BOWL.xc);
          break;
      }
      g[k] = gk;
      eta[k] = Math.max(0, surface - gk);
    }
  }
  return { eta, g, v1: new Float32Array((n + 1) * n), v2: new Float32Array(n * (n + 1)) };
}
