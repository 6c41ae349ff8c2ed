import type { DemoMeta } from '../../app/types';

const ground = { en: 'Ground contact', fr: 'Contact au sol' };
const wall = { en: 'Thin wall (tunnelling)', fr: 'Mur fin (effet tunnel)' };

export const meta: DemoMeta = {
  id: 'collisions',
  chapter: 2,
  slides: '15–18',
  title: { en: 'Collisions', fr: 'Collisions' },
  summary: {
    en: 'Particles bounce on the ground under a penalty force, a projection with restitution r, and back-tracking to the time of impact; a fast particle tunnels through a thin wall with discrete detection, and swept detection stops it.',
    fr: 'Des particules rebondissent sur le sol avec une force de pénalité, une projection avec restitution r et un retour au temps d’impact ; une particule rapide traverse un mur fin en détection discrète, la détection continue l’arrête.',
  },
  status: 'ready',
  params: [
    {
      key: 'dt',
      label: { en: 'dt', fr: 'dt' },
    },
    {
      key: 'r',
      label: { en: 'restitution r', fr: 'restitution r' },
      group: ground,
    },
    {
      key: 'k_pen',
      label: { en: 'penalty stiffness k', fr: 'raideur de pénalité k' },
      group: ground,
      help: {
        en: 'the penalty lane is stable while dt < 2·√(m/k)',
        fr: 'la voie pénalité est stable tant que dt < 2·√(m/k)',
      },
    },
    {
      key: 'c_pen',
      label: { en: 'penalty damping', fr: 'amortissement de pénalité' },
      group: ground,
    },
    {
      key: 'friction',
      label: { en: 'friction', fr: 'frottement' },
      group: ground,
    },
    {
      key: 'h0',
      label: { en: 'drop height h', fr: 'hauteur de chute h' },
      group: ground,
    },
    {
      key: 'g',
      label: { en: 'gravity g', fr: 'gravité g' },
      group: ground,
    },
    {
      key: 'mass',
      label: { en: 'mass m', fr: 'masse m' },
      group: ground,
    },
    {
      key: 'wall_u',
      label: { en: 'speed u', fr: 'vitesse u' },
      group: wall,
    },
    {
      key: 'wall_w',
      label: { en: 'wall thickness w', fr: 'épaisseur w' },
      group: wall,
    },
    { key: 'trails', label: { en: 'trails', fr: 'traces' } },
  ],
  explanation: {
    en: `<p>Gravity, symplectic Euler, ground plane $y = 0$ with normal $n$; penetration $d = \\max(0, -y)$.</p>
<p><b>Penalty</b> (slide 16): a spring pushes back while penetrating, $f = k\\,d\\,n - c\\,(v\\cdot n)\\,n$. Stiff springs need small steps: stable while $\\Delta t < 2\\sqrt{m/k}$; the bounce depends on $k$ and $\\Delta t$.</p>
<p><b>Projection</b> (slide 17): after the step, put the particle back on the surface and mirror the normal velocity, $y \\leftarrow 0,\\; v_n \\leftarrow -r\\,v_n$. Cheap, but the contact happens at the end of the step, not at the impact.</p>
<p><b>Back-tracking</b> (slide 18): find the time of impact $\\tau\\in[0,\\Delta t]$ with $y + v_y\\tau + \\tfrac12 a\\tau^2 = 0$, reflect there and integrate the rest of the step. The rebound height is then exactly $$h_1 = r^2 h_0.$$</p>
<p><b>Tunnelling</b>: a particle moving $u\\Delta t > w$ per step can jump over a wall of thickness $w$ between two checks. <b>Swept</b> (continuous) detection intersects the segment $p \\to p + v\\Delta t$ with the wall and never misses it.</p>`,
    fr: `<p>Gravité, Euler symplectique, sol $y = 0$ de normale $n$ ; pénétration $d = \\max(0, -y)$.</p>
<p><b>Pénalité</b> (diapo 16) : un ressort repousse pendant la pénétration, $f = k\\,d\\,n - c\\,(v\\cdot n)\\,n$. Un ressort raide demande un petit pas : stable tant que $\\Delta t < 2\\sqrt{m/k}$ ; le rebond dépend de $k$ et de $\\Delta t$.</p>
<p><b>Projection</b> (diapo 17) : après le pas, on replace la particule sur la surface et on renvoie la vitesse normale, $y \\leftarrow 0,\\; v_n \\leftarrow -r\\,v_n$. Peu coûteux, mais le contact a lieu en fin de pas, pas à l’impact.</p>
<p><b>Retour en arrière</b> (diapo 18) : on cherche le temps d’impact $\\tau\\in[0,\\Delta t]$ tel que $y + v_y\\tau + \\tfrac12 a\\tau^2 = 0$, on réfléchit là et on intègre le reste du pas. La hauteur de rebond vaut alors exactement $$h_1 = r^2 h_0.$$</p>
<p><b>Effet tunnel</b> : une particule qui avance de $u\\Delta t > w$ par pas peut sauter un mur d’épaisseur $w$ entre deux tests. La détection <b>continue</b> intersecte le segment $p \\to p + v\\Delta t$ avec le mur et ne le rate jamais.</p>`,
  },
};
