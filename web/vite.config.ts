import { defineConfig } from 'vite';
import { fileURLToPath } from 'node:url';
import { createHash } from 'node:crypto';
import { readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join, relative } from 'node:path';
import { CSP_DEV_HEADER, CSP_HEADER, CSP_META } from '../scripts/csp.mjs';

const pkg = JSON.parse(readFileSync(new URL('../package.json', import.meta.url), 'utf8')) as { version: string };

// The app lives in web/; the static site goes to dist/ at the repo root.
// base './' makes every asset URL relative, so dist/ works from any static host or sub-folder.
export default defineConfig({
  root: fileURLToPath(new URL('.', import.meta.url)),
  base: './',
  publicDir: 'public',
  define: { __PANTIN_VERSION__: JSON.stringify(pkg.version) },
  plugins: [
    {
      // the built page carries the site's Content-Security-Policy (scripts/csp.mjs) itself
      name: 'pantin-csp',
      apply: 'build',
      // right after the charset (which must come first), before any script
      transformIndexHtml: (html: string) => {
        const charset = '<meta charset="utf-8">';
        if (!html.includes(charset)) throw new Error('web/index.html: the CSP goes after <meta charset="utf-8">');
        return html.replace(charset, `${charset}\n  <meta http-equiv="Content-Security-Policy" content="${CSP_META}">`);
      },
    },
    {
      // the offline cache: dist/sw.js = this build's version and files, then web/sw.js
      name: 'pantin-offline',
      apply: 'build',
      writeBundle(options) {
        const out = options.dir!;
        const files = (readdirSync(out, { recursive: true, withFileTypes: true }) as import('node:fs').Dirent[])
          .filter((d) => d.isFile())
          .map((d) => relative(out, join(d.parentPath, d.name)).split('\\').join('/'))
          .filter((f) => f !== 'sw.js')
          .sort();
        const hash = createHash('sha256');
        for (const f of files)
          hash
            .update(f)
            .update('\0')
            .update(readFileSync(join(out, f)));
        const version = hash.digest('hex').slice(0, 16);
        const assets = files.map((f) => `./${f}`);
        const source = readFileSync(new URL('./sw.js', import.meta.url), 'utf8');
        writeFileSync(
          join(out, 'sw.js'),
          `const VERSION = ${JSON.stringify(version)};\nconst ASSETS = ${JSON.stringify(assets)};\n${source}`,
        );
      },
    },
  ],
  build: {
    // PANTIN_DIST lets parallel builds (e.g. two checkouts' tests) use their own output folder
    outDir: process.env.PANTIN_DIST ?? fileURLToPath(new URL('../dist', import.meta.url)),
    emptyOutDir: true,
    target: 'es2022',
    assetsInlineLimit: 0,
    chunkSizeWarningLimit: 2000,
  },
  server: { port: 5173, strictPort: false, host: '127.0.0.1', headers: { 'Content-Security-Policy': CSP_DEV_HEADER } },
  preview: { port: 4173, host: '127.0.0.1', headers: { 'Content-Security-Policy': CSP_HEADER } },
});
