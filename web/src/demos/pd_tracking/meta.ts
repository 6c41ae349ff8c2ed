import type { DemoMeta } from '../../app/types';

// Planned chapter: listed in the course index, no demo yet (see the issue tracker).
export const meta: DemoMeta = {
  id: 'pd_tracking',
  chapter: 7,
  slides: '25–26',
  title: { en: 'PD tracking of the mocap', fr: 'Suivi PD de la capture' },
  summary: {
    en: 'Joint torques τ = kp(θd − θ) − kd θ̇ drive the ragdoll toward the motion; gains, torque limits, root support.',
    fr: 'Des couples τ = kp(θd − θ) − kd θ̇ amènent la poupée vers le mouvement ; gains, limites, soutien de la racine.',
  },
  status: 'planned',
  params: [],
};
