import type { DemoMeta, ParamLabel, Text } from '../../app/types';

const gaitG = { en: 'Gait', fr: 'Allure' };
const ctrl = { en: 'Controller', fr: 'Contrôleur' };
const ablation = { en: 'Ablations: why it works', fr: 'Ablations : pourquoi ça marche' };
const ground = { en: 'Ground and terrain', fr: 'Sol et terrain' };
const pushG = { en: 'Push (button or key p)', fr: 'Poussée (bouton ou touche p)' };
const sim = { en: 'Simulation and falls', fr: 'Simulation et chutes' };
const opt = (value: string, en: string, fr = en) => ({ value, label: { en, fr } });
const l = (en: string, fr: string): Text => ({ en, fr });

/** The ten sliders of row k of the FSM (states k and k + N). */
function rowParams(k: number): ParamLabel[] {
  const used = [
    l('', ''),
    l(' (not the fast run)', ' (pas la course rapide)'),
    l(' (skipping only)', ' (sautillé seulement)'),
  ][Math.min(k, 2)]!;
  const group = l(`State ${k} and its mirror${used.en}`, `État ${k} et son miroir${used.fr}`);
  const p = (f: string, label: Text, help?: Text): ParamLabel => ({
    key: `s${k}_${f}`,
    label,
    group,
    help,
    closed: true,
  });
  return [
    p('fc', l('ends at swing-foot contact', 'finit au contact du pied libre'), {
      en: 'off: ends after its dt',
      fr: 'sinon : finit après son dt',
    }),
    p('dt', l('duration dt', 'durée dt'), { en: 'when timed', fr: 'si minuté' }),
    p('cd', l('feedback gain cd (on d)', 'gain de rétroaction cd (sur d)')),
    p('cv', l('feedback gain cv (on v)', 'gain de rétroaction cv (sur v)')),
    p('tor', l('torso target (world)', 'cible du tronc (monde)')),
    p('swh', l('swing-hip target θd0 (world)', 'cible de la hanche libre θd0 (monde)')),
    p('swk', l('swing-knee target', 'cible du genou libre')),
    p('swa', l('swing-ankle target', 'cible de la cheville libre')),
    p('stk', l('stance-knee target', 'cible du genou d’appui')),
    p('sta', l('stance-ankle target', 'cible de la cheville d’appui')),
  ];
}

