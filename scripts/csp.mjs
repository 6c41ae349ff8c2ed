// The site's Content-Security-Policy, defined once: the built index.html carries it as a
// <meta http-equiv> (so any static host applies it), and the servers of `npm start` (Vite) and
// `npm run preview` (scripts/serve.mjs) also send it as a header. Only the site's own scripts
// and WASM run ('wasm-unsafe-eval' lets WebAssembly compile; no inline or eval'd script), and
// nothing is fetched from another origin. Styles may be inline (the panels, uPlot and KaTeX set
// element styles). frame-ancestors only works as a header.
const DIRECTIVES = [
  "default-src 'self'",
  "script-src 'self' 'wasm-unsafe-eval'",
  "style-src 'self' 'unsafe-inline'",
  "img-src 'self' data: blob:",
  "font-src 'self' data:",
  "connect-src 'self'",
  "worker-src 'self' blob:",
  "object-src 'none'",
  "base-uri 'self'",
  "form-action 'none'",
];

/** The policy as a <meta http-equiv> carries it. */
export const CSP_META = DIRECTIVES.join('; ');

/** The policy as a response header carries it (with what a <meta> cannot say). */
export const CSP_HEADER = [...DIRECTIVES, "frame-ancestors 'self'"].join('; ');

/** The development server's policy: Vite's client talks to it over a WebSocket. */
export const CSP_DEV_HEADER = CSP_HEADER.replace(
  "connect-src 'self'",
  "connect-src 'self' ws://127.0.0.1:* ws://localhost:*",
);
