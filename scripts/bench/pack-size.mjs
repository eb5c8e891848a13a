// pack-size.mjs - `npm run bench` (or `npm run bench -- pack`): the npm
// package's size as a user downloads it, beside issue 18's goal (everything
// shipped under 300 KB gzipped): the tarball `npm pack` writes of the
// package as built (build/package/, scripts/package.mjs: the shipped
// scripts minified), and each file's own gzipped size, largest first.
//   node scripts/bench/pack-size.mjs
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { gzipSync } from 'node:zlib';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../build/package');
const GOAL = 300 * 1024;
const dir = mkdtempSync(path.join(tmpdir(), 'wt-pack-'));
try {
  const json = execFileSync('npm', ['pack', '--json', '--ignore-scripts', '--pack-destination', dir], {
    cwd: root,
    encoding: 'utf8',
  });
  const info = JSON.parse(json)[0];
  const tgz = statSync(path.join(dir, info.filename)).size;
  const kb = (n) => `${(n / 1024).toFixed(1)} KB`;
  console.log(`npm pack ${info.filename}: ${info.entryCount} files`);
  console.log(`  tarball (gzipped)  ${kb(tgz)}   goal < ${kb(GOAL)}: ${tgz < GOAL ? 'met' : 'missed'}`);
  console.log(`  unpacked           ${kb(info.unpackedSize)}`);
  const rows = info.files
    .map((f) => ({
      path: f.path,
      size: f.size,
      gz: gzipSync(readFileSync(path.join(root, f.path)), { level: 9 }).length,
    }))
    .sort((a, b) => b.gz - a.gz);
  for (const r of rows) console.log(`  ${kb(r.gz).padStart(9)} gz  ${kb(r.size).padStart(9)}  ${r.path}`);
} finally {
  rmSync(dir, { recursive: true, force: true });
}
