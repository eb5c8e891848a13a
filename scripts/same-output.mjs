// same-output.mjs - checks that a change leaves every output byte-identical
// to an earlier commit: a refactoring tool, not a test tier.
//
//   node scripts/same-output.mjs REF            compare the working tree's build with REF
//   node scripts/same-output.mjs REF --wasm     also compare the wasm module (Session,
//                                                abstraction) through node
//
// REF (a commit, tag or branch) is checked out with `git worktree` under
// build/same-output/src and built there (native CLI; with --wasm also the
// embind module), cached by commit. The working tree must already be built
// (scripts/build.sh native, and wasm for --wasm). Then every case below runs
// with both CLIs: PNG, SVG, CSV and label files must be equal byte for byte,
// JSON equal after removing wall-clock fields (timings, memory, rates).
// Two kinds of intended change are told apart from real differences:
//  - "extended": a JSON output whose every value of the reference (by key,
//    recursively; RENAMED lists renamed keys) is unchanged, with new keys
//    added (a report that gained fields);
//  - "re-encoded": an SVG whose bytes differ but which rsvg-convert renders
//    the same (at most 0.1 % of pixels off by more than 16 levels), or a
//    PNG whose bytes differ but whose pixels are equal.
// Photos: tests/data and, where present, ../shared/data.
// Prints one line per case and "same-output: N same, N extended, N
// re-encoded, N differ"; exit 1 on any real difference.
import { spawnSync } from 'node:child_process';
import { createRequire } from 'node:module';
import { existsSync, mkdirSync, readFileSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { decodePng, rgba } from '../tests/node/png.mjs';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const args = process.argv.slice(2);
const ref = args.find((a) => !a.startsWith('--'));
const withWasm = args.includes('--wasm');
if (!ref) {
  console.error('usage: node scripts/same-output.mjs REF [--wasm]');
  process.exit(2);
}

function sh(cmd, argv, opts = {}) {
  const r = spawnSync(cmd, argv, {
    cwd: opts.cwd || root,
    encoding: 'utf8',
    maxBuffer: 1 << 28,
    env: Object.assign({}, process.env, opts.env || {}),
  });
  if (opts.check !== false && r.status !== 0)
    throw new Error(`${cmd} ${argv.join(' ')} failed (${r.status}):\n${(r.stderr || '').slice(-2000)}`);
  return r;
}

// ---- the reference build ------------------------------------------------------
const sha = sh('git', ['rev-parse', ref]).stdout.trim();
const work = path.join(root, 'build/same-output');
const src = path.join(work, 'src');
mkdirSync(work, { recursive: true });
if (!existsSync(path.join(src, '.git'))) sh('git', ['worktree', 'add', '--detach', src, sha]);
const have = sh('git', ['rev-parse', 'HEAD'], { cwd: src }).stdout.trim();
if (have !== sha) sh('git', ['checkout', '--detach', '-q', sha], { cwd: src });
const jobs = process.env.WT_JOBS || '2';
const env = { NODE_PATH: '/usr/share/nodejs' };
const refNative = path.join(src, 'build/native');
if (!existsSync(path.join(refNative, 'CMakeCache.txt')))
  sh('cmake', ['-S', src, '-B', refNative, '-DCMAKE_BUILD_TYPE=Release'], { env });
sh('cmake', ['--build', refNative, '-j' + jobs, '--target', 'wholetone'], { env });
const refWasm = path.join(src, 'build/wasm');
if (withWasm) {
  if (!existsSync(path.join(refWasm, 'CMakeCache.txt')))
    sh(
      'emcmake',
      [
        'cmake',
        '-S',
        src,
        '-B',
        refWasm,
        '-DCMAKE_BUILD_TYPE=Release',
        '-DCMAKE_CROSSCOMPILING_EMULATOR=/usr/bin/node',
      ],
      { env },
    );
  sh('cmake', ['--build', refWasm, '-j' + jobs, '--target', 'wholetone_wasm'], { env });
}

// ---- the cases ------------------------------------------------------------------
const fixtures = path.join(root, 'tests/data');
const shared = path.resolve(root, '../shared/data');
const photos = [path.join(fixtures, 'small.png'), path.join(fixtures, 'small.jpg')];
if (existsSync(shared))
  for (const f of ['bsds_108005.jpg', 'bsds_42049.jpg', 'bsds_189080.jpg', 'skimage_chelsea.png'])
    if (existsSync(path.join(shared, f))) photos.push(path.join(shared, f));
const gt = existsSync(path.join(shared, 'bsds_108005_gt1.png'))
  ? path.join(shared, 'bsds_108005_gt1.png')
  : null;

// Each case: [name, args with {out}/{in} placeholders]. {out} is the case's
// output folder, so every file a case writes is compared.
const cases = [];
for (const p of photos) {
  const b = path.basename(p).replace(/\.[^.]+$/, '') + (p.endsWith('.jpg') ? '-jpg' : '');
  for (const m of ['meanshift', 'fh', 'slic', 'slico', 'quickshift', 'regiongrowth'])
    cases.push([
      `${b}-segment-${m}`,
      [
        'segment',
        p,
        '--method',
        m,
        '-o',
        '{out}/labels.png',
        '--overlay',
        '{out}/overlay.png',
        '--json',
        ...(m === 'regiongrowth' ? ['--growth-budget', '3000'] : []),
      ],
    ]);
  for (const seed of [1, 2])
    cases.push([
      `${b}-threshold-seed${seed}`,
      [
        'threshold',
        p,
        '--seed',
        String(seed),
        '-o',
        '{out}/bw.png',
        '--svg',
        '{out}/bw.svg',
        '--report',
        '{out}/report.json',
        '--json',
      ],
    ]);
  cases.push([
    `${b}-threshold-post`,
    [
      'threshold',
      p,
      '--preset',
      'Colour, boundary, 86% black',
      '--open',
      '1',
      '--close',
      '1',
      '--edge-lines',
      '0.3',
      '-o',
      '{out}/bw.png',
      '--svg',
      '{out}/bw.svg',
      '--dump-graph',
      '{out}/graph.json',
      '--trace',
      '{out}/trace.csv',
    ],
  ]);
  cases.push([
    `${b}-threshold-fix`,
    ['threshold', p, '--fix', '{out}/../fixes.json', '-o', '{out}/bw.png', '--report', '{out}/report.json'],
  ]);
  cases.push([
    `${b}-threshold-paper`,
    [
      'threshold',
      p,
      '--algorithm',
      'paper',
      '--w-area',
      '1',
      '--target-area',
      '0.3',
      '-o',
      '{out}/bw.png',
      '--report',
      '{out}/report.json',
    ],
  ]);
  for (const style of ['modal', 'rdp', 'fourier', 'bw', 'palette']) {
    const extra = style === 'palette' ? ['--palette-from', photos[0], '--k', '5'] : [];
    const vec = style === 'rdp' || style === 'fourier' ? ['--svg', '{out}/a.svg'] : [];
    cases.push([
      `${b}-abstract-${style}`,
      [
        'abstract',
        p,
        '--style',
        style,
        '--growth-budget',
        '2000',
        '-o',
        '{out}/a.png',
        '--regions-overlay',
        '{out}/regions.png',
        '--json',
        ...vec,
        ...extra,
      ],
    ]);
  }
  cases.push([`${b}-info`, ['info', p]]);
  cases.push([`${b}-trace`, ['trace', p, '-o', '{out}/t.svg', '--png', '{out}/t.png', '--scale', '2']]);
  cases.push([`${b}-resize`, ['resize', p, '97x61', '-o', '{out}/r.png']]);
  cases.push([`${b}-blur`, ['blur', p, '--sigma', '2', '-o', '{out}/b.png']]);
}
cases.push(['small-abstract-exact', ['abstract', photos[0], '-o', '{out}/a.png', '--json']]);
cases.push([
  'small-abstract-exact-threads',
  [
    'abstract',
    photos[0],
    '--style',
    'rdp',
    '--growth-threads',
    '3',
    '-o',
    '{out}/a.png',
    '--svg',
    '{out}/a.svg',
    '--json',
  ],
]);
cases.push([
  'small-threshold-labels',
  [
    'threshold',
    photos[0],
    '--labels',
    '{out}/../small-labels.png',
    '-o',
    '{out}/bw.png',
    '--report',
    '{out}/report.json',
  ],
]);
if (gt) {
  const tiger = path.join(shared, 'bsds_108005.jpg');
  cases.push([
    'tiger-features',
    [
      'threshold',
      tiger,
      '--features',
      gt,
      '--w-group',
      '1',
      '-o',
      '{out}/bw.png',
      '--report',
      '{out}/report.json',
      '--dump-graph',
      '{out}/graph.json',
    ],
  ]);
  cases.push(['tiger-segment-eval', ['segment', tiger, '--method', 'slic', '--eval', gt, '--json']]);
}
cases.push(['params-json', ['params', '--json']]);
cases.push(['bad-weights', ['threshold', photos[0], '--w-col', 'nan', '-o', '{out}/x.png']]);
cases.push(['bad-file', ['threshold', path.join(fixtures, 'bad/truncated.png'), '-o', '{out}/x.png']]);

// Wall-clock fields differ from run to run.
const CLOCK = new Set([
  'timings',
  'cpuTimings',
  'memory',
  'peakRssKb',
  'sweepsPerSec',
  'visitsPerSec',
  'ms',
  'segmentMs',
  'file',
]);
function stripClock(v) {
  if (Array.isArray(v)) return v.map(stripClock);
  if (v && typeof v === 'object') {
    const o = {};
    for (const [k, x] of Object.entries(v)) if (!CLOCK.has(k)) o[k] = stripClock(x);
    return o;
  }
  return v;
}
// Text output: numbers of milliseconds vary; compare with them blanked.
const blankMs = (s) =>
  s.replace(/[0-9.]+ ms/g, '# ms').replace(/\/[^ ]*build\/same-output\/(ref|cur)\//g, '/OUT/');

function runSide(side, cli, dir) {
  rmSync(dir, { recursive: true, force: true });
  mkdirSync(dir, { recursive: true });
  writeFileSync(
    path.join(dir, 'fixes.json'),
    JSON.stringify({
      fixes: [
        { x: 5, y: 5, value: 'black' },
        { x: 30, y: 20, value: 'white' },
        { region: 2, value: 1 },
      ],
    }),
  );
  const lab = sh(cli, ['segment', photos[0], '--method', 'slic', '-o', path.join(dir, 'small-labels.png')]);
  void lab;
  const results = {};
  for (const [name, argv] of cases) {
    const out = path.join(dir, name);
    mkdirSync(out, { recursive: true });
    const a = argv.map((x) => x.replace('{out}', out));
    const r = sh(cli, a, { check: false });
    writeFileSync(path.join(out, 'stdout.txt'), r.stdout || '');
    writeFileSync(path.join(out, 'stderr.txt'), `${r.status}\n${r.stderr || ''}`);
    results[name] = out;
  }
  return results;
}

// Keys renamed on purpose (reference name -> current name).
const RENAMED = { finalTemperature: 'temperature' };
// Every value of `ref` is in `cur` (recursively: objects by key, arrays
// element by element with the same length).
function extends_(ref, cur) {
  if (Array.isArray(ref))
    return Array.isArray(cur) && cur.length === ref.length && ref.every((x, i) => extends_(x, cur[i]));
  if (ref && typeof ref === 'object') {
    if (!cur || typeof cur !== 'object' || Array.isArray(cur)) return false;
    return Object.keys(ref).every((k) => extends_(ref[k], cur[k in cur ? k : RENAMED[k]]));
  }
  return JSON.stringify(ref) === JSON.stringify(cur);
}

function rendersTheSame(fa, fb) {
  if (!existsSync('/usr/bin/rsvg-convert')) return false;
  const pa = fa + '.render.png',
    pb = fb + '.render.png';
  if (sh('rsvg-convert', [fa, '-o', pa], { check: false }).status !== 0) return false;
  if (sh('rsvg-convert', [fb, '-o', pb], { check: false }).status !== 0) return false;
  const x = decodePng(readFileSync(pa)),
    y = decodePng(readFileSync(pb));
  if (x.width !== y.width || x.height !== y.height || x.channels !== y.channels) return false;
  let off = 0;
  for (let i = 0; i < x.data.length; i += x.channels) {
    let d = 0;
    for (let k = 0; k < x.channels; k++) d = Math.max(d, Math.abs(x.data[i + k] - y.data[i + k]));
    if (d > 16) off++;
  }
  return off <= 0.001 * x.width * x.height;
}

// PNGs of other bytes but the same pixels (e.g. a black-and-white picture
// written with 1 bit per pixel instead of 8).
function samePixels(x, y) {
  try {
    const a = decodePng(x),
      b = decodePng(y);
    if (a.width !== b.width || a.height !== b.height) return false;
    const pa = rgba(a),
      pb = rgba(b);
    return pa.length === pb.length && pa.every((v, i) => v === pb[i]);
  } catch {
    return false;
  }
}

// [kind, message] per file that is not byte-identical; kind is 'extended',
// 're-encoded' or 'differ'.
function compareDirs(a, b) {
  const diffs = [];
  const files = new Set([...readdirSync(a), ...readdirSync(b)]);
  for (const f of [...files].sort()) {
    const fa = path.join(a, f),
      fb = path.join(b, f);
    if (f.endsWith('.render.png')) continue;
    if (!existsSync(fa) || !existsSync(fb)) {
      diffs.push(['differ', `${f}: only in ${existsSync(fa) ? 'ref' : 'current'}`]);
      continue;
    }
    const x = readFileSync(fa),
      y = readFileSync(fb);
    if (x.equals(y)) continue;
    let same = false;
    const tx = x.toString('utf8').trim(),
      ty = y.toString('utf8').trim();
    if (f.endsWith('.json') || (f === 'stdout.txt' && tx.startsWith('{'))) {
      let jx, jy;
      try {
        jx = stripClock(JSON.parse(tx));
        jy = stripClock(JSON.parse(ty));
      } catch {
        jx = jy = undefined;
      }
      same = jx !== undefined && JSON.stringify(jx) === JSON.stringify(jy);
      if (!same && jx !== undefined && extends_(jx, jy)) {
        diffs.push(['extended', `${f} gains keys`]);
        continue;
      }
    } else if (f.endsWith('.txt')) {
      same = blankMs(tx) === blankMs(ty);
    } else if (f.endsWith('.svg') && rendersTheSame(fa, fb)) {
      diffs.push(['re-encoded', `${f} renders the same`]);
      continue;
    } else if (f.endsWith('.png') && samePixels(x, y)) {
      diffs.push(['re-encoded', `${f} has the same pixels`]);
      continue;
    }
    if (!same) diffs.push(['differ', `${f} differs`]);
  }
  return diffs;
}

const counts = { same: 0, extended: 0, 're-encoded': 0, differ: 0 };
const refOut = runSide('ref', path.join(refNative, 'wholetone'), path.join(work, 'ref'));
const curOut = runSide('cur', path.join(root, 'build/native/wholetone'), path.join(work, 'cur'));
for (const [name] of cases) {
  const d = compareDirs(refOut[name], curOut[name]);
  const kind = d.some(([k]) => k === 'differ')
    ? 'differ'
    : d.some(([k]) => k === 're-encoded')
      ? 're-encoded'
      : d.length
        ? 'extended'
        : 'same';
  counts[kind]++;
  console.log(`${kind.padEnd(10)} ${name}${d.length ? ': ' + d.map(([, m]) => m).join('; ') : ''}`);
}

// ---- the wasm module: Session (the page's thresholding) and the abstraction ---------
async function moduleOutputs(dir) {
  const create = createRequire(import.meta.url)(path.join(dir, 'wholetone.js'));
  const M = await create({ wasmBinary: readFileSync(path.join(dir, 'wholetone.wasm')) });
  const out = {};
  for (const p of photos.slice(0, 3)) {
    const b = path.basename(p);
    const bytes = readFileSync(p);
    const s = new M.Session();
    s.loadImage(bytes);
    s.setParams({ 'w-area': 1, 'target-area': 0.4, open: 1, 'edge-lines': 0.4 });
    s.segment();
    s.fixAt(3, 3, 1);
    while (!s.step(1e9).done);
    s.setParams({ 'w-alike': 2 });
    while (!s.step(5000).done);
    out[`${b}-session.png`] = Buffer.from(s.exportPng());
    out[`${b}-session.svg`] = s.exportSvg();
    out[`${b}-session-segments`] = Buffer.from(s.render('segments'));
    out[`${b}-session-mean`] = Buffer.from(s.render('mean'));
    out[`${b}-session-assignment`] = Buffer.from(s.bestAssignment());
    s.delete();
    for (const style of ['modal', 'rdp', 'bw']) {
      const r = M.abstract(bytes, style, { 'growth-budget': 2000 });
      out[`${b}-abstract-${style}.png`] = Buffer.from(r.png);
      out[`${b}-abstract-${style}.svg`] = String(r.svg);
    }
  }
  return out;
}
if (withWasm) {
  const a = await moduleOutputs(path.join(src, 'web/engine'));
  const b = await moduleOutputs(path.join(root, 'web/engine'));
  const svgDir = path.join(work, 'wasm-svg');
  mkdirSync(svgDir, { recursive: true });
  for (const k of Object.keys(a)) {
    let kind = (Buffer.isBuffer(a[k]) ? a[k].equals(b[k]) : a[k] === b[k]) ? 'same' : 'differ';
    if (kind === 'differ' && k.endsWith('.svg')) {
      const fa = path.join(svgDir, 'ref-' + k),
        fb = path.join(svgDir, 'cur-' + k);
      writeFileSync(fa, a[k]);
      writeFileSync(fb, b[k]);
      if (rendersTheSame(fa, fb)) kind = 're-encoded';
    }
    counts[kind]++;
    console.log(`${kind.padEnd(10)} wasm ${k}`);
  }
}
console.log(
  `same-output: ${counts.same} same, ${counts.extended} extended, ${counts['re-encoded']} re-encoded, ` +
    `${counts.differ} differ (reference ${sha.slice(0, 10)})`,
);
process.exit(counts.differ ? 1 : 0);
