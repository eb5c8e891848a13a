// Bundlers: the `npm pack` tarball installed (offline) into one scratch app
// under build/bundler-app/, built by each bundler the README names with no
// configuration beyond what it states - Vite (production build and dev
// server), webpack 5 (production build), esbuild (production build, with the
// README's copy step and setDefaults) - and the output served and opened in
// Chromium: the <wholetone-image> element renders a black-and-white picture,
// and the API loads, segments, optimises, renders and grows an abstraction
// in lane workers (the nested module workers), with no console error and no
// request outside the page's origin. The bundlers are the repository's pinned
// dev dependencies.
import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { copyFileSync, cpSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { openApp, assertBw } from './support.mjs';
import { root } from '../node/support.mjs';
import { packTarball, scratchApp } from '../node/pack-support.mjs';

const page = (script, { module = true } = {}) => `<!doctype html>
<html><head><meta charset="utf-8"><link rel="icon" href="data:,"><title>wholetone in a bundle</title></head>
<body>
<wholetone-image id="el" src="/photo.png" preset="Colour only" seed="3" restarts="0"></wholetone-image>
<canvas id="api"></canvas>
<script ${module ? 'type="module" ' : ''}src="${script}"></script>
</body></html>
`;

// The app's code: what a user writes (imports by package name only).
const MAIN = `import { createWholetone } from 'wholetone';
import 'wholetone/element';

const out = {};
try {
  const wt = createWholetone();
  out.version = (await wt.ready).version;
  out.loaded = await wt.load('/photo.png');
  out.segmented = await wt.segment({ method: 'slic', 'slic-region-size': 14, restarts: 0 });
  out.final = await wt.optimise();
  out.rendered = await wt.render(document.getElementById('api'));
  await wt.load('/small.png');
  const a = await wt.abstract({ style: 'modal', values: { 'preview-stages': 1 } });
  out.abstract = { width: a.width, height: a.height, lanes: a.report.lanes };
  wt.terminate();
} catch (e) {
  out.failure = String((e && e.stack) || e);
}
window.__results = out;
`;

let app;
before(() => {
  app = scratchApp('bundler-app', packTarball(), {
    'index.html': page('/src/main.js'),
    'src/main.js': MAIN,
    // esbuild does not follow `new Worker(new URL(...))`: the README's setup.
    'src/esbuild-main.js': `import './wholetone-setup.js';\nimport './main.js';\n`,
    'src/wholetone-setup.js': `import { setDefaults } from 'wholetone';\nsetDefaults({ workerUrl: '/wholetone/worker/worker.mjs' });\n`,
  });
  cpSync(path.join(root, 'web/samples/chelsea.png'), path.join(app, 'public/photo.png'));
  cpSync(path.join(root, 'tests/data/small.png'), path.join(app, 'public/small.png'));
});

// Opens the built (or served) app and checks the element and the API.
async function checkApp(t, options) {
  const { page: p, problems } = await openApp(t, '/', options);
  await p.waitForFunction(() => window.__results, null, { timeout: 60000 });
  const r = await p.evaluate(() => window.__results);
  assert.equal(r.failure, undefined);
  assert.match(r.version, /\d+\.\d+/);
  assert.equal(r.loaded.width, 451);
  assert.ok(r.segmented.regions > 300, JSON.stringify(r.segmented));
  assert.equal(r.final.done, true);
  assert.deepEqual(r.rendered, { width: 451, height: 300, view: 'result', connect: null });
  const lanes = await p.evaluate(() => Math.max(1, Math.min(8, navigator.hardwareConcurrency || 1)));
  assert.equal(r.abstract.lanes, lanes, 'the abstraction grew in the lane workers');
  assert.ok(r.abstract.width > 0);
  await assertBw(assert, p, '#api');
  await p.waitForSelector('#el[state="done"]', { timeout: 30000 });
  await assertBw(assert, p, '#el canvas');
  assert.deepEqual(problems, []);
}

const copyPublic = (dist) => {
  for (const f of ['photo.png', 'small.png']) copyFileSync(path.join(app, 'public', f), path.join(dist, f));
};

test('Vite: production build (no configuration)', async (t) => {
  const { build } = await import('vite');
  await build({ root: app, logLevel: 'warn', build: { outDir: 'dist-vite', emptyOutDir: true } });
  await checkApp(t, { root: path.join(app, 'dist-vite') });
});

test('Vite: dev server (no configuration)', async (t) => {
  const { createServer } = await import('vite');
  const server = await createServer({
    root: app,
    logLevel: 'warn',
    server: { host: '127.0.0.1', port: 0 },
  });
  await server.listen();
  t.after(() => server.close());
  const origin = server.resolvedUrls.local[0].replace(/\/$/, '');
  await checkApp(t, { origin });
});

test('webpack 5: production build (no configuration)', async (t) => {
  const { default: webpack } = await import('webpack');
  const dist = path.join(app, 'dist-webpack');
  const stats = await new Promise((resolve, reject) =>
    webpack({
      mode: 'production',
      context: app,
      entry: './src/main.js',
      output: { path: dist, clean: true },
    }).run((err, s) => (err ? reject(err) : resolve(s))),
  );
  assert.equal(stats.hasErrors(), false, stats.toString({ all: false, errors: true }));
  writeFileSync(path.join(dist, 'index.html'), page('/main.js', { module: false }));
  copyPublic(dist);
  // Every file webpack wrote is its own: the worker chunks and the .wasm.
  const names = stats.toJson({ all: false, assets: true }).assets.map((a) => a.name);
  assert.ok(
    names.some((n) => n.endsWith('.wasm')),
    names.join(' '),
  );
  await checkApp(t, { root: dist });
});

test('esbuild: production build (README: copy web/, setDefaults)', async (t) => {
  const { build } = await import('esbuild');
  const dist = path.join(app, 'dist-esbuild');
  await build({
    entryPoints: [path.join(app, 'src/esbuild-main.js')],
    bundle: true,
    format: 'esm',
    minify: true,
    outfile: path.join(dist, 'main.js'),
    logLevel: 'warning',
  });
  cpSync(path.join(app, 'node_modules/wholetone/web'), path.join(dist, 'wholetone'), { recursive: true });
  writeFileSync(path.join(dist, 'index.html'), page('/main.js'));
  copyPublic(dist);
  assert.ok(readFileSync(path.join(dist, 'main.js'), 'utf8').length > 1000);
  await checkApp(t, { root: dist });
});
