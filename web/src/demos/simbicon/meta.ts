import type { DemoMeta } from '../../app/types';

// Planned chapter: listed in the course index, no demo yet (see the issue tracker).
export const meta: DemoMeta = {
  id: 'simbicon',
  chapter: 11,
  slides: '33–34',
  title: { en: 'SIMBICON walking', fr: 'Marche SIMBICON' },
  summary: {
    en: 'The four-state SIMBICON walking controller with balance feedback: gait presets, cd, cv, pushes, slopes.',
    fr: 'Le contrôleur de marche SIMBICON à quatre états avec rétroaction d’équilibre : allures, cd, cv, poussées, pentes.',
  },
  status: 'planned',
  params: [],
};
