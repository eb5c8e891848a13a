// package.mjs - assembles the npm package in build/package/ (run by
// `scripts/build.sh wasm` after the module is built): the files the root
// package.json's `files` lists, at the same paths, with every .js/.mjs file
// minified by esbuild (a dev dependency already, for the bundler tests), so
// that the package stays under issue 18's 300 KB gzipped: the shipped
// scripts' comments and names are about half their bytes. Each file is
// minified on its own (no bundling): module syntax, `new URL('…',
// import.meta.url)` and `new Worker(new URL(…), {type: 'module'})` stay as
// written, so bundlers still find the worker and the .wasm. The package.json
// written there has no scripts or devDependencies (they are the
// repository's); CHANGELOG.md is copied as it is, and README.md is the
// repository's README cut to what a package user reads (the introduction,
// the embedding section, the limits and the licences; the studio, the CLI,
// the architecture, tests and benchmarks stay in the repository): the full
// README is 24 KB of the tarball gzipped, the package's README 7 KB.
// `npm pack build/package` (the benchmark, the tests) and
// `npm publish build/package` use it.
//   node scripts/package.mjs
import { copyFileSync, mkdirSync, readFileSync, readdirSync, rmSync, statSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { transformSync } from 'esbuild';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const out = path.join(root, 'build/package');
const pkg = JSON.parse(readFileSync(path.join(root, 'package.json'), 'utf8'));

// The files of one `files` entry: a folder (trailing /), a glob in the last
// path part (only `*` is used), or one file.
function expand(entry) {
  const abs = path.join(root, entry);
  if (entry.endsWith('/')) {
    const walk = (d) =>
      readdirSync(d).flatMap((f) =>
        statSync(path.join(d, f)).isDirectory() ? walk(path.join(d, f)) : [path.join(d, f)],
      );
    return walk(abs).map((f) => path.relative(root, f));
  }
  if (entry.includes('*')) {
    const dir = path.dirname(entry);
    const rx = new RegExp('^' + path.basename(entry).replace(/\./g, '\\.').replace(/\*/g, '[^/]*') + '$');
    return readdirSync(path.join(root, dir))
      .filter((f) => rx.test(f))
      .map((f) => path.join(dir, f));
  }
  statSync(abs); // throws for a missing file: the package would lack it
  return [entry];
}

rmSync(out, { recursive: true, force: true });
const files = [...new Set(pkg.files.flatMap(expand))];
for (const rel of files) {
  const src = path.join(root, rel);
  const dst = path.join(out, rel);
  mkdirSync(path.dirname(dst), { recursive: true });
  if (/\.m?js$/.test(rel)) {
    const code = readFileSync(src, 'utf8');
    // .mjs: an ES module (its top-level names may be shortened); .js: a
    // classic script (worker-core.js, protocol.js), whose top-level names
    // are globals and stay.
    const r = transformSync(code, {
      loader: 'js',
      minify: true,
      format: rel.endsWith('.mjs') ? 'esm' : undefined,
      legalComments: 'none',
      sourcefile: rel,
    });
    writeFileSync(dst, r.code);
  } else {
    copyFileSync(src, dst);
  }
}
// The package's README: the repository README's introduction (before its
// first section) and the sections named here, in the README's order.
const PACKAGE_SECTIONS = ['Embedding wholetone in your page', 'Limits', 'Licences'];
const readme = readFileSync(path.join(root, 'README.md'), 'utf8');
const parts = readme.split(/^(?=## )/m);
const kept = parts.filter((p, i) => i === 0 || PACKAGE_SECTIONS.some((t) => p.startsWith(`## ${t}\n`)));
if (kept.length !== PACKAGE_SECTIONS.length + 1)
  throw new Error('package.mjs: a README section named in PACKAGE_SECTIONS is missing');
writeFileSync(
  path.join(out, 'README.md'),
  kept.join('').trimEnd() +
    "\n\nThis is the package's part of the README; the full README (the studio, the CLI, the\n" +
    'architecture, the tests and the benchmarks) is in the source repository.\n',
);
const { scripts, devDependencies, ...published } = pkg; // eslint-disable-line no-unused-vars
writeFileSync(path.join(out, 'package.json'), JSON.stringify(published, null, 2) + '\n');
