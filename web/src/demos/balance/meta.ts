import type { DemoMeta } from '../../app/types';

// Planned chapter: listed in the course index, no demo yet (see the issue tracker).
export const meta: DemoMeta = {
  id: 'balance',
  chapter: 10,
  slides: '31–32',
  title: { en: 'Balance', fr: 'Équilibre' },
  summary: {
    en: 'Centre of mass projection against the support polygon, with a balance state machine; push the character.',
    fr: 'Projection du centre de masse et polygone de sustentation, machine à états ; pousser le personnage.',
  },
  status: 'planned',
  params: [],
};
