import type { DemoMeta } from '../../app/types';

const group = (en: string, fr: string) => ({ en, fr });
const SIM = group('Simulation', 'Simulation');
const BRUSH = group('Brush (Ctrl + drag)', 'Pinceau (Ctrl + glisser)');

export const meta: DemoMeta = {
  id: 'shallow_water',
  chapter: 4,
  slides: '35–49',
  title: { en: 'Shallow water (Saint-Venant)', fr: 'Eau peu profonde (Saint-Venant)' },
  summary: {
    en: 'Height-field water on a staggered grid, computed by WGSL compute shaders: drops, dam break, lake at rest, flooding terrain; the slides’ scheme beside a volume-conserving one and Stelling & Duinmeijer’s momentum-conserving one, with volume and CFL plots.',
    fr: 'Eau en champ de hauteur sur grille décalée, calculée en WGSL : gouttes, rupture de barrage, lac au repos, inondation ; le schéma du cours face à un schéma qui conserve le volume et à celui de Stelling & Duinmeijer qui conserve la quantité de mouvement, avec courbes de volume et de CFL.',
  },
  status: 'ready',
  kernels: ['water', 'stats', 'copy'],
  params: [
    {
      key: 'preset',
      label: group('preset', 'scène'),
      options: [
        { value: 'drop', label: group('a drop in a pool', 'une goutte dans un bassin') },
        { value: 'dam_break', label: group('dam break (onto 0.3 m of water)', 'rupture de barrage (sur 0,3 m d’eau)') },
        { value: 'dry_dam_break', label: group('dam break onto a dry bed', 'rupture de barrage sur fond sec') },
        { value: 'lake', label: group('lake at rest over a bump', 'lac au repos sur une bosse') },
        { value: 'channel', label: group('wave in a channel', 'vague dans un canal') },
        { value: 'flood', label: group('flooding a valley', 'inondation d’une vallée') },
        { value: 'bowl', label: group('bowl', 'cuvette') },
      ],
    },
    {
      key: 'grid',
      label: group('grid n (n × n cells)', 'grille n (n × n cellules)'),
      help: group('limited by the adapter’s buffer limits', 'limitée par les limites de l’adaptateur'),
      group: SIM,
    },
    {
      key: 'scheme',
      label: group('scheme', 'schéma'),
      options: [
        { value: 'slides', label: group('slides (semi-Lagrangian)', 'diapos (semi-lagrangien)') },
        {
          value: 'volume',
          label: group('volume (fluxes, wet/dry; v semi-Lagrangian)', 'volume (flux, sec/mouillé ; v semi-lagrangien)'),
        },
        {
          value: 'momentum',
          label: group('momentum (shock-capturing)', 'quantité de mouvement (chocs)'),
        },
      ],
      help: group(
        'each preset opens with its own: slides for the drop and the channel, momentum for the others',
        'chaque préréglage ouvre avec le sien : diapos pour la goutte et le canal, quantité de mouvement pour les autres',
      ),
      // old names still open their scheme: 'course' (read as "coarse") is slides, 'conservative' is volume
      group: SIM,
    },
    {
      key: 'boundary',
      label: group('sides', 'bords'),
      options: [
        { value: 'walls', label: group('walls (reflecting)', 'murs (réfléchissants)') },
        { value: 'open', label: group('open (waves leave)', 'ouverts (les vagues sortent)') },
      ],
      help: group(
        'open: Sommerfeld radiation condition on the side faces',
        'ouverts : condition de radiation de Sommerfeld sur les faces du bord',
      ),
      group: SIM,
    },
    {
      key: 'auto_dt',
      label: group('auto dt', 'dt auto'),
      group: SIM,
      help: group('dt = C·dx/(|v|max + √(a·hmax)), at most dt', 'dt = C·dx/(|v|max + √(a·hmax)), au plus dt'),
    },
    {
      key: 'dt',
      label: group('dt (max with auto)', 'dt (max en auto)'),
      group: SIM,
    },
    {
      key: 'cfl',
      label: group('Courant number C', 'nombre de Courant C'),
      group: SIM,
    },
    {
      key: 'gravity',
      label: group('gravity a', 'gravité a'),
      group: SIM,
    },
    {
      key: 'damping',
      label: group('damping', 'amortissement'),
      group: SIM,
    },
    {
      key: 'brush',
      label: group('tool', 'outil'),
      options: [
        { value: 'water', label: group('add water', 'ajouter de l’eau') },
        { value: 'raise', label: group('raise terrain', 'relever le terrain') },
        { value: 'lower', label: group('lower terrain', 'abaisser le terrain') },
      ],
      group: BRUSH,
    },
    {
      key: 'brush_radius',
      label: group('radius', 'rayon'),
      group: BRUSH,
    },
    {
      key: 'brush_amount',
      label: group('height per dab', 'hauteur par touche'),
      group: BRUSH,
    },
  ],
  explanation: {
    en: `<p>Saint-Venant equations (slides 35–40): depth $\\eta$, ground $g$, surface $h = \\eta + g$, velocity $\\mathbf v = (v_1, v_2)$:
$$\\partial_t \\eta + \\nabla\\cdot(\\eta\\mathbf v) = 0, \\qquad \\partial_t \\mathbf v + (\\mathbf v\\cdot\\nabla)\\mathbf v = -a\\nabla h.$$</p>
<p>Staggered (MAC) grid: $\\eta, g$ at cell centres, $v_1$ on x-faces, $v_2$ on y-faces. One step of the <b>slides</b> scheme (slides 44–47): advect $\\eta, v_1, v_2$ semi-Lagrangianly (backtrace $x - \\Delta t\\,\\mathbf v(x)$, bilinear interpolation); height $\\eta \\leftarrow \\eta - \\eta\\,\\nabla\\cdot\\mathbf v\\,\\Delta t$ (the slide's typo fixed); velocity $\\mathbf v \\leftarrow \\mathbf v - \\Delta t\\, a\\,\\nabla h$; reflecting walls $\\mathbf v\\cdot\\mathbf n = 0$, or <b>open</b> sides: the Sommerfeld radiation condition $\\partial_t v + c\\,\\partial_n v = 0$, $c = \\sqrt{a\\eta}$, upwind on each side face, $v_b \\leftarrow v_b - \\min(1, c\\,\\Delta t/dx)\\,(v_b - v_{in})$, so waves leave the box (and their water with them) instead of reflecting.</p>
<p>The <b>volume</b> scheme updates $\\eta$ from upwinded face fluxes $F = v\\,\\eta_{up}$ (limited so that no cell sends out more than it holds): the volume is conserved to rounding and $\\eta \\ge 0$. Wet/dry rule: when the cell with the higher surface is dry, the face gets $v = 0$ (a dry cell pushes nothing, and nothing flows between two dry cells), so a lake with an island stays at rest and water floods terrain. Its velocities are still advected semi-Lagrangianly, which does not conserve momentum: a bore (the front of a dam break) runs about 16 % too slowly.</p>
<p>The <b>momentum</b> scheme (Stelling &amp; Duinmeijer 2003) keeps the fluxes and advects the velocity in momentum-conservative form: at an x-face, with $\\bar q$ the mean of the two volume fluxes on each side of its control volume and $u^*$ the upwind velocity there,
$$(u\\,\\partial_x u)_{i+\\frac12} \\approx \\frac{1}{\\bar h_{i+\\frac12}\\,dx}\\Big[\\bar q_{i+1}\\,(u^*_{i+1} - u_{i+\\frac12}) - \\bar q_i\\,(u^*_i - u_{i+\\frac12})\\Big]$$
(and the same across, from the y-fluxes at the corners), $\\bar h$ the mean new depth of the two cells. Momentum is conserved through a bore, so the dam breaks' shocks run at the speed of Stoker's solution, and the dry front moves (Ritter's solution); a face whose upwind cell is dry (depth $\\le 10^{-6}$ m) carries nothing, so a lake stays at rest beside its island.</p>
<p>Auto time step (CFL, slide 48): $\\Delta t = C\\,dx/(|v|_{max} + \\sqrt{a\\,h_{max}})$. Volume, $|v|_{max}$, $h_{max}$ and the CFL number are GPU reductions. <b>Ctrl + drag</b> paints with the brush.</p>`,
    fr: `<p>Équations de Saint-Venant (diapos 35–40) : hauteur d’eau $\\eta$, sol $g$, surface $h = \\eta + g$, vitesse $\\mathbf v = (v_1, v_2)$ :
$$\\partial_t \\eta + \\nabla\\cdot(\\eta\\mathbf v) = 0, \\qquad \\partial_t \\mathbf v + (\\mathbf v\\cdot\\nabla)\\mathbf v = -a\\nabla h.$$</p>
<p>Grille décalée (MAC) : $\\eta, g$ au centre des cellules, $v_1$ sur les faces x, $v_2$ sur les faces y. Un pas du schéma <b>des diapos</b> (diapos 44–47) : advection semi-lagrangienne de $\\eta, v_1, v_2$ (remontée $x - \\Delta t\\,\\mathbf v(x)$, interpolation bilinéaire) ; hauteur $\\eta \\leftarrow \\eta - \\eta\\,\\nabla\\cdot\\mathbf v\\,\\Delta t$ (coquille de la diapo corrigée) ; vitesse $\\mathbf v \\leftarrow \\mathbf v - \\Delta t\\, a\\,\\nabla h$ ; murs réfléchissants $\\mathbf v\\cdot\\mathbf n = 0$, ou bords <b>ouverts</b> : condition de radiation de Sommerfeld $\\partial_t v + c\\,\\partial_n v = 0$, $c = \\sqrt{a\\eta}$, décentrée sur chaque face du bord, $v_b \\leftarrow v_b - \\min(1, c\\,\\Delta t/dx)\\,(v_b - v_{in})$ : les vagues (et leur eau) sortent au lieu d’être réfléchies.</p>
<p>Le schéma <b>volume</b> met $\\eta$ à jour par des flux amont $F = v\\,\\eta_{amont}$ (limités pour qu’aucune cellule n’envoie plus qu’elle ne contient) : volume conservé à l’arrondi près et $\\eta \\ge 0$. Règle sec/mouillé : si la cellule de surface la plus haute est sèche, la face reçoit $v = 0$, si bien qu’un lac avec une île reste au repos et que l’eau inonde le terrain. Ses vitesses restent advectées de façon semi-lagrangienne, ce qui ne conserve pas la quantité de mouvement : un ressaut (le front d’une rupture de barrage) avance environ 16 % trop lentement.</p>
<p>Le schéma <b>quantité de mouvement</b> (Stelling &amp; Duinmeijer 2003) garde les flux et advecte la vitesse sous forme conservative : sur une face x, avec $\\bar q$ la moyenne des deux flux de volume de chaque côté de son volume de contrôle et $u^*$ la vitesse amont,
$$(u\\,\\partial_x u)_{i+\\frac12} \\approx \\frac{1}{\\bar h_{i+\\frac12}\\,dx}\\Big[\\bar q_{i+1}\\,(u^*_{i+1} - u_{i+\\frac12}) - \\bar q_i\\,(u^*_i - u_{i+\\frac12})\\Big]$$
(de même en travers, avec les flux y aux coins), $\\bar h$ la nouvelle hauteur moyenne des deux cellules. La quantité de mouvement est conservée à travers un ressaut : le choc d’une rupture de barrage avance à la vitesse de la solution de Stoker, et le front sec avance (solution de Ritter) ; une face dont la cellule amont est sèche (hauteur $\\le 10^{-6}$ m) ne transporte rien, si bien qu’un lac reste au repos près de son île.</p>
<p>Pas de temps automatique (CFL, diapo 48) : $\\Delta t = C\\,dx/(|v|_{max} + \\sqrt{a\\,h_{max}})$. Volume, $|v|_{max}$, $h_{max}$ et nombre CFL sont des réductions GPU. <b>Ctrl + glisser</b> peint avec le pinceau.</p>`,
  },
};
