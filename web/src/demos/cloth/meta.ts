import type { DemoMeta } from '../../app/types';

// Planned chapter: listed in the course index, no demo yet (see the issue tracker).
export const meta: DemoMeta = {
  id: 'cloth',
  chapter: 3,
  slides: '7–17',
  title: { en: 'Cloth: mass-spring and PBD/XPBD', fr: 'Tissu : masse-ressort et PBD/XPBD' },
  summary: {
    en: 'The same mesh under viscoelastic springs and under position-based dynamics, side by side, with ground, sphere and capsule collisions.',
    fr: 'Le même maillage en ressorts viscoélastiques et en dynamique basée positions, côte à côte, avec collisions sol, sphère et capsule.',
  },
  status: 'planned',
  params: [],
};
