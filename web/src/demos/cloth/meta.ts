import type { DemoMeta, Text } from '../../app/types';

const solvers = { en: 'Solvers', fr: 'Solveurs' };
const ms = { en: 'Mass-spring', fr: 'Masse-ressort' };
const pbd = { en: 'PBD / XPBD', fr: 'PBD / XPBD' };
const col = { en: 'Collisions', fr: 'Collisions' };
const cloth = { en: 'Cloth', fr: 'Tissu' };

/** Solver choices: value → core solver code (0–4 mass-spring with that integrator, 5 PBD, 6 XPBD). */
export const SOLVER_CODES: Record<string, number> = {
  ms_explicit_euler: 0,
  ms_symplectic_euler: 1,
  ms_verlet: 2,
  ms_rk2: 3,
  ms_rk4: 4,
  pbd: 5,
  xpbd: 6,
};
const solverOptions: { value: string; label: Text }[] = [
  { value: 'ms_explicit_euler', label: { en: 'mass-spring, explicit Euler', fr: 'masse-ressort, Euler explicite' } },
  {
    value: 'ms_symplectic_euler',
    label: { en: 'mass-spring, symplectic Euler', fr: 'masse-ressort, Euler symplectique' },
  },
  { value: 'ms_verlet', label: { en: 'mass-spring, Verlet', fr: 'masse-ressort, Verlet' } },
  { value: 'ms_rk2', label: { en: 'mass-spring, RK2', fr: 'masse-ressort, RK2' } },
  { value: 'ms_rk4', label: { en: 'mass-spring, RK4', fr: 'masse-ressort, RK4' } },
  { value: 'pbd', label: { en: 'PBD (Müller 2007)', fr: 'PBD (Müller 2007)' } },
  { value: 'xpbd', label: { en: 'XPBD (Macklin 2016)', fr: 'XPBD (Macklin 2016)' } },
];

