// ESLint flat config for the TypeScript front end, its Vite config and the Playwright tests and
// benches. Run from the repository root (the patterns below are relative to it):
//   npx eslint --config web/eslint.config.js
// scripts/test-all.mjs runs it in its 'lint' layer. Formatting is Prettier's job (options in
// package.json); eslint-config-prettier turns off the rules that would fight it.
import js from '@eslint/js';
import prettier from 'eslint-config-prettier';
import globals from 'globals';
import tseslint from 'typescript-eslint';

export default tseslint.config(
  {
    // web/src/pkg is wasm-bindgen's output; dist/ is the built site.
    ignores: ['web/src/pkg/**', 'dist/**', 'node_modules/**', 'target/**'],
  },
  {
    files: ['web/src/**/*.ts', 'web/vite.config.ts', 'tests/**/*.ts', 'tests/**/*.mjs'],
    extends: [js.configs.recommended, ...tseslint.configs.recommended, prettier],
    rules: {
      // tsc's noUnusedParameters (web/tsconfig.json) already lets a leading underscore mark a
      // parameter kept for its interface's signature (paramChanged(key, _value)); same convention.
      '@typescript-eslint/no-unused-vars': ['error', { argsIgnorePattern: '^_' }],
    },
  },
  {
    files: ['web/src/**/*.ts'],
    languageOptions: { globals: { ...globals.browser } },
  },
  {
    // Node scripts; Playwright's page.evaluate callbacks run in the page, hence the browser globals.
    files: ['web/vite.config.ts', 'tests/**/*.ts', 'tests/**/*.mjs'],
    languageOptions: { globals: { ...globals.node, ...globals.browser } },
  },
);