export const meta: DemoMeta = {
  id: 'simbicon',
  chapter: 11,
  slides: '33–34',
  title: { en: 'SIMBICON walking', fr: 'Marche SIMBICON' },
  summary: {
    en: 'The four-state SIMBICON walking controller with balance feedback on the paper’s planar biped: the twelve gaits of Table 1, cd, cv, pushes, slopes, a step down, ablations.',
    fr: 'Le contrôleur de marche SIMBICON à quatre états avec rétroaction d’équilibre, sur le bipède plan de l’article : les douze allures du tableau 1, cd, cv, poussées, pentes, marche descendante, ablations.',
  },
  status: 'ready',
  params: [
    {
      key: 'model',
      label: l('scene', 'scène'),
      group: gaitG,
      help: l(
        '3D: the paper’s 3D walk on the DeepMimic ragdoll (its own rows and gains)',
        '3D : la marche 3D de l’article sur la poupée DeepMimic (ses lignes et gains à elle)',
      ),
      options: [
        opt('2d', 'planar biped (the paper’s 2D model)', 'bipède plan (le modèle 2D de l’article)'),
        opt('3d', '3D ragdoll (the paper’s 3D walk)', 'poupée 3D (la marche 3D de l’article)'),
      ],
    },
    {
      key: 'gait',
      label: l('gait (Table 1)', 'allure (tableau 1)'),
      group: gaitG,
      help: { en: 'sets every state’s row to the paper’s values', fr: 'remet chaque état aux valeurs de l’article' },
      options: [
        opt('walk', 'walk', 'marche'),
        opt('in_place_walk', 'in-place walk', 'marche sur place'),
        opt('fast_walk', 'fast walk', 'marche rapide'),
        opt('highstep_walk', 'high-step walk', 'marche à pas hauts'),
        opt('half_bent_walk', 'half-bent walk', 'marche mi-fléchie'),
        opt('bent_walk', 'bent walk', 'marche fléchie'),
        opt('crouch_walk', 'crouch walk', 'marche accroupie'),
        opt('scissor_hop', 'scissor hop', 'saut en ciseaux'),
        opt('backwards_walk', 'backwards walk', 'marche arrière'),
        opt('run', 'run', 'course'),
        opt('fast_run', 'fast run', 'course rapide'),
        opt('skipping', 'skipping', 'sautillé'),
      ],
    },
    { key: 'kp', label: l('stiffness kp', 'raideur kp'), group: ctrl, help: l('every joint', 'chaque articulation') },
    { key: 'kd', label: l('damping kd', 'amortissement kd'), group: ctrl },
    { key: 'torque_limit', label: l('torque limit |τ|', 'couple max |τ|'), group: ctrl },
    {
      key: 'balance_feedback',
      label: l('balance feedback cd·d + cv·v', 'rétroaction d’équilibre cd·d + cv·v'),
      group: ablation,
      help: l('off: cd = cv = 0, it falls within a few steps', 'sinon : cd = cv = 0, il tombe en quelques pas'),
    },
    {
      key: 'world_frame',
      label: l('torso and swing hip in the world frame', 'tronc et hanche libre dans le repère du monde'),
      group: ablation,
      help: l('off: relative to their parent links', 'sinon : relatifs à leur segment parent'),
    },
    {
      key: 'stance_hip_rule',
      label: l('stance hip τ = −τtorso − τswing', 'hanche d’appui τ = −τtronc − τlibre'),
      group: ablation,
      help: l('off: a plain PD on the stance hip', 'sinon : un simple PD sur la hanche d’appui'),
    },
    { key: 'friction', label: l('friction μ', 'frottement μ'), group: ground },
    { key: 'ground_stiffness', label: l('ground stiffness', 'raideur du sol'), group: ground },
    { key: 'ground_damping', label: l('ground damping', 'amortissement du sol'), group: ground },
    { key: 'slope', label: l('slope', 'pente'), group: ground, help: l('positive uphill', 'positive en montée') },
    { key: 'slope_x', label: l('slope starts at x', 'début de la pente en x'), group: ground },
    { key: 'step_height', label: l('step-down height', 'hauteur de la marche descendante'), group: ground },
    { key: 'step_x', label: l('step-down at x', 'marche descendante en x'), group: ground },
    {
      key: 'push_force',
      label: l('push force', 'force de la poussée'),
      group: pushG,
      help: l('on the trunk', 'sur le tronc'),
    },
    { key: 'push_duration', label: l('push duration', 'durée de la poussée'), group: pushG },
    {
      key: 'push_direction',
      label: l('push direction', 'sens de la poussée'),
      group: pushG,
      options: [
        opt('forward', 'forward', 'vers l’avant'),
        opt('backward', 'backward', 'vers l’arrière'),
        opt('left', 'left (3D)', 'à gauche (3D)'),
        opt('right', 'right (3D)', 'à droite (3D)'),
      ],
    },
    {
      key: 'dt',
      label: l('time step h', 'pas de temps h'),
      group: sim,
      help: l('the paper: 0.1 ms', 'l’article : 0,1 ms'),
    },
    { key: 'gravity', label: l('gravity g', 'gravité g'), group: sim },
    { key: 'initial_speed', label: l('initial speed', 'vitesse initiale'), group: sim },
    { key: 'fall_height', label: l('a fall: hip below', 'chute : hanche sous'), group: sim },
    { key: 'fall_angle', label: l('a fall: trunk tilted beyond', 'chute : tronc incliné au-delà de'), group: sim },
    ...[0, 1, 2, 3].flatMap(rowParams),
  ],
  explanation: {
    en: `<p><b>SIMBICON</b> (Yin, Loken and van de Panne, SIGGRAPH 2007) makes a simulated biped walk with four ingredients: a finite-state machine, PD control towards target angles, a world-frame torso and swing hip, and one line of balance feedback.</p>
<p><b>The state machine.</b> Each state holds target angles for every joint. A walk has four: state 0 (leg A in stance, the swing leg lifts) lasts its $dt$; state 1 (the swing leg moves down) ends when the swing foot touches the ground; states 2 and 3 mirror them with the legs swapped. Table 1 of the paper gives one row per mirrored pair; the panel shows each row’s sliders.</p>
<p><b>PD control</b> at every joint: $$\\tau = k_p(\\theta_d - \\theta) - k_d\\,\\dot\\theta,$$ the same gains everywhere (the paper: $k_p = 300$ N·m/rad, $k_d = 30$ N·m·s/rad), every torque clamped to $|\\tau| \\le \\tau_{max}$.</p>
<p><b>World frame.</b> The torso and the swing hip are controlled in the world frame, not relative to their parent: $\\tau_{torso} = k_p(\\theta_{tor} - \\theta_{trunk}) - k_d\\,\\omega_{trunk}$ is a torque the hips must apply to the trunk. The stance hip supplies what the swing hip does not: $$\\tau_{stance} = -\\tau_{torso} - \\tau_{swing}.$$</p>
<p><b>Balance feedback</b> on the swing hip’s target: $$\\theta_d = \\theta_{d0} + c_d\\,d + c_v\\,v,$$ with $d$ the horizontal distance from the stance ankle to the centre of mass and $v$ the centre of mass’s horizontal velocity. Falling forward ($d, v > 0$) swings the leg further forward: the next step lands ahead and catches the body, as an inverted pendulum is caught by placing its foot.</p>
<p><b>What to try.</b> Switch the balance feedback off: it falls within a few steps. Push it (the button or the key p) and watch the next steps adapt; run the paper’s push test. Put the torso in the parent frame, or a plain PD on the stance hip, and see the trunk wobble or fall. Switch gaits: every gait of Table 1 uses the same controller with other numbers.</p>
<p><b>The model</b> (paper §7): 7 links in the sagittal plane (trunk 70 kg, 0.48 m; thighs 5 kg, 0.45 m; shanks 4 kg, 0.45 m; feet 1 kg, 0.2 m), simulated in reduced coordinates by the articulated-body algorithm of chapter 7 at the paper’s 0.1 ms, a penalty ground under the four sole corners with friction $\\mu$.</p>
<p><b>The 3D scene</b> runs the same controller on the ragdoll of the DeepMimic humanoid (chapter 6’s bodies, 52 kg): the swing hip gets feedback in both planes, sagittal and coronal, $$\\theta_d^{sag} = \\theta_{d0} + c_d\\,d_{sag} + c_v\\,v_{sag}, \\qquad \\theta_d^{cor} = c_d\\,d_{cor} + c_v\\,v_{cor},$$ in the character’s heading frame, with the paper’s 3D walk parameters (its own rows and gains: the planar biped’s gait, kp, kd, limit and rows do not apply). It walks; it does not yet survive the paper’s 3D chest pushes scaled to its mass (README, “The 3D walk”).</p>`,
    fr: `<p><b>SIMBICON</b> (Yin, Loken et van de Panne, SIGGRAPH 2007) fait marcher un bipède simulé avec quatre ingrédients : une machine à états finis, un contrôle PD vers des angles cibles, un tronc et une hanche libre dans le repère du monde, et une ligne de rétroaction d’équilibre.</p>
<p><b>La machine à états.</b> Chaque état donne des angles cibles pour chaque articulation. Une marche en a quatre : l’état 0 (jambe A en appui, la jambe libre se lève) dure son $dt$ ; l’état 1 (la jambe libre redescend) finit quand le pied libre touche le sol ; les états 2 et 3 les reprennent en miroir, jambes échangées. Le tableau 1 de l’article donne une ligne par paire miroir ; le panneau montre les curseurs de chaque ligne.</p>
<p><b>Contrôle PD</b> à chaque articulation : $$\\tau = k_p(\\theta_d - \\theta) - k_d\\,\\dot\\theta,$$ les mêmes gains partout (l’article : $k_p = 300$ N·m/rad, $k_d = 30$ N·m·s/rad), chaque couple borné par $|\\tau| \\le \\tau_{max}$.</p>
<p><b>Repère du monde.</b> Le tronc et la hanche libre sont contrôlés dans le repère du monde, pas relativement à leur parent : $\\tau_{tronc} = k_p(\\theta_{tor} - \\theta_{tronc}) - k_d\\,\\omega_{tronc}$ est un couple que les hanches doivent appliquer au tronc. La hanche d’appui fournit ce que la hanche libre ne donne pas : $$\\tau_{appui} = -\\tau_{tronc} - \\tau_{libre}.$$</p>
<p><b>Rétroaction d’équilibre</b> sur la cible de la hanche libre : $$\\theta_d = \\theta_{d0} + c_d\\,d + c_v\\,v,$$ avec $d$ la distance horizontale de la cheville d’appui au centre de masse et $v$ la vitesse horizontale du centre de masse. En tombant vers l’avant ($d, v > 0$), la jambe avance davantage : le pas suivant se pose devant et rattrape le corps, comme on rattrape un pendule inversé en plaçant son pied.</p>
<p><b>À essayer.</b> Coupez la rétroaction d’équilibre : il tombe en quelques pas. Poussez-le (le bouton ou la touche p) et regardez les pas suivants s’adapter ; lancez le test de poussées de l’article. Mettez le tronc dans le repère parent, ou un simple PD sur la hanche d’appui, et voyez le tronc osciller ou tomber. Changez d’allure : chaque allure du tableau 1 est le même contrôleur avec d’autres nombres.</p>
<p><b>Le modèle</b> (article §7) : 7 segments dans le plan sagittal (tronc 70 kg, 0,48 m ; cuisses 5 kg, 0,45 m ; jambes 4 kg, 0,45 m ; pieds 1 kg, 0,2 m), simulé en coordonnées réduites par l’algorithme des corps articulés du chapitre 7 au pas de l’article, 0,1 ms, un sol par pénalité sous les quatre coins des semelles avec un frottement $\\mu$.</p>
<p><b>La scène 3D</b> applique le même contrôleur à la poupée de l’humanoïde DeepMimic (les corps du chapitre 6, 52 kg) : la hanche libre reçoit une rétroaction dans les deux plans, sagittal et frontal, $$\\theta_d^{sag} = \\theta_{d0} + c_d\\,d_{sag} + c_v\\,v_{sag}, \\qquad \\theta_d^{fro} = c_d\\,d_{fro} + c_v\\,v_{fro},$$ dans le repère de cap du personnage, avec les paramètres de la marche 3D de l’article (ses lignes et gains à elle : l’allure, kp, kd, la limite et les lignes du bipède plan ne s’y appliquent pas). Il marche ; il ne résiste pas encore aux poussées 3D de l’article sur la poitrine, ramenées à sa masse (README, « The 3D walk »).</p>`,
  },
};
