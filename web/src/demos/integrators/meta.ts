import type { DemoMeta, ParamLabel } from '../../app/types';

const methods: [string, string, string][] = [
  ['euler', 'explicit Euler', 'Euler explicite'],
  ['symplectic', 'symplectic Euler', 'Euler symplectique'],
  ['verlet', 'Verlet', 'Verlet'],
  ['rk2', 'RK2 (midpoint)', 'RK2 (point milieu)'],
  ['rk4', 'RK4', 'RK4'],
];

const show: ParamLabel[] = methods.map(([key, en, fr]) => ({
  key,
  label: { en, fr },
  group: { en: 'Integrators', fr: 'Intégrateurs' },
}));

export const meta: DemoMeta = {
  id: 'integrators',
  chapter: 1,
  slides: '3–6, 11–13',
  title: { en: 'Particle integrators', fr: 'Intégrateurs de particules' },
  summary: {
    en: 'A mass on a spring and a pendulum, integrated side by side by explicit Euler, symplectic Euler, Verlet, RK2 and RK4 against the analytic solution: energy, phase portraits, and each method’s stability limit found live.',
    fr: 'Une masse sur un ressort et un pendule, intégrés côte à côte par Euler explicite, Euler symplectique, Verlet, RK2 et RK4 face à la solution analytique : énergie, portraits de phase et limite de stabilité de chaque méthode.',
  },
  status: 'ready',
  kernels: ['sweep'],
  params: [
    {
      key: 'system',
      label: { en: 'system', fr: 'système' },
      options: [
        { value: 'spring', label: { en: 'mass on a spring', fr: 'masse-ressort' } },
        { value: 'pendulum', label: { en: 'pendulum', fr: 'pendule' } },
      ],
    },
    {
      key: 'dt',
      label: { en: 'dt', fr: 'dt' },
      help: {
        en: 'time step; past 2/ω symplectic Euler and Verlet diverge',
        fr: 'pas de temps ; au-delà de 2/ω Euler symplectique et Verlet divergent',
      },
    },
    {
      key: 'k',
      label: { en: 'k', fr: 'k' },
      group: { en: 'Spring', fr: 'Ressort' },
    },
    {
      key: 'm',
      label: { en: 'm', fr: 'm' },
      group: { en: 'Spring', fr: 'Ressort' },
    },
    {
      key: 'c',
      label: { en: 'damping c', fr: 'amortissement c' },
      group: { en: 'Spring', fr: 'Ressort' },
    },
    {
      key: 'g',
      label: { en: 'g', fr: 'g' },
      group: { en: 'Pendulum', fr: 'Pendule' },
    },
    {
      key: 'l',
      label: { en: 'length l', fr: 'longueur l' },
      group: { en: 'Pendulum', fr: 'Pendule' },
    },
    {
      key: 'x0',
      label: { en: 'x0 (θ0 for the pendulum)', fr: 'x0 (θ0 pour le pendule)' },
      group: { en: 'Initial state', fr: 'État initial' },
    },
    {
      key: 'v0',
      label: { en: 'v0 (ω0 for the pendulum)', fr: 'v0 (ω0 pour le pendule)' },
      group: { en: 'Initial state', fr: 'État initial' },
    },
    ...show,
  ],
  explanation: {
    en: `<p>State $(x, v)$, acceleration $a(x, v)$: spring $a = -(k x + c v)/m$, pendulum $a = -\\tfrac{g}{l}\\sin\\theta - \\tfrac{c}{m}\\dot\\theta$.</p>
<p><b>Explicit Euler</b> (slide 4): $x_{n+1} = x_n + \\Delta t\\, v_n,\\; v_{n+1} = v_n + \\Delta t\\, a_n$. On the undamped spring each step multiplies the energy by $1 + \\omega^2\\Delta t^2$: unstable for every $\\Delta t$.</p>
<p><b>Symplectic Euler</b> (slide 13, the PBD update): $v_{n+1} = v_n + \\Delta t\\, a(x_n)$, then $x_{n+1} = x_n + \\Delta t\\, v_{n+1}$. Energy stays bounded while $\\omega\\Delta t < 2$.</p>
<p><b>Verlet</b> (slide 12): $x_{n+1} = 2x_n - x_{n-1} + \\Delta t^2 a_n$, second order, stable for $\\omega\\Delta t < 2$.</p>
<p><b>RK2, midpoint</b> (slide 11): $k = f(y_n + \\tfrac{\\Delta t}{2} f(y_n))$, $y_{n+1} = y_n + \\Delta t\\, k$; $|g|^2 = 1 + (\\omega\\Delta t)^4/4$: slowly unstable.</p>
<p><b>RK4</b>: fourth order, stable (slightly dissipative) for $\\omega\\Delta t \\le 2\\sqrt2$.</p>
<p>$$\\omega = \\sqrt{k/m} \\quad\\text{or}\\quad \\sqrt{g/l}, \\qquad E = \\tfrac12 m v^2 + \\tfrac12 k x^2 \\quad\\text{or}\\quad \\tfrac12 m l^2\\dot\\theta^2 + m g l (1-\\cos\\theta)$$</p>
<p>The stability sweep (computed by a WGSL compute kernel) plots $\\log_{10} E_{end}/E_0$ after 20 periods against $\\omega\\Delta t$; the dashed line is the current $\\omega\\Delta t$. White spheres are the analytic solution (Jacobi elliptic functions for the pendulum).</p>`,
    fr: `<p>État $(x, v)$, accélération $a(x, v)$ : ressort $a = -(k x + c v)/m$, pendule $a = -\\tfrac{g}{l}\\sin\\theta - \\tfrac{c}{m}\\dot\\theta$.</p>
<p><b>Euler explicite</b> (diapo 4) : $x_{n+1} = x_n + \\Delta t\\, v_n,\\; v_{n+1} = v_n + \\Delta t\\, a_n$. Sur le ressort sans amortissement chaque pas multiplie l’énergie par $1 + \\omega^2\\Delta t^2$ : instable pour tout $\\Delta t$.</p>
<p><b>Euler symplectique</b> (diapo 13, la mise à jour de PBD) : $v_{n+1} = v_n + \\Delta t\\, a(x_n)$, puis $x_{n+1} = x_n + \\Delta t\\, v_{n+1}$. L’énergie reste bornée tant que $\\omega\\Delta t < 2$.</p>
<p><b>Verlet</b> (diapo 12) : $x_{n+1} = 2x_n - x_{n-1} + \\Delta t^2 a_n$, ordre deux, stable pour $\\omega\\Delta t < 2$.</p>
<p><b>RK2, point milieu</b> (diapo 11) : $k = f(y_n + \\tfrac{\\Delta t}{2} f(y_n))$, $y_{n+1} = y_n + \\Delta t\\, k$ ; $|g|^2 = 1 + (\\omega\\Delta t)^4/4$ : lentement instable.</p>
<p><b>RK4</b> : ordre quatre, stable (légèrement dissipatif) pour $\\omega\\Delta t \\le 2\\sqrt2$.</p>
<p>$$\\omega = \\sqrt{k/m} \\quad\\text{ou}\\quad \\sqrt{g/l}, \\qquad E = \\tfrac12 m v^2 + \\tfrac12 k x^2 \\quad\\text{ou}\\quad \\tfrac12 m l^2\\dot\\theta^2 + m g l (1-\\cos\\theta)$$</p>
<p>Le balayage de stabilité (calculé par un noyau WGSL) trace $\\log_{10} E_{fin}/E_0$ après 20 périodes en fonction de $\\omega\\Delta t$ ; le trait pointillé est le $\\omega\\Delta t$ courant. Les sphères blanches suivent la solution analytique (fonctions elliptiques de Jacobi pour le pendule).</p>`,
  },
};
