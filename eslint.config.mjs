// eslint.config.mjs - ESLint 9 flat config (scripts/lint.sh runs it). The
// recommended rules over every hand-written script, with the globals of the
// place each one runs in: the studio and web/lib in the page (ES modules),
// the worker scripts and protocol.js as classic scripts (also required by
// node tests, hence `module`), the module workers (web/worker/*.mjs) as ES
// modules in a worker, wasm/*.js inside the Emscripten runtime, tests
// and scripts in node (the browser tests' page.evaluate callbacks run in the
// page, so they see browser globals too).
import js from '@eslint/js';
import globals from 'globals';

export default [
  { ignores: ['web/engine/', 'build/', 'node_modules/', 'bench-results/', 'tests/data/'] },
  js.configs.recommended,
  {
    rules: {
      'no-unused-vars': ['error', { args: 'after-used', caughtErrors: 'none' }],
    },
  },
  {
    files: ['web/app/**/*.js', 'web/lib/**/*.mjs', 'web/*.mjs'],
    languageOptions: {
      sourceType: 'module',
      globals: { ...globals.browser, WholetoneProtocol: 'readonly' },
    },
  },
  {
    files: ['web/protocol.js', 'web/worker/**/*.js'],
    languageOptions: {
      sourceType: 'script',
      globals: { ...globals.worker, module: 'readonly' },
    },
  },
  {
    files: ['web/worker/**/*.mjs'],
    languageOptions: {
      sourceType: 'module',
      globals: { ...globals.worker },
    },
  },
  {
    files: ['wasm/*.js'],
    languageOptions: {
      sourceType: 'script',
      globals: { ...globals.node, Module: 'writable' },
    },
  },
  {
    files: ['tests/**/*.mjs', 'scripts/**/*.mjs', 'eslint.config.mjs'],
    languageOptions: {
      sourceType: 'module',
      globals: { ...globals.node },
    },
  },
  {
    files: ['tests/e2e/**/*.mjs', 'tests/random/**/*.mjs', 'scripts/bench/web.mjs'],
    languageOptions: { globals: { ...globals.node, ...globals.browser } },
  },
];
