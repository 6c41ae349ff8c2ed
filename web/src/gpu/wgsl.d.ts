// Vite's `?raw` imports: a WGSL file arrives as its source text.
declare module '*.wgsl?raw' {
  const s: string;
  export default s;
}
