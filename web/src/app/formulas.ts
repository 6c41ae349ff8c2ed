// The explanation panel: the slide's text with its formulas typeset by KaTeX (bundled, with
// its fonts, so it works offline). $$…$$ is display maths, $…$ inline.
import katex from 'katex';
import 'katex/dist/katex.min.css';

export function renderMath(html: string): string {
  const display = (tex: string) =>
    katex.renderToString(tex, { displayMode: true, throwOnError: false, output: 'html' });
  const inline = (tex: string) =>
    katex.renderToString(tex, { displayMode: false, throwOnError: false, output: 'html' });
  return (
    html
      // a wide formula scrolls sideways: focusable, so that the keyboard can scroll it too
      .replace(/\$\$([\s\S]+?)\$\$/g, (_m, tex: string) =>
        display(tex).replace('<span class="katex-display">', '<span class="katex-display" tabindex="0">'),
      )
      .replace(/\$([^$\n]+?)\$/g, (_m, tex: string) => inline(tex))
  );
}
