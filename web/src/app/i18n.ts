// Two course languages. The shell's own strings live here; demos carry theirs as Text {en, fr}.
import type { Lang, Text } from './types';

let current: Lang = 'en';

export function lang(): Lang {
  return current;
}

export function setLang(l: Lang): void {
  if (l === current) return;
  current = l;
  document.documentElement.lang = l;
  try {
    localStorage.setItem('pantin.lang', l);
  } catch {
    /* storage may be disabled: the URL still carries the language */
  }
}

export function initialLang(q: URLSearchParams): Lang {
  const u = q.get('lang');
  if (u === 'fr' || u === 'en') return u;
  try {
    const s = localStorage.getItem('pantin.lang');
    if (s === 'fr' || s === 'en') return s;
  } catch {
    /* ignore */
  }
  return navigator.language?.startsWith('fr') ? 'fr' : 'en';
}

export function tr(t: Text | string): string {
  return typeof t === 'string' ? t : t[current];
}

const S = {
  course: { en: 'Physically based character animation', fr: 'Animation physique de personnages' },
  courseSub: {
    en: 'Motion capture and physical animation — a live laboratory. Every number shown is checked against an analytic solution or an independent implementation.',
    fr: 'Capture de mouvement et animation physique — un laboratoire vivant. Chaque nombre affiché est vérifié par une solution analytique ou une implémentation indépendante.',
  },
  ready: { en: 'ready', fr: 'prêt' },
  planned: { en: 'planned', fr: 'prévu' },
  chapter: { en: 'Chapter', fr: 'Chapitre' },
  slides: { en: 'slides', fr: 'diapositives' },
  open: { en: 'Open', fr: 'Ouvrir' },
  index: { en: '← Course index', fr: '← Sommaire' },
  play: { en: 'Play', fr: 'Lecture' },
  pause: { en: 'Pause', fr: 'Pause' },
  step: { en: 'Step', fr: 'Pas' },
  reset: { en: 'Reset', fr: 'Réinitialiser' },
  speed: { en: 'speed', fr: 'vitesse' },
  time: { en: 't', fr: 't' },
  parameters: { en: 'Parameters', fr: 'Paramètres' },
  explanation: { en: 'The slide', fr: 'La diapositive' },
  copyLink: { en: 'Copy link', fr: 'Copier le lien' },
  copied: { en: 'Link copied', fr: 'Lien copié' },
  keys: {
    en: 'space: play/pause · s: step · r: reset',
    fr: 'espace : lecture/pause · s : un pas · r : réinitialiser',
  },
  canvasKeys: {
    en: 'With the view focused: arrows orbit, shift + arrows pan, + and − zoom.',
    fr: 'Vue active : les flèches tournent, maj + flèches déplacent, + et − zooment.',
  },
  exploded: { en: 'Simulation paused: the state blew up', fr: 'Simulation en pause : l’état a divergé' },
  resetNow: { en: 'Reset', fr: 'Réinitialiser' },
  dismiss: { en: 'Dismiss', fr: 'Fermer' },
  reload: { en: 'Reload', fr: 'Recharger' },
  deviceLost: { en: 'The GPU device was lost', fr: 'Le périphérique GPU a été perdu' },
  gpuLostWhat: {
    en: 'The simulation is paused where it was; restart asks for a new GPU device and carries on from there.',
    fr: 'La simulation est en pause là où elle était ; redémarrer demande un nouveau périphérique GPU et reprend de là.',
  },
  restartGpu: { en: 'Restart', fr: 'Redémarrer' },
  restartFailed: { en: 'Restarting the GPU failed', fr: 'Le redémarrage du GPU a échoué' },
  error: { en: 'Error', fr: 'Erreur' },
  notPlanned: {
    en: 'This chapter is planned: its demo is not built yet.',
    fr: 'Ce chapitre est prévu : sa démo n’est pas encore construite.',
  },
  clamped: { en: 'Some parameters were adjusted', fr: 'Certains paramètres ont été ajustés' },
  noWebGPU: { en: 'WebGPU is not available', fr: 'WebGPU n’est pas disponible' },
  stepMs: { en: 'step', fr: 'pas' },
  stepMsHelp: {
    en: 'CPU time per step. A GPU chapter shows here the time to record and submit a step; its GPU time is in its table.',
    fr: 'Temps CPU par pas. Pour un chapitre GPU, c’est le temps d’enregistrer et de soumettre un pas ; son temps GPU est dans son tableau.',
  },
  ofRealTime: { en: 'of real time', fr: 'du temps réel' },
  realTimeHelp: {
    en: 'Simulated time per wall-clock time over the last two seconds. Below the speed asked for, the computer cannot take every step that real time needs: the steps left over are dropped, not delayed.',
    fr: 'Temps simulé par temps réel écoulé sur les deux dernières secondes. Sous la vitesse demandée, l’ordinateur ne peut pas faire tous les pas que le temps réel demande : ceux qui restent sont abandonnés, pas retardés.',
  },
} satisfies Record<string, Text>;

export type Key = keyof typeof S;
export function t(k: Key): string {
  return S[k][current];
}
