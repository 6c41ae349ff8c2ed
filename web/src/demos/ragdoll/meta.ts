import type { DemoMeta } from '../../app/types';

const clipG = { en: 'Clip and hand-over', fr: 'Clip et relâchement' };
const world = { en: 'World', fr: 'Monde' };
const body = { en: 'Ragdoll', fr: 'Poupée' };
const view = { en: 'Display', fr: 'Affichage' };
const opt = (value: string, en: string, fr = en) => ({ value, label: { en, fr } });

export const meta: DemoMeta = {
  id: 'ragdoll',
  chapter: 6,
  slides: '21–24',
  title: { en: 'Ragdolls from the mocap skeleton', fr: 'Poupées de chiffon depuis le squelette' },
  summary: {
    en: 'Capsules, ball and hinge joints built from the skeleton (rapier3d); go limp from any frame of the mocap, impulse or multibody joints.',
    fr: 'Capsules, rotules et charnières construites depuis le squelette (rapier3d) ; relâcher depuis n’importe quelle image, liaisons par impulsions ou multicorps.',
  },
  status: 'ready',
  params: [
    {
      key: 'clip',
      label: { en: 'library clip', fr: 'clip de la bibliothèque' },
      group: clipG,
      help: {
        en: 'DeepMimic humanoid clips (pybullet, zlib licence), as in the mocap chapter',
        fr: 'clips DeepMimic (pybullet, licence zlib), comme au chapitre mocap',
      },
    },
    {
      key: 'limp_at',
      label: { en: 'go limp automatically at', fr: 'relâcher automatiquement à' },
      group: clipG,
      help: {
        en: 'mocap time of the automatic hand-over after a reset; the button goes limp at any moment',
        fr: 'instant du relâchement automatique après une remise à zéro ; le bouton relâche à tout moment',
      },
    },
    {
      key: 'drop_height',
      label: { en: 'drop height', fr: 'hauteur de chute' },
      group: clipG,
    },
    {
      key: 'formulation',
      label: { en: 'joints', fr: 'liaisons' },
      group: world,
      options: [
        opt('impulse', 'impulse joints (maximal coordinates)', 'liaisons par impulsions (coordonnées maximales)'),
        opt('multibody', 'multibody (reduced coordinates)', 'multicorps (coordonnées réduites)'),
      ],
    },
    {
      key: 'gravity',
      label: { en: 'gravity g', fr: 'gravité g' },
      group: world,
    },
    {
      key: 'friction',
      label: { en: 'friction μ', fr: 'frottement μ' },
      group: world,
    },
    {
      key: 'restitution',
      label: { en: 'restitution e', fr: 'restitution e' },
      group: world,
    },
    {
      key: 'iterations',
      label: { en: 'solver iterations', fr: 'itérations du solveur' },
      group: world,
    },
    {
      key: 'damping',
      label: { en: 'angular damping', fr: 'amortissement angulaire' },
      group: world,
    },
    {
      key: 'stairs',
      label: { en: 'stairs', fr: 'escalier' },
      group: world,
    },
    {
      key: 'obstacles',
      label: { en: 'obstacles', fr: 'obstacles' },
      group: world,
    },
    {
      key: 'radius_scale',
      label: { en: 'capsule radius scale', fr: 'échelle des rayons' },
      group: body,
    },
    {
      key: 'ball_speed',
      label: { en: 'ball speed', fr: 'vitesse des balles' },
      group: body,
    },
    {
      key: 'ball_mass',
      label: { en: 'ball mass', fr: 'masse des balles' },
      group: body,
    },
    {
      key: 'limits',
      label: { en: 'joint limits drawn', fr: 'limites articulaires' },
      group: view,
      options: [
        opt('none', 'none', 'aucune'),
        opt('selected', 'clicked joint', 'articulation cliquée'),
        opt('all', 'all joints', 'toutes'),
      ],
    },
  ],
  explanation: {
    en: `<p>The ragdoll is built from the skeleton: one <b>capsule</b> per body along its bone (radius from a per-segment table × the slider), masses from the <b>anthropometric</b> segment fractions of de Leva (1996) when the joint names map to a human, from capsule volume × density otherwise; inertias of solid capsules. Zero-length bones and fingers merge into their parent body.</p>
<p>Joints: <b>ball</b> joints with swing limits about the joint frame's x and z and a twist limit about its y (the bone) at hips, shoulders, spine, neck, ankles; <b>hinges</b> at knees and elbows (axis from the skeleton: the clip's own axis for one-channel joints, else the body's lateral axis). Adjacent bodies, siblings and pairs that overlap at rest do not collide.</p>
<p>Two formulations (slide 23): <b>impulse joints</b> keep every body free (maximal coordinates, $6n$ unknowns) and solve the joint constraints $C(q)=0$ for impulses, the Lagrange-multiplier family (Baraff 1996) — the joints can <i>drift</i> apart; <b>multibody joints</b> use the joint angles themselves (reduced coordinates, the family of Featherstone's articulated bodies): nothing can drift. rapier solves them through the joint-space mass matrix $M(q)$, $n \\times n$ for $n$ joint coordinates, assembled and factored in every substep ($O(n^3)$), where Bullet's articulated-body algorithm is $O(n)$: here the multibody step is the slower one. The plots show the drift $\\max_j |x^{p}_j - x^{c}_j|$ and the step time of the chosen formulation.</p>
<p><b>Go limp</b> hands over from the mocap to the simulation: each body takes the clip's pose and its finite-difference velocities $v = (x(t+h)-x(t-h))/2h$, $\\omega = \\log(q(t+h)\\,q(t-h)^{-1})/2h$, so nothing pops. Click the ragdoll to throw a ball along the picking ray (and select the joint whose limits are drawn). A non-finite or runaway state pauses the demo with an explanation.</p>`,
    fr: `<p>La poupée est construite depuis le squelette : une <b>capsule</b> par corps le long de son os (rayon d’une table par segment × le curseur), masses des fractions <b>anthropométriques</b> de de Leva (1996) quand les noms des articulations correspondent à un humain, sinon volume × densité ; inerties de capsules pleines. Les os de longueur nulle et les doigts sont fusionnés dans le corps parent.</p>
<p>Liaisons : <b>rotules</b> avec limites de balancement autour des axes x et z du repère de liaison et de torsion autour de y (l’os) aux hanches, épaules, colonne, cou, chevilles ; <b>charnières</b> aux genoux et coudes (axe tiré du squelette : l’axe du clip pour les articulations à un canal, sinon l’axe latéral du corps). Les corps adjacents, les frères et les paires qui se recouvrent au repos ne se touchent pas.</p>
<p>Deux formulations (diapo 23) : les <b>liaisons par impulsions</b> laissent chaque corps libre (coordonnées maximales, $6n$ inconnues) et résolvent les contraintes $C(q)=0$ en impulsions, la famille des multiplicateurs de Lagrange (Baraff 1996) — les liaisons peuvent <i>dériver</i> ; les <b>liaisons multicorps</b> utilisent les angles articulaires eux-mêmes (coordonnées réduites, la famille des corps articulés de Featherstone) : rien ne peut dériver. rapier les résout par la matrice de masse articulaire $M(q)$, $n \\times n$ pour $n$ coordonnées, assemblée et factorisée à chaque sous-pas ($O(n^3)$), là où l'algorithme des corps articulés de Bullet est en $O(n)$ : ici, le pas multicorps est le plus lent. Les courbes montrent la dérive $\\max_j |x^{p}_j - x^{c}_j|$ et le temps de pas de la formulation choisie.</p>
<p><b>Relâcher</b> passe de la capture à la simulation : chaque corps prend la pose du clip et ses vitesses par différences finies $v = (x(t+h)-x(t-h))/2h$, $\\omega = \\log(q(t+h)\\,q(t-h)^{-1})/2h$, sans saut. Cliquez la poupée pour lancer une balle le long du rayon (et choisir l’articulation dont les limites sont dessinées). Un état non fini ou emballé met la démo en pause avec une explication.</p>`,
  },
};
