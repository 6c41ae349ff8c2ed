import type { DemoMeta } from '../../app/types';

const mech = { en: 'Mechanism', fr: 'Mécanisme' };
const methods = { en: 'Methods (side by side)', fr: 'Méthodes (côte à côte)' };
const sim = { en: 'Simulation', fr: 'Simulation' };
const baraffG = { en: 'Baraff: drift correction', fr: 'Baraff : correction de la dérive' };
const groundG = { en: 'Ground', fr: 'Sol' };
const opt = (value: string, en: string, fr = en) => ({ value, label: { en, fr } });

export const meta: DemoMeta = {
  id: 'articulated',
  chapter: 7,
  slides: '23',
  title: { en: 'Articulated bodies: ABA and Baraff', fr: 'Corps articulés : ABA et Baraff' },
  summary: {
    en: 'Featherstone’s articulated-body algorithm and Baraff’s linear-time Lagrange multipliers, written out and run side by side with the dense O(n³) solve and rapier’s joints: energy, joint drift and cost against n.',
    fr: 'L’algorithme des corps articulés de Featherstone et les multiplicateurs de Lagrange en temps linéaire de Baraff, écrits en clair et lancés côte à côte avec la résolution dense en O(n³) et les liaisons de rapier : énergie, dérive des liaisons et coût selon n.',
  },
  status: 'ready',
  params: [
    {
      key: 'mechanism',
      label: { en: 'mechanism', fr: 'mécanisme' },
      group: mech,
      options: [
        opt('chain', 'n-link pendulum chain', 'chaîne pendulaire à n maillons'),
        opt('tree', 'binary tree of n links', 'arbre binaire de n maillons'),
        opt('skeleton', 'skeleton of a clip, hanging', 'squelette d’un clip, suspendu'),
      ],
    },
    {
      key: 'links',
      label: { en: 'links n', fr: 'maillons n' },
      group: mech,
      help: { en: 'chain and tree only', fr: 'chaîne et arbre seulement' },
    },
    {
      key: 'joint',
      label: { en: 'joints', fr: 'liaisons' },
      group: mech,
      options: [opt('hinge', 'hinges (1 dof)', 'charnières (1 ddl)'), opt('ball', 'balls (3 dof)', 'rotules (3 ddl)')],
      help: {
        en: 'a skeleton keeps its own: hinges at knees and elbows, balls elsewhere',
        fr: 'un squelette garde les siennes : charnières aux genoux et coudes, rotules ailleurs',
      },
    },
    {
      key: 'clip',
      label: { en: 'skeleton of the clip', fr: 'squelette du clip' },
      group: mech,
      help: {
        en: 'the ragdoll chapter’s bodies, masses and inertias, from the clip’s first frame',
        fr: 'les corps, masses et inerties du chapitre poupées, depuis la première image du clip',
      },
    },
    {
      key: 'initial_angle',
      label: { en: 'initial angle of the root joint', fr: 'angle initial de la liaison racine' },
      group: mech,
    },
    { key: 'aba', label: { en: 'ABA (Featherstone, O(n))', fr: 'ABA (Featherstone, O(n))' }, group: methods },
    {
      key: 'baraff',
      label: { en: 'Baraff (multipliers, O(n))', fr: 'Baraff (multiplicateurs, O(n))' },
      group: methods,
    },
    {
      key: 'crba',
      label: { en: 'dense: CRBA + Cholesky, O(n³)', fr: 'dense : CRBA + Cholesky, O(n³)' },
      group: methods,
    },
    {
      key: 'rapier_multibody',
      label: { en: 'rapier multibody joints', fr: 'liaisons multicorps rapier' },
      group: methods,
    },
    {
      key: 'rapier_impulse',
      label: { en: 'rapier impulse joints', fr: 'liaisons par impulsions rapier' },
      group: methods,
    },
    {
      key: 'integrator',
      label: { en: 'integrator', fr: 'intégrateur' },
      group: sim,
      options: [opt('symplectic_euler', 'symplectic Euler', 'Euler symplectique'), opt('rk4', 'RK4')],
      help: {
        en: 'of ABA, Baraff and the dense solve (rapier has its own)',
        fr: 'd’ABA, de Baraff et de la résolution dense (rapier a le sien)',
      },
    },
    { key: 'dt', label: { en: 'time step h', fr: 'pas de temps h' }, group: sim },
    { key: 'gravity', label: { en: 'gravity g', fr: 'gravité g' }, group: sim },
    { key: 'damping', label: { en: 'joint damping b', fr: 'amortissement articulaire b' }, group: sim },
    {
      key: 'iterations',
      label: { en: 'rapier solver iterations', fr: 'itérations du solveur rapier' },
      group: sim,
    },
    {
      key: 'stabilise',
      label: { en: 'stabilisation', fr: 'stabilisation' },
      group: baraffG,
      options: [
        opt('none', 'none (the joints drift apart)', 'aucune (les liaisons se séparent)'),
        opt('baumgarte', 'Baumgarte (C̈ + 2βĊ + β²C = 0)', 'Baumgarte (C̈ + 2βĊ + β²C = 0)'),
        opt('post', 'projection after each step', 'projection après chaque pas'),
      ],
    },
    { key: 'beta', label: { en: 'Baumgarte rate β', fr: 'taux de Baumgarte β' }, group: baraffG },
    { key: 'ground', label: { en: 'penalty ground', fr: 'sol par pénalité' }, group: groundG },
    { key: 'ground_height', label: { en: 'ground height', fr: 'hauteur du sol' }, group: groundG },
    { key: 'ground_stiffness', label: { en: 'ground stiffness k', fr: 'raideur du sol k' }, group: groundG },
  ],
  explanation: {
    en: `<p>Every method below moves the same mechanism from the same state; the scene draws them over each other, the plots compare their energy, their joint drift and their cost.</p>
<p><b>Reduced coordinates.</b> The state is the joint coordinates $q$ and rates $\\dot q$; the equations of motion are $$H(q)\\,\\ddot q + C(q, \\dot q) = \\tau,$$ with $H$ the joint-space mass matrix and $C$ the Coriolis, centrifugal and gravity terms. Joints cannot come apart: the joint drift of these methods is exactly 0.</p>
<p><b>Dense (CRBA + Cholesky).</b> The composite-rigid-body algorithm assembles $H$ ($O(n^2)$), the recursive Newton–Euler algorithm gives $C$ ($O(n)$), and $\\ddot q = H^{-1}(\\tau - C)$ by a Cholesky factorisation $H = LL^\\top$: $O(n^3)$, the slope 3 of the cost plot (2 when the $n^2$ assembly dominates).</p>
<p><b>Featherstone’s articulated-body algorithm (ABA)</b> never forms $H$: three passes over the tree, $O(n)$. In spatial (6-D) vectors, with \${}^iX_{\\lambda}$ the transform from parent $\\lambda(i)$ to body $i$ and $S_i$ the joint’s motion subspace:</p>
<p>1. outward, velocities and bias terms: $$v_i = {}^iX_{\\lambda}\\, v_{\\lambda} + S_i\\, \\dot q_i, \\qquad c_i = v_i \\times S_i \\dot q_i, \\qquad I^A_i = I_i, \\quad p^A_i = v_i \\times^{*} I_i v_i - f^{ext}_i;$$</p>
<p>2. inward, the articulated inertias: $$U_i = I^A_i S_i, \\quad D_i = S_i^\\top U_i, \\quad u_i = \\tau_i - S_i^\\top p^A_i,$$ $$I^a_i = I^A_i - U_i D_i^{-1} U_i^\\top, \\qquad p^a_i = p^A_i + I^a_i c_i + U_i D_i^{-1} u_i,$$ added to the parent: $I^A_{\\lambda} \\mathrel{+}= {}^{\\lambda}X_i^{*}\\, I^a_i\\, {}^iX_{\\lambda}$, $p^A_{\\lambda} \\mathrel{+}= {}^{\\lambda}X_i^{*}\\, p^a_i$;</p>
<p>3. outward, the accelerations: $$a'_i = {}^iX_{\\lambda}\\, a_{\\lambda} + c_i, \\qquad \\ddot q_i = D_i^{-1}\\,(u_i - U_i^\\top a'_i), \\qquad a_i = a'_i + S_i \\ddot q_i.$$ $D_i$ is 1×1 for a hinge, 3×3 for a ball.</p>
<p><b>Baraff’s Lagrange multipliers</b> (1996) keep every body free (maximal coordinates, 6 per body) and hold the joints with constraints $C(x) = 0$, $J v = 0$: $$\\begin{bmatrix} M & J^\\top \\\\ J & 0 \\end{bmatrix} \\begin{bmatrix} a \\\\ -\\lambda \\end{bmatrix} = \\begin{bmatrix} f \\\\ -\\dot J v \\end{bmatrix}.$$ The matrix is sparse with the mechanism’s tree structure: ordered leaves first, its $L^\\top D L$ factorisation has no fill-in, so the solve is $O(n)$ too. The constraints hold only to the integration error: the anchors drift apart (the joint-drift plot) unless corrected.</p>
<p><b>Baumgarte stabilisation</b> replaces $\\ddot C = 0$ by $$\\ddot C + 2\\beta\\,\\dot C + \\beta^2 C = 0,$$ a critically damped spring pulling the drift back at rate $\\beta$ (stable while $\\beta h$ stays well below 1); <b>post</b> projects positions and velocities back onto the constraints after each step.</p>
<p><b>rapier</b>: its multibody joints are reduced coordinates (it forms and factorises the mass matrix, $O(n^3)$); its impulse joints are maximal coordinates solved iteratively ($k$ iterations), so they drift like Baraff’s.</p>
<p><b>Integrators</b> (chapter 1): symplectic Euler $\\dot q_{n+1} = \\dot q_n + h\\,\\ddot q(q_n, \\dot q_n)$, $q_{n+1} = q_n + h\\,\\dot q_{n+1}$ keeps the energy error bounded and oscillating; RK4’s error is far smaller but drifts slowly. <b>Cost against n</b> times each method alone on chains of 1 to 200 links and fits the slope of $\\log(\\text{ms}) $ against $\\log n$ between 25 and 200.</p>`,
    fr: `<p>Chaque méthode ci-dessous fait évoluer le même mécanisme depuis le même état ; la scène les superpose, les courbes comparent leur énergie, la dérive de leurs liaisons et leur coût.</p>
<p><b>Coordonnées réduites.</b> L’état est formé des coordonnées articulaires $q$ et de leurs vitesses $\\dot q$ ; les équations du mouvement sont $$H(q)\\,\\ddot q + C(q, \\dot q) = \\tau,$$ avec $H$ la matrice de masse articulaire et $C$ les termes de Coriolis, centrifuges et de gravité. Les liaisons ne peuvent pas se séparer : la dérive de ces méthodes est exactement nulle.</p>
<p><b>Dense (CRBA + Cholesky).</b> L’algorithme des corps rigides composites assemble $H$ ($O(n^2)$), l’algorithme de Newton–Euler récursif donne $C$ ($O(n)$), puis $\\ddot q = H^{-1}(\\tau - C)$ par une factorisation de Cholesky $H = LL^\\top$ : $O(n^3)$, la pente 3 de la courbe de coût (2 quand l’assemblage en $n^2$ domine).</p>
<p><b>L’algorithme des corps articulés de Featherstone (ABA)</b> ne forme jamais $H$ : trois passes sur l’arbre, $O(n)$. En vecteurs spatiaux (6-D), avec \${}^iX_{\\lambda}$ la transformation du parent $\\lambda(i)$ vers le corps $i$ et $S_i$ le sous-espace de mouvement de la liaison :</p>
<p>1. vers l’extérieur, vitesses et termes de biais : $$v_i = {}^iX_{\\lambda}\\, v_{\\lambda} + S_i\\, \\dot q_i, \\qquad c_i = v_i \\times S_i \\dot q_i, \\qquad I^A_i = I_i, \\quad p^A_i = v_i \\times^{*} I_i v_i - f^{ext}_i ;$$</p>
<p>2. vers l’intérieur, les inerties articulées : $$U_i = I^A_i S_i, \\quad D_i = S_i^\\top U_i, \\quad u_i = \\tau_i - S_i^\\top p^A_i,$$ $$I^a_i = I^A_i - U_i D_i^{-1} U_i^\\top, \\qquad p^a_i = p^A_i + I^a_i c_i + U_i D_i^{-1} u_i,$$ ajoutées au parent : $I^A_{\\lambda} \\mathrel{+}= {}^{\\lambda}X_i^{*}\\, I^a_i\\, {}^iX_{\\lambda}$, $p^A_{\\lambda} \\mathrel{+}= {}^{\\lambda}X_i^{*}\\, p^a_i$ ;</p>
<p>3. vers l’extérieur, les accélérations : $$a'_i = {}^iX_{\\lambda}\\, a_{\\lambda} + c_i, \\qquad \\ddot q_i = D_i^{-1}\\,(u_i - U_i^\\top a'_i), \\qquad a_i = a'_i + S_i \\ddot q_i.$$ $D_i$ est 1×1 pour une charnière, 3×3 pour une rotule.</p>
<p><b>Les multiplicateurs de Lagrange de Baraff</b> (1996) laissent chaque corps libre (coordonnées maximales, 6 par corps) et tiennent les liaisons par des contraintes $C(x) = 0$, $J v = 0$ : $$\\begin{bmatrix} M & J^\\top \\\\ J & 0 \\end{bmatrix} \\begin{bmatrix} a \\\\ -\\lambda \\end{bmatrix} = \\begin{bmatrix} f \\\\ -\\dot J v \\end{bmatrix}.$$ La matrice est creuse, de la structure d’arbre du mécanisme : ordonnée feuilles d’abord, sa factorisation $L^\\top D L$ ne crée aucun remplissage, et la résolution est elle aussi en $O(n)$. Les contraintes ne tiennent qu’à l’erreur d’intégration près : les ancres se séparent (courbe de dérive) sans correction.</p>
<p><b>La stabilisation de Baumgarte</b> remplace $\\ddot C = 0$ par $$\\ddot C + 2\\beta\\,\\dot C + \\beta^2 C = 0,$$ un ressort à amortissement critique qui ramène la dérive au taux $\\beta$ (stable tant que $\\beta h$ reste bien inférieur à 1) ; <b>projection</b> ramène positions et vitesses sur les contraintes après chaque pas.</p>
<p><b>rapier</b> : ses liaisons multicorps sont en coordonnées réduites (il forme et factorise la matrice de masse, $O(n^3)$) ; ses liaisons par impulsions sont en coordonnées maximales résolues itérativement ($k$ itérations) : elles dérivent comme celles de Baraff.</p>
<p><b>Intégrateurs</b> (chapitre 1) : Euler symplectique $\\dot q_{n+1} = \\dot q_n + h\\,\\ddot q(q_n, \\dot q_n)$, $q_{n+1} = q_n + h\\,\\dot q_{n+1}$ garde une erreur d’énergie bornée et oscillante ; celle de RK4 est bien plus petite mais dérive lentement. <b>Coût selon n</b> chronomètre chaque méthode seule sur des chaînes de 1 à 200 maillons et ajuste la pente de $\\log(\\text{ms})$ selon $\\log n$ entre 25 et 200.</p>`,
  },
};
