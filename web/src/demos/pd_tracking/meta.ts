import type { DemoMeta, ParamLabel } from '../../app/types';

/** PD joint groups with sliders (core names, `pantin_core::control::JointGroup`). */
export const GROUPS = ['hips', 'knees', 'ankles', 'spine', 'neck', 'shoulders', 'elbows', 'wrists'] as const;
const GROUP_FR: Record<string, string> = {
  hips: 'hanches',
  knees: 'genoux',
  ankles: 'chevilles',
  spine: 'colonne',
  neck: 'cou',
  shoulders: 'épaules',
  elbows: 'coudes',
  wrists: 'poignets',
};

const sim = { en: 'Simulation', fr: 'Simulation' };
const opt = (value: string, en: string, fr = en) => ({ value, label: { en, fr } });

function groupParams(g: string): ParamLabel[] {
  const group = { en: `Gains: ${g}`, fr: `Gains : ${GROUP_FR[g] ?? g}` };
  const mult = (key: string, en: string, fr: string, help: { en: string; fr: string }): ParamLabel => ({
    key: `${key}_${g}`,
    label: { en, fr },
    group,
    help,
  });
  return [
    mult('kp', 'kp scale', 'échelle de kp', {
      en: 'multiplies kp = ω²·I (I: inertia of what the joint moves)',
      fr: 'multiplie kp = ω²·I (I : inertie de ce que l’articulation porte)',
    }),
    mult('kd', 'kd scale', 'échelle de kd', { en: 'multiplies kd = 2ζω·I', fr: 'multiplie kd = 2ζω·I' }),
    mult('tau', 'torque limit scale', 'échelle du couple max', {
      en: 'multiplies τmax (N·m per kg of body mass × mass)',
      fr: 'multiplie τmax (N·m par kg de masse × masse)',
    }),
  ];
}

export const meta: DemoMeta = {
  id: 'pd_tracking',
  chapter: 8,
  slides: '25–26',
  title: { en: 'PD tracking of the mocap', fr: 'Suivi PD de la capture' },
  summary: {
    en: 'Joint torques τ = kp(θd − θ) − kd θ̇ drive the ragdoll toward the motion; gains, torque limits, root support.',
    fr: 'Des couples τ = kp(θd − θ) − kd θ̇ amènent la poupée vers le mouvement ; gains, limites, soutien de la racine.',
  },
  status: 'ready',
  params: [
    {
      key: 'clip',
      label: { en: 'clip', fr: 'clip' },
      group: sim,
    },
    {
      key: 'mode',
      label: { en: 'torques', fr: 'couples' },
      group: sim,
      options: [
        opt('explicit', 'explicit PD (slide 26)', 'PD explicite (diapo 26)'),
        opt('motors', 'rapier motors (implicit)', 'moteurs rapier (implicites)'),
      ],
      help: {
        en: 'explicit: τ from the state at the start of the step; motors: the same spring and damper solved with the new velocities',
        fr: 'explicite : τ calculé au début du pas ; moteurs : le même ressort-amortisseur résolu avec les nouvelles vitesses',
      },
    },
    {
      key: 'root',
      label: { en: 'root', fr: 'racine' },
      group: sim,
      options: [
        opt('hand_of_god', 'hand of god (virtual force)', 'main de Dieu (force virtuelle)'),
        opt('physical', 'physical (falls unless balanced)', 'physique (tombe sans équilibre)'),
      ],
    },
    {
      key: 'dt',
      label: { en: 'time step', fr: 'pas de temps' },
      group: sim,
    },
    {
      key: 'gravity',
      label: { en: 'gravity', fr: 'gravité' },
      group: sim,
    },
    {
      key: 'velocity_target',
      label: { en: 'damp toward θ̇d', fr: 'amortir vers θ̇d' },
      group: sim,
      help: { en: 'on: kd·(θ̇d − θ̇); off: the slide’s −kd·θ̇', fr: 'oui : kd·(θ̇d − θ̇) ; non : le −kd·θ̇ de la diapo' },
    },
    {
      key: 'root_omega',
      label: { en: 'hand-of-god ω', fr: 'ω de la main de Dieu' },
      group: sim,
    },
    {
      key: 'ghost',
      label: { en: 'show the mocap ghost', fr: 'afficher le fantôme de la capture' },
      group: sim,
    },
    ...GROUPS.flatMap(groupParams),
  ],
  explanation: {
    en: `<p>Each joint of the ragdoll is driven toward the mocap by a <b>PD controller</b> (slide 26): $$\\tau = k_p\\,(\\theta_d \\ominus \\theta) + k_d\\,(\\dot\\theta_d - \\dot\\theta),$$ with $\\theta_d \\ominus \\theta = \\log(q_d\\,q^{-1})$, the rotation vector (axis × angle, shortest arc) that takes the joint's rotation $q$ (child relative to parent) to the mocap's $q_d$, in the parent's frame. Knees and elbows keep the component along their hinge axis. $|\\tau|$ is clamped to $\\tau_{max}$, and $+\\tau$ acts on the child, $-\\tau$ on the parent.</p>
<p>Gains scale with the segment masses: $k_p = \\omega^2 I$, $k_d = 2\\zeta\\omega I$ with $I$ the inertia of everything the joint moves, so light and heavy joints respond alike.</p>
<p><b>Explicit PD needs a small dt</b>: a joint is stable only if $\\omega^2\\Delta t^2 + 2\\,(k_d/I)\\,\\Delta t < 4$, i.e. $\\Delta t < 4/(k_d/I + \\sqrt{(k_d/I)^2 + 4k_p/I})$. rapier's <b>motors</b> solve the same spring and damper implicitly inside the constraint solver and stay stable at 60 Hz.</p>
<p>The root: the <b>hand of god</b> adds a virtual PD force and torque toward the mocap root; <b>physical</b> lets it fall unless the torques balance it.</p>`,
    fr: `<p>Chaque articulation de la poupée est amenée vers la capture par un <b>régulateur PD</b> (diapo 26) : $$\\tau = k_p\\,(\\theta_d \\ominus \\theta) + k_d\\,(\\dot\\theta_d - \\dot\\theta),$$ avec $\\theta_d \\ominus \\theta = \\log(q_d\\,q^{-1})$, le vecteur rotation (axe × angle, plus court arc) qui amène la rotation $q$ de l’articulation (enfant par rapport au parent) sur celle de la capture $q_d$, dans le repère du parent. Genoux et coudes gardent la composante sur leur axe de charnière. $|\\tau|$ est limité à $\\tau_{max}$ ; $+\\tau$ agit sur l’enfant, $-\\tau$ sur le parent.</p>
<p>Les gains suivent les masses : $k_p = \\omega^2 I$, $k_d = 2\\zeta\\omega I$ avec $I$ l’inertie de ce que porte l’articulation.</p>
<p><b>Le PD explicite demande un petit pas</b> : une articulation est stable seulement si $\\omega^2\\Delta t^2 + 2\\,(k_d/I)\\,\\Delta t < 4$, soit $\\Delta t < 4/(k_d/I + \\sqrt{(k_d/I)^2 + 4k_p/I})$. Les <b>moteurs</b> de rapier résolvent le même ressort-amortisseur implicitement et restent stables à 60 Hz.</p>
<p>La racine : la <b>main de Dieu</b> ajoute une force et un couple PD virtuels vers la racine de la capture ; <b>physique</b> la laisse tomber si les couples ne l’équilibrent pas.</p>`,
  },
};
