import type { DemoMeta } from '../../app/types';

// Planned chapter: listed in the course index, no demo yet (see the issue tracker).
export const meta: DemoMeta = {
  id: 'shallow_water',
  chapter: 4,
  slides: '35–49',
  title: { en: 'Shallow water (Saint-Venant)', fr: 'Eau peu profonde (Saint-Venant)' },
  summary: {
    en: 'Height-field water on a staggered grid, computed by WGSL compute shaders: drops, dam break, lake at rest, terrain.',
    fr: 'Eau en champ de hauteur sur grille décalée, calculée en WGSL : gouttes, rupture de barrage, lac au repos, terrain.',
  },
  status: 'planned',
  params: [],
};
