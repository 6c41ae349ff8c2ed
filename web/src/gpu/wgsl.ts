// Composes the render shaders: a line `// #include NAME` (at the start of a line, anything after
// NAME is a comment) is replaced by the source of NAME from this folder. WGSL has no include of
// its own; core-rs/tests/wgsl_validate.rs resolves the same lines before naga validates a file.
import frameWgsl from './frame.wgsl?raw';

const INCLUDABLE: Record<string, string> = { 'frame.wgsl': frameWgsl };

const INCLUDE = /^\/\/ #include (\S+).*$/gm;

/** `code` with each `// #include NAME` line replaced by NAME's source (one level; unknown names throw). */
export function withIncludes(code: string): string {
  return code.replace(INCLUDE, (_line, name: string) => {
    const src = INCLUDABLE[name];
    if (src === undefined)
      throw new Error(`WGSL include of unknown file '${name}' (known: ${Object.keys(INCLUDABLE).join(', ')})`);
    return src;
  });
}
