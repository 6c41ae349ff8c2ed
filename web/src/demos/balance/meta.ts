import type { DemoMeta, Text } from '../../app/types';

const l = (en: string, fr: string): Text => ({ en, fr });
const opt = (value: string, en: string, fr = en) => ({ value, label: { en, fr } });
const ctrl = l('Balance controller', 'Contrôleur d’équilibre');
const ankle = l('Ankle strategy', 'Stratégie de cheville');
const hip = l('Hip strategy (virtual force)', 'Stratégie de hanche (force virtuelle)');
const step = l('Stepping', 'Faire un pas');
const optG = l('Optimisation', 'Optimisation');
const fsm = l('Stand on one foot (state machine)', 'Tenir sur un pied (machine à états)');
const pushG = l('Push (button, key p, or click a body)', 'Poussée (bouton, touche p, ou clic sur un corps)');
const pd = l('PD (chapter 8’s gains)', 'PD (gains du chapitre 8)');
const sim = l('Ground, simulation and falls', 'Sol, simulation et chutes');

export const meta: DemoMeta = {
  id: 'balance',
  chapter: 10,
  slides: '31–32',
  title: { en: 'Balance', fr: 'Équilibre' },
  summary: {
    en: 'Centre of mass, support polygon, centre of pressure and capture point on the DeepMimic ragdoll standing under five balance controllers; the slide’s state machine stands on one foot; push it and measure.',
    fr: 'Centre de masse, polygone de sustentation, centre de pression et point de capture sur la poupée DeepMimic debout sous cinq contrôleurs d’équilibre ; la machine à états de la diapo tient sur un pied ; poussez-la et mesurez.',
  },
  status: 'ready',
  params: [
    {
      key: 'controller',
      label: l('controller', 'contrôleur'),
      group: ctrl,
      options: [
        opt('none', 'none (PD hold only)', 'aucun (maintien PD seul)'),
        opt('ankle', 'ankle strategy', 'stratégie de cheville'),
        opt('hip', 'hip strategy (+ ankle)', 'stratégie de hanche (+ cheville)'),
        opt('step', 'stepping (+ hip, ankle)', 'pas (+ hanche, cheville)'),
        opt('optimise', 'optimisation (slides)', 'optimisation (diapos)'),
      ],
    },
    {
      key: 'control_every',
      label: l('control every n steps', 'contrôle toutes les n étapes'),
      group: ctrl,
      help: l('the PD runs every step', 'le PD tourne à chaque pas'),
    },
    {
      key: 'ankle_kp',
      label: l('COM acceleration per metre of offset', 'accélération du CdM par mètre d’écart'),
      group: ankle,
      help: l(
        'the COP the ankles make: p = pG + (kp·e + kd·v)/ω²',
        'le CdP que font les chevilles : p = pG + (kp·e + kd·v)/ω²',
      ),
    },
    { key: 'ankle_kd', label: l('… per m/s of COM velocity', '… par m/s de vitesse du CdM'), group: ankle },
    {
      key: 'cop_margin',
      label: l('keep the COP this far inside the sole', 'garder le CdP à cette distance du bord'),
      group: ankle,
    },
    { key: 'hip_kp', label: l('virtual force kp', 'force virtuelle kp'), group: hip },
    { key: 'hip_kd', label: l('virtual force kd', 'force virtuelle kd'), group: hip },
    { key: 'hip_bend', label: l('largest trunk bend', 'flexion du tronc maximale'), group: hip },
    {
      key: 'step_threshold',
      label: l('step when capture margin <', 'pas quand la marge de capture <'),
      group: step,
    },
    { key: 'step_duration', label: l('swing time', 'durée du balancement'), group: step },
    { key: 'step_height', label: l('foot clearance', 'hauteur du pied'), group: step },
    { key: 'step_max', label: l('longest step', 'pas le plus long'), group: step },
    {
      key: 'step_offset',
      label: l('land beyond the capture point by', 'se poser au-delà du point de capture de'),
      group: step,
    },
    { key: 'opt_iters', label: l('Gauss–Newton iterations', 'itérations de Gauss–Newton'), group: optG },
    { key: 'opt_lambda', label: l('weight λ of the pose deviation', 'poids λ de l’écart de pose'), group: optG },
    {
      key: 'opt_target',
      label: l('bring to the centre', 'amener au centre'),
      group: optG,
      options: [
        opt('capture', 'the capture point', 'le point de capture'),
        opt('com', 'the COM projection', 'la projection du CdM'),
      ],
    },
    {
      key: 'one_foot_leg',
      label: l('stay on', 'rester sur'),
      group: fsm,
      options: [opt('right', 'the right foot', 'le pied droit'), opt('left', 'the left foot', 'le pied gauche')],
    },
    { key: 'one_foot_hold', label: l('time on one foot', 'temps sur un pied'), group: fsm },
    { key: 'shift_rate', label: l('weight shift rate', 'vitesse du transfert de poids'), group: fsm },
    { key: 'push_force', label: l('push force', 'force de la poussée'), group: pushG },
    {
      key: 'push_direction',
      label: l('push direction', 'direction de la poussée'),
      group: pushG,
      help: l('0: forward, 90: to the right', '0 : vers l’avant, 90 : vers la droite'),
    },
    { key: 'push_duration', label: l('push duration', 'durée de la poussée'), group: pushG },
    {
      key: 'push_body',
      label: l('pushed body', 'corps poussé'),
      group: pushG,
      options: [
        opt('chest', 'chest', 'poitrine'),
        opt('pelvis', 'pelvis', 'bassin'),
        opt('neck', 'neck', 'cou'),
        opt('thigh_r', 'right thigh', 'cuisse droite'),
      ],
    },
    { key: 'pd_omega', label: l('natural frequency ω', 'pulsation propre ω'), group: pd },
    { key: 'pd_zeta', label: l('damping ratio ζ', 'amortissement ζ'), group: pd },
    { key: 'torque_scale', label: l('torque limits ×', 'limites de couple ×'), group: pd },
    { key: 'friction', label: l('friction μ', 'frottement μ'), group: sim },
    { key: 'ground_stiffness', label: l('ground stiffness', 'raideur du sol'), group: sim },
    { key: 'ground_damping', label: l('ground damping', 'amortissement du sol'), group: sim },
    { key: 'dt', label: l('time step', 'pas de temps'), group: sim },
    { key: 'gravity', label: l('gravity g', 'gravité g'), group: sim },
    {
      key: 'fall_fraction',
      label: l('a fall: COM below this share of its height', 'chute : CdM sous cette part de sa hauteur'),
      group: sim,
    },
    { key: 'noise', label: l('initial noise', 'bruit initial'), group: sim },
    { key: 'seed', label: l('noise seed', 'graine du bruit'), group: sim },
  ],
  explanation: {
    en: `<p><b>Is it going to fall?</b> The slide’s indicator compares the <b>centre of mass</b> $p_G = \\sum_i m_i\\,p_i / M$, projected on the ground, with the <b>support polygon</b>, the convex hull of the foot points in contact (drawn on the ground, and in the top view). Standing still, the body is balanced while the projection lies inside; the <b>margin</b> is its signed distance to the polygon’s edge (positive inside).</p>
<p>The <b>centre of pressure</b> $p_{CoP} = \\sum_k f_k\\,p_k / \\sum_k f_k$ (the contact forces $f_k$ at the contact points $p_k$) always lies inside the polygon: the feet can only push. Moving, the body needs more than the projection: the <b>capture point</b> of the linear inverted pendulum, $$p_C = p_G + \\frac{\\dot p_G}{\\omega}, \\qquad \\omega = \\sqrt{g/h},$$ is where the centre of pressure must go for the body to come to rest over it. Inside the polygon, the feet can get it there; outside, only a step can.</p>
<p><b>Controllers</b> (each adds to the one before, except optimisation):</p>
<ul><li><b>none</b>: PD towards the standing pose, $\\tau = k_p(\\theta_d - \\theta) - k_d\\dot\\theta$, with chapter 8’s gains $k_p = \\omega^2 I$, $k_d = 2\\zeta\\omega I$;</li>
<li><b>ankle</b>: the planted ankles put the centre of pressure where the inverted pendulum $\\ddot p_G = \\omega^2 (p_G - p_{CoP})$ needs it to bring the centre of mass back, $$p_{CoP} = p_G + \\frac{k_p\\,e + k_d\\,\\dot p_G}{\\omega^2},$$ $e$ the offset from the feet’s centre, kept a margin inside the sole (past its edge the foot would tip);</li>
<li><b>hip</b>: a virtual force on the centre of mass, $F = -M\\,(k_p\\,e + k_d\\,\\dot p_G)$, made by the joints above the planted feet through the transposed Jacobian of the centre of mass, $\\tau = J_G^T F$, and what the soles cannot hold bends the trunk at the hips toward the fall;</li>
<li><b>step</b>: when the capture point leaves the polygon, the freer foot swings to land under it;</li>
<li><b>optimisation</b> (the slides’ approach): at each control step a few Gauss–Newton iterations choose the trunk, arm and free-leg targets $\\theta$ that minimise $$\\|c - p(\\theta)\\|^2 + \\lambda\\,\\|\\theta - \\theta_{stand}\\|^2,$$ $p$ the capture point (or the projection), linearised through the Jacobian; its objective per iteration is plotted.</li></ul>
<p><b>The state machine</b> of the slide stands on one foot: double support (trunk and arms keep balance) → shift the weight over the stance foot → lift the other → single support (arms, trunk and the free leg keep balance) → put it down → double support. The panel shows the state and what it minimises.</p>
<p><b>What to try.</b> Push it (the button, the key p, or click a body part) with the controller set to none, then ankle, hip, step: the push test finds, per direction, the largest 0.2 s push each one recovers from, drawn as a polar plot. Watch the capture point leave the polygon just before a fall.</p>`,
    fr: `<p><b>Va-t-il tomber ?</b> L’indicateur de la diapo compare le <b>centre de masse</b> $p_G = \\sum_i m_i\\,p_i / M$, projeté au sol, au <b>polygone de sustentation</b>, l’enveloppe convexe des points des pieds en contact (tracé au sol, et dans la vue de dessus). À l’arrêt, le corps est en équilibre tant que la projection est dedans ; la <b>marge</b> est sa distance signée au bord du polygone (positive dedans).</p>
<p>Le <b>centre de pression</b> $p_{CdP} = \\sum_k f_k\\,p_k / \\sum_k f_k$ (les forces de contact $f_k$ aux points $p_k$) est toujours dans le polygone : les pieds ne peuvent que pousser. En mouvement, la projection ne suffit plus : le <b>point de capture</b> du pendule inversé linéaire, $$p_C = p_G + \\frac{\\dot p_G}{\\omega}, \\qquad \\omega = \\sqrt{g/h},$$ est l’endroit où le centre de pression doit aller pour que le corps s’arrête au-dessus. Dans le polygone, les pieds peuvent l’y mettre ; dehors, seul un pas le peut.</p>
<p><b>Contrôleurs</b> (chacun s’ajoute au précédent, sauf l’optimisation) :</p>
<ul><li><b>aucun</b> : PD vers la pose debout, $\\tau = k_p(\\theta_d - \\theta) - k_d\\dot\\theta$, avec les gains du chapitre 8, $k_p = \\omega^2 I$, $k_d = 2\\zeta\\omega I$ ;</li>
<li><b>cheville</b> : les chevilles posées mettent le centre de pression là où le pendule inversé $\\ddot p_G = \\omega^2 (p_G - p_{CdP})$ en a besoin pour ramener le centre de masse, $$p_{CdP} = p_G + \\frac{k_p\\,e + k_d\\,\\dot p_G}{\\omega^2},$$ $e$ l’écart au centre des pieds, gardé à une marge du bord de la semelle (au-delà, le pied basculerait) ;</li>
<li><b>hanche</b> : une force virtuelle sur le centre de masse, $F = -M\\,(k_p\\,e + k_d\\,\\dot p_G)$, produite par les articulations au-dessus des pieds posés par la transposée du jacobien du centre de masse, $\\tau = J_G^T F$, et ce que les semelles ne peuvent tenir fléchit le tronc aux hanches vers la chute ;</li>
<li><b>pas</b> : quand le point de capture sort du polygone, le pied le plus libre part se poser dessous ;</li>
<li><b>optimisation</b> (l’approche des diapos) : à chaque pas de contrôle, quelques itérations de Gauss–Newton choisissent les cibles du tronc, des bras et de la jambe libre $\\theta$ qui minimisent $$\\|c - p(\\theta)\\|^2 + \\lambda\\,\\|\\theta - \\theta_{debout}\\|^2,$$ $p$ le point de capture (ou la projection), linéarisé par le jacobien ; son objectif par itération est tracé.</li></ul>
<p><b>La machine à états</b> de la diapo tient sur un pied : double appui (tronc et bras gardent l’équilibre) → transfert du poids sur le pied d’appui → lever l’autre → appui simple (bras, tronc et jambe libre gardent l’équilibre) → le reposer → double appui. Le panneau montre l’état et ce qu’il minimise.</p>
<p><b>À essayer.</b> Poussez-la (le bouton, la touche p, ou un clic sur un corps) avec le contrôleur à aucun, puis cheville, hanche, pas : le test de poussées trouve, par direction, la plus forte poussée de 0,2 s dont chacun se remet, tracée en diagramme polaire. Regardez le point de capture sortir du polygone juste avant une chute.</p>`,
  },
};
