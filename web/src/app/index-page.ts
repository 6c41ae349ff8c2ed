// The course index: the chapters in course order, each with its summary, slides and state.
import { lang, setLang, t, tr } from './i18n';
import type { DemoMeta } from './types';

export function renderIndex(
  root: HTMLElement,
  demos: DemoMeta[],
  open: (id: string) => void,
  plannedNotice?: string,
): void {
  root.innerHTML = '';
  const page = document.createElement('div');
  page.className = 'index-page';
  page.innerHTML = `
    <header class="bar">
      <h1>Pantin <small>— ${t('course')}</small></h1>
      <span class="spacer"></span>
      <button class="lang" data-act="lang">${lang() === 'en' ? 'FR' : 'EN'}</button>
    </header>
    <main><p class="lead">${t('courseSub')}</p>
    <ol class="chapters" id="chapters"></ol></main>`;
  root.appendChild(page);
  if (plannedNotice) {
    const n = document.createElement('p');
    n.className = 'notice planned-notice';
    n.textContent = `${plannedNotice}: ${t('notPlanned')}`;
    const main = page.querySelector('main') as HTMLElement;
    main.insertBefore(n, main.querySelector('.chapters'));
  }
  const list = page.querySelector('#chapters') as HTMLElement;
  for (const d of demos) {
    const li = document.createElement('li');
    li.className = `chapter ${d.status}`;
    li.dataset.demo = d.id;
    const a = document.createElement(d.status === 'ready' ? 'a' : 'span');
    a.className = 'title';
    a.textContent = tr(d.title);
    if (a instanceof HTMLAnchorElement) {
      a.href = `?demo=${d.id}${lang() === 'fr' ? '&lang=fr' : ''}`;
      a.addEventListener('click', (e) => {
        if (e.ctrlKey || e.metaKey || e.shiftKey || e.button !== 0) return;
        e.preventDefault();
        open(d.id);
      });
    }
    const head = document.createElement('div');
    head.className = 'head';
    const num = document.createElement('span');
    num.className = 'num';
    num.textContent = String(d.chapter);
    const badge = document.createElement('span');
    badge.className = `badge ${d.status}`;
    badge.textContent = t(d.status);
    head.append(num, a, badge);
    const p = document.createElement('p');
    p.textContent = tr(d.summary);
    const s = document.createElement('small');
    s.textContent = `${t('slides')} ${d.slides} · ${d.id}`;
    li.append(head, p, s);
    list.appendChild(li);
  }
  page.querySelector('[data-act=lang]')!.addEventListener('click', () => {
    const other = lang() === 'en' ? 'fr' : 'en';
    if (window.pantin) window.pantin.lang(other);
    else setLang(other);
  });
}