export const meta: DemoMeta = {
  id: 'cloth',
  chapter: 3,
  slides: '7–17',
  title: { en: 'Cloth: mass-spring and PBD/XPBD', fr: 'Tissu : masse-ressort et PBD/XPBD' },
  summary: {
    en: 'The same mesh under viscoelastic springs and under position-based dynamics, side by side, with ground, sphere and capsule collisions.',
    fr: 'Le même maillage en ressorts viscoélastiques et en dynamique basée positions, côte à côte, avec collisions sol, sphère et capsule.',
  },
  status: 'ready',
  params: [
    {
      key: 'solver_a',
      label: { en: 'left solver', fr: 'solveur de gauche' },
      options: solverOptions,
      group: solvers,
    },
    {
      key: 'solver_b',
      label: { en: 'right solver', fr: 'solveur de droite' },
      options: solverOptions,
      group: solvers,
    },
    {
      key: 'dt',
      label: { en: 'dt', fr: 'dt' },
      group: solvers,
      help: {
        en: 'explicit mass-spring integrators need dt well below √(m/k)',
        fr: 'les intégrateurs masse-ressort explicites demandent dt bien plus petit que √(m/k)',
      },
    },
    {
      key: 'debug',
      label: { en: 'debug: one iteration per step', fr: 'débogage : une itération par pas' },
      group: solvers,
      help: {
        en: 'Step advances the PBD/XPBD cloths by one solver iteration and colours each link by its projection |Δp|',
        fr: 'Pas avance les tissus PBD/XPBD d’une itération et colore chaque lien selon sa projection |Δp|',
      },
    },
    {
      key: 'nx',
      label: { en: 'N (columns)', fr: 'N (colonnes)' },
      group: cloth,
    },
    {
      key: 'ny',
      label: { en: 'M (rows)', fr: 'M (lignes)' },
      group: cloth,
    },
    {
      key: 'pin',
      label: { en: 'pinning', fr: 'fixation' },
      group: cloth,
      options: [
        { value: 'none', label: { en: 'nothing', fr: 'rien' } },
        { value: 'corners', label: { en: 'two corners', fr: 'deux coins' } },
        { value: 'top_edge', label: { en: 'top edge', fr: 'bord supérieur' } },
      ],
    },
    {
      key: 'mass',
      label: { en: 'total mass', fr: 'masse totale' },
      group: cloth,
    },
    {
      key: 'bending',
      label: { en: 'bending factor', fr: 'facteur de flexion' },
      group: cloth,
    },
    {
      key: 'wind',
      label: { en: 'wind (x)', fr: 'vent (x)' },
      group: cloth,
    },
    {
      key: 'air',
      label: { en: 'air damping', fr: 'amortissement de l’air' },
      group: cloth,
    },
    {
      key: 'g',
      label: { en: 'gravity g', fr: 'gravité g' },
      group: cloth,
    },
    {
      key: 'k',
      label: { en: 'stiffness k', fr: 'raideur k' },
      group: ms,
      help: {
        en: 'spring force k·(l − l0)/l0: one spring is k/l0 N/m',
        fr: 'force k·(l − l0)/l0 : un ressort vaut k/l0 N/m',
      },
    },
    {
      key: 'nu',
      label: { en: 'viscosity ν', fr: 'viscosité ν' },
      group: ms,
    },
    {
      key: 'iterations',
      label: { en: 'iterations ns', fr: 'itérations ns' },
      group: pbd,
    },
    {
      key: 'stiffness',
      label: { en: 'PBD stiffness k', fr: 'raideur PBD k' },
      group: pbd,
    },
    {
      key: 'correction',
      label: { en: 'k′ = 1 − (1 − k)^(1/ns)', fr: 'k′ = 1 − (1 − k)^(1/ns)' },
      group: pbd,
    },
    {
      key: 'compliance',
      label: { en: 'XPBD compliance α', fr: 'complaisance XPBD α' },
      group: pbd,
    },
    {
      key: 'substeps',
      label: { en: 'XPBD substeps', fr: 'sous-pas XPBD' },
      group: pbd,
    },
    {
      key: 'damping',
      label: { en: 'damping k_damping (§3.5)', fr: 'amortissement k_damping (§3.5)' },
      group: pbd,
    },
    {
      key: 'response',
      label: { en: 'contact response', fr: 'réponse au contact' },
      group: col,
      options: [
        { value: 'penalty', label: { en: 'penalty force', fr: 'force de pénalité' } },
        { value: 'projection', label: { en: 'projection + restitution', fr: 'projection + restitution' } },
      ],
    },
    {
      key: 'restitution',
      label: { en: 'restitution r', fr: 'restitution r' },
      group: col,
    },
    {
      key: 'friction',
      label: { en: 'friction μ', fr: 'frottement μ' },
      group: col,
    },
    {
      key: 'k_pen',
      label: { en: 'penalty stiffness', fr: 'raideur de pénalité' },
      group: col,
    },
    {
      key: 'obstacles',
      label: { en: 'obstacles', fr: 'obstacles' },
      group: col,
      options: [
        { value: 'none', label: { en: 'none', fr: 'aucun' } },
        { value: 'sphere', label: { en: 'sphere', fr: 'sphère' } },
        { value: 'capsule', label: { en: 'capsule', fr: 'capsule' } },
        { value: 'both', label: { en: 'sphere and capsule', fr: 'sphère et capsule' } },
      ],
    },
    {
      key: 'obstacle_x',
      label: { en: 'obstacle x', fr: 'obstacle x' },
      group: col,
    },
    {
      key: 'obstacle_y',
      label: { en: 'obstacle y', fr: 'obstacle y' },
      group: col,
    },
    {
      key: 'obstacle_z',
      label: { en: 'obstacle z', fr: 'obstacle z' },
      group: col,
    },
    {
      key: 'self_collision',
      label: { en: 'self-collision (spatial hash)', fr: 'auto-collision (hachage spatial)' },
      group: col,
      help: {
        en: 'on by default up to 64² particles; larger grids turn it off',
        fr: 'active par défaut jusqu’à 64² particules ; au-delà elle est coupée',
      },
    },
  ],
  explanation: {
    en: `<p>One $N\\times M$ grid of particles with structural, shear and bending links, two copies side by side under two solvers.</p>
<p><b>Mass-spring</b> (slide 8): $$f_1 = \\Big(k\\,\\frac{|q_2-q_1|-l_0}{l_0} + \\nu\\,(\\dot q_2-\\dot q_1)\\cdot n_{12}\\Big)\\,n_{12},\\quad f_2=-f_1,$$ plus gravity and air drag, integrated by explicit Euler, symplectic Euler, Verlet, RK2 or RK4 (the integrators chapter). Explicit methods need $\\Delta t \\ll \\sqrt{m/k}$.</p>
<p><b>PBD</b> (Müller et al. 2007, Algorithm 1): $v \\leftarrow v + \\Delta t\\,w f_{ext}$, damping, $p \\leftarrow x + \\Delta t\\,v$, collision constraints, $n_s$ Gauss–Seidel projections with $k' = 1-(1-k)^{1/n_s}$, then $v \\leftarrow (p-x)/\\Delta t$, $x \\leftarrow p$ and friction/restitution. The stiffness still depends on $\\Delta t$ and on $n_s$ for many constraints.</p>
<p><b>XPBD</b> (Macklin et al. 2016): compliance $\\alpha$, $\\tilde\\alpha = \\alpha/h^2$, $$\\Delta\\lambda = \\frac{-C - \\tilde\\alpha\\lambda}{w_1+w_2+\\tilde\\alpha},$$ so the material follows $\\alpha$, not the iteration count.</p>
<p>Drag a vertex with the mouse (both cloths follow). A state that becomes non-finite or stretches a link past 10× its rest length pauses the demo with an explanation.</p>`,
    fr: `<p>Une grille de $N\\times M$ particules avec liens structurels, de cisaillement et de flexion, deux copies côte à côte sous deux solveurs.</p>
<p><b>Masse-ressort</b> (diapo 8) : $$f_1 = \\Big(k\\,\\frac{|q_2-q_1|-l_0}{l_0} + \\nu\\,(\\dot q_2-\\dot q_1)\\cdot n_{12}\\Big)\\,n_{12},\\quad f_2=-f_1,$$ plus gravité et frottement de l’air, intégré par Euler explicite, Euler symplectique, Verlet, RK2 ou RK4 (chapitre intégrateurs). Les méthodes explicites demandent $\\Delta t \\ll \\sqrt{m/k}$.</p>
<p><b>PBD</b> (Müller et al. 2007, algorithme 1) : $v \\leftarrow v + \\Delta t\\,w f_{ext}$, amortissement, $p \\leftarrow x + \\Delta t\\,v$, contraintes de collision, $n_s$ projections de Gauss–Seidel avec $k' = 1-(1-k)^{1/n_s}$, puis $v \\leftarrow (p-x)/\\Delta t$, $x \\leftarrow p$, frottement et restitution. La raideur dépend encore de $\\Delta t$, et de $n_s$ quand il y a beaucoup de contraintes.</p>
<p><b>XPBD</b> (Macklin et al. 2016) : complaisance $\\alpha$, $\\tilde\\alpha = \\alpha/h^2$, $$\\Delta\\lambda = \\frac{-C - \\tilde\\alpha\\lambda}{w_1+w_2+\\tilde\\alpha},$$ le matériau suit $\\alpha$, pas le nombre d’itérations.</p>
<p>Attrapez un sommet à la souris (les deux tissus suivent). Un état non fini ou un lien étiré au-delà de 10 fois sa longueur de repos met la démo en pause avec une explication.</p>`,
  },
};
