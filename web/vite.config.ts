import { defineConfig } from 'vite';
import { fileURLToPath } from 'node:url';
import { readFileSync } from 'node:fs';

const pkg = JSON.parse(readFileSync(new URL('../package.json', import.meta.url), 'utf8')) as { version: string };

// The app lives in web/; the static site goes to dist/ at the repo root.
// base './' makes every asset URL relative, so dist/ works from any static host or sub-folder.
export default defineConfig({
  root: fileURLToPath(new URL('.', import.meta.url)),
  base: './',
  publicDir: 'public',
  define: { __PANTIN_VERSION__: JSON.stringify(pkg.version) },
  build: {
    // PANTIN_DIST lets parallel builds (e.g. two checkouts' tests) use their own output folder
    outDir: process.env.PANTIN_DIST ?? fileURLToPath(new URL('../dist', import.meta.url)),
    emptyOutDir: true,
    target: 'es2022',
    assetsInlineLimit: 0,
    chunkSizeWarningLimit: 2000,
  },
  server: { port: 5173, strictPort: false, host: '127.0.0.1' },
  preview: { port: 4173, host: '127.0.0.1' },
});
