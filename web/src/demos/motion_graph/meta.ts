import type { DemoMeta } from '../../app/types';

// Planned chapter: listed in the course index, no demo yet (see the issue tracker).
export const meta: DemoMeta = {
  id: 'motion_graph',
  chapter: 9,
  slides: '27–30',
  title: { en: 'Motion graphs with physics exits', fr: 'Graphes de mouvements et sorties physiques' },
  summary: {
    en: 'Steer the character through a motion graph; a hit sends it to physics, pose search brings it back.',
    fr: 'Piloter le personnage dans un graphe ; un choc le fait passer en physique, la recherche de pose le ramène.',
  },
  status: 'planned',
  params: [],
};
