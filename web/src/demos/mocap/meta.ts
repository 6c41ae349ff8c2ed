import type { DemoMeta } from '../../app/types';

// Planned chapter: listed in the course index, no demo yet (see the issue tracker).
export const meta: DemoMeta = {
  id: 'mocap',
  chapter: 5,
  slides: '2, 19–20',
  title: { en: 'Motion capture (BVH)', fr: 'Capture de mouvement (BVH)' },
  summary: {
    en: 'Load any BVH file, forward kinematics, playback, scrubbing, export; the skeleton drawn as capsules.',
    fr: 'Charger un fichier BVH, cinématique directe, lecture, export ; le squelette en capsules.',
  },
  status: 'planned',
  params: [],
};
