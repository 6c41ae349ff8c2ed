import type { DemoMeta } from '../../app/types';

// Planned chapter: listed in the course index, no demo yet (see the issue tracker).
export const meta: DemoMeta = {
  id: 'ragdoll',
  chapter: 6,
  slides: '21–24',
  title: { en: 'Ragdolls from the mocap skeleton', fr: 'Poupées de chiffon depuis le squelette' },
  summary: {
    en: 'Rigid bodies and cone-twist/hinge joints built from the skeleton (rapier3d); go limp from any frame of the mocap.',
    fr: 'Corps rigides et liaisons rotule/charnière construits depuis le squelette (rapier3d) ; relâcher depuis n’importe quelle pose.',
  },
  status: 'planned',
  params: [],
};
