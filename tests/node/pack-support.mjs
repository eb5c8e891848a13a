// pack-support.mjs - the npm package as a user gets it: `npm pack` of this
// repository, installed (offline, from the tarball alone) into a scratch app
// under build/, for the SSR, type and bundler tests.
import { execFileSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { root } from './support.mjs';

// Packs the npm package (build/package/, assembled by `scripts/build.sh wasm`:
// scripts/package.mjs) into a fresh folder under build/pack/ (one per call:
// test files run in parallel; removed when the process exits) and returns the
// tarball's path.
const made = [];
process.on('exit', () => {
  for (const d of made) rmSync(d, { recursive: true, force: true });
});
export function packTarball() {
  const parent = path.join(root, 'build/pack');
  mkdirSync(parent, { recursive: true });
  const dir = mkdtempSync(path.join(parent, 'p-'));
  made.push(dir);
  const out = execFileSync('npm', ['pack', '--silent', '--ignore-scripts', '--pack-destination', dir], {
    cwd: path.join(root, 'build/package'),
    encoding: 'utf8',
  });
  return path.join(dir, out.trim().split('\n').pop());
}

// A scratch app at build/<name>/ (emptied first) with package.json
// {type: module} and the tarball installed in its node_modules by npm,
// offline. files: {relative path: text} written into it. Returns its path.
export function scratchApp(name, tarball, files = {}) {
  const app = path.join(root, 'build', name);
  rmSync(app, { recursive: true, force: true });
  mkdirSync(app, { recursive: true });
  writeFileSync(
    path.join(app, 'package.json'),
    JSON.stringify({ name: `scratch-${name.replace(/\W/g, '-')}`, private: true, type: 'module' }, null, 2),
  );
  execFileSync(
    'npm',
    ['install', '--offline', '--no-audit', '--no-fund', '--loglevel=error', '--no-package-lock', tarball],
    { cwd: app, stdio: ['ignore', 'ignore', 'inherit'] },
  );
  for (const [rel, text] of Object.entries(files)) {
    mkdirSync(path.dirname(path.join(app, rel)), { recursive: true });
    writeFileSync(path.join(app, rel), text);
  }
  return app;
}
