import type { DemoMeta } from '../../app/types';

const play = { en: 'Playback', fr: 'Lecture' };
const view = { en: 'Display', fr: 'Affichage' };
const units = { en: 'Units and axes', fr: 'Unités et axes' };
const opt = (value: string, en: string, fr = en) => ({ value, label: { en, fr } });

export const meta: DemoMeta = {
  id: 'mocap',
  chapter: 5,
  slides: '2, 19–20',
  title: { en: 'Motion capture (BVH)', fr: 'Capture de mouvement (BVH)' },
  summary: {
    en: 'Load any BVH file, forward kinematics, playback, scrubbing, export; the skeleton drawn as capsules.',
    fr: 'Charger un fichier BVH, cinématique directe, lecture, export ; le squelette en capsules.',
  },
  status: 'ready',
  params: [
    {
      key: 'clip',
      label: { en: 'library clip', fr: 'clip de la bibliothèque' },
      group: play,
      help: {
        en: 'DeepMimic humanoid clips from the pybullet wheel, converted to BVH at set-up',
        fr: 'clips DeepMimic du paquet pybullet, convertis en BVH à l’installation',
      },
    },
    {
      key: 'speed',
      label: { en: 'speed', fr: 'vitesse' },
      group: play,
    },
    {
      key: 'loop',
      label: { en: 'loop', fr: 'boucle' },
      group: play,
      help: {
        en: 'with root motion: each cycle starts where the last one ended',
        fr: 'avec déplacement de la racine : chaque cycle repart où le précédent finit',
      },
    },
    {
      key: 'interpolate',
      label: { en: 'slerp between frames', fr: 'slerp entre les images' },
      group: play,
    },
    {
      key: 'radius',
      label: { en: 'bone radius', fr: 'rayon des os' },
      group: view,
    },
    {
      key: 'frames',
      label: { en: 'joint frames', fr: 'repères des articulations' },
      group: view,
    },
    {
      key: 'follow',
      label: { en: 'camera follows the root', fr: 'la caméra suit la racine' },
      group: view,
    },
    {
      key: 'trails',
      label: { en: 'trails', fr: 'traces' },
      group: view,
      options: [
        opt('none', 'none', 'aucune'),
        opt('ends', 'end sites (hands, feet, head)', 'extrémités (mains, pieds, tête)'),
        opt('root', 'root', 'racine'),
        opt('all', 'all joints', 'toutes les articulations'),
      ],
    },
    {
      key: 'unit',
      label: { en: 'unit', fr: 'unité' },
      group: units,
      options: [
        opt('auto', 'detect', 'détecter'),
        opt('m', 'm'),
        opt('cm', 'cm'),
        opt('mm', 'mm'),
        opt('inch', 'inch', 'pouce'),
        opt('cmu', 'CMU (1/0.45 inch)', 'CMU (1/0.45 pouce)'),
      ],
    },
    {
      key: 'up',
      label: { en: 'up axis', fr: 'axe vertical' },
      group: units,
      options: [opt('auto', 'detect', 'détecter'), opt('Y', 'Y'), opt('Z', 'Z')],
    },
  ],
  explanation: {
    en: `<p>A BVH file holds a joint hierarchy (each joint: an <b>OFFSET</b> from its parent and a list of <b>CHANNELS</b>) and one line of channel values per frame.</p>
<p>Local transform of joint $j$: $M_j = T(t_j)\\,R_j$ with $R_j = R_{a_1}(\\theta_1) R_{a_2}(\\theta_2) R_{a_3}(\\theta_3)$ in the order the channels are listed (e.g. Z X Y), and $t_j$ the offset, whose axes with a position channel take the channel's value.</p>
<p><b>Forward kinematics</b> (slide 20), from the root down: $$R^w_j = R^w_{p(j)} R_j,\\qquad x_j = x_{p(j)} + R^w_{p(j)}\\, t_j.$$</p>
<p>Between frames the rotations are interpolated by <b>slerp</b> of quaternions, $q(u) = \\frac{\\sin((1-u)\\Omega)}{\\sin\\Omega} q_0 + \\frac{\\sin(u\\Omega)}{\\sin\\Omega} q_1$, the translations linearly.</p>
<p>Units and the vertical axis are detected from the skeleton (cm, m, inch, CMU units; Y-up or Z-up) and can be overridden. Files are read locally, never uploaded; large files are parsed in a worker with progress.</p>`,
    fr: `<p>Un fichier BVH contient une hiérarchie d’articulations (chacune : un <b>OFFSET</b> depuis son parent et une liste de <b>CHANNELS</b>) et une ligne de valeurs par image.</p>
<p>Transformation locale de l’articulation $j$ : $M_j = T(t_j)\\,R_j$ avec $R_j = R_{a_1}(\\theta_1) R_{a_2}(\\theta_2) R_{a_3}(\\theta_3)$ dans l’ordre des canaux (p. ex. Z X Y), et $t_j$ l’offset, dont les axes dotés d’un canal de position prennent la valeur du canal.</p>
<p><b>Cinématique directe</b> (diapo 20), de la racine vers les feuilles : $$R^w_j = R^w_{p(j)} R_j,\\qquad x_j = x_{p(j)} + R^w_{p(j)}\\, t_j.$$</p>
<p>Entre deux images, les rotations sont interpolées par <b>slerp</b> de quaternions, $q(u) = \\frac{\\sin((1-u)\\Omega)}{\\sin\\Omega} q_0 + \\frac{\\sin(u\\Omega)}{\\sin\\Omega} q_1$, les translations linéairement.</p>
<p>Les unités et l’axe vertical sont détectés (cm, m, pouce, unités CMU ; Y ou Z vertical) et peuvent être imposés. Les fichiers sont lus localement, jamais envoyés ; les gros fichiers sont lus dans un worker avec progression.</p>`,
  },
};
