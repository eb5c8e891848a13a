// The bad-input corpus (issue 9): odd but valid images, broken images,
// feature maps of the wrong size or with 70,000 labels, and CLI arguments
// that are NaN, Inf, negative, huge, empty or of the wrong type, for
// `info`, `segment`, `threshold`, `trace` and `abstract`. Each case either
// succeeds with a documented result or exits with status 2 and one line on
// stderr; either way within 5 CPU seconds (10 for the wasm CLI, 15 under
// ASan). Runs on the native CLI, the wasm CLI, and
// (when build/asan exists, as in `npm test`) the ASan+UBSan CLI, which must
// print no sanitizer report. The generated files come from
// tests/data/bad/generate.sh.
import { encodeGreyPng } from './png.mjs';
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { fixtures, nativeCli, root, wasmCli } from './support.mjs';

const asanCli = path.join(root, 'build/asan/wholetone');
const bad = (f) => path.join(fixtures, 'bad', f);
const small = path.join(fixtures, 'small.png');
const dir = mkdtempSync(path.join(tmpdir(), 'wt-bad-'));
process.on('exit', () => rmSync(dir, { recursive: true, force: true }));
const out = (name) => path.join(dir, name);

// Runs one CLI and measures its CPU seconds (user + system, from
// /usr/bin/time when installed; else wall time): the 5 s budget is for the
// work itself, not for the queue on a shared, loaded machine. A 60 s wall
// timeout still catches hangs.
const timeBin = existsSync('/usr/bin/time') ? '/usr/bin/time' : null;
function run(kind, args) {
  const argv =
    kind === 'native'
      ? [nativeCli, ...args]
      : kind === 'wasm'
        ? [process.execPath, wasmCli, ...args]
        : [asanCli, ...args];
  const timeFile = path.join(dir, 'time.txt');
  // timeout(1) kills the whole process group at 60 s (time(1) alone would
  // leave the CLI running when spawnSync kills it).
  const cmd = [
    'timeout',
    '-s',
    'KILL',
    '60',
    ...(timeBin ? [timeBin, '-f', '%U %S', '-o', timeFile] : []),
    ...argv,
  ];
  const t0 = Date.now();
  const r = spawnSync(cmd[0], cmd.slice(1), {
    cwd: root,
    timeout: 90000,
    maxBuffer: 64 << 20,
    env: {
      ...process.env,
      ASAN_OPTIONS: 'detect_leaks=1',
      UBSAN_OPTIONS: 'print_stacktrace=1:halt_on_error=1',
    },
  });
  let seconds = (Date.now() - t0) / 1000;
  if (timeBin && r.status !== null) {
    const [u, s] = readFileSync(timeFile, 'utf8').trim().split('\n').pop().split(' ').map(Number);
    if (Number.isFinite(u + s)) seconds = u + s;
  }
  // time(1) and timeout(1) report a signal-killed child as exit status 128+n.
  const status = r.status > 128 ? null : r.status;
  return {
    status,
    signal: r.signal ?? (status === null && r.status ? `exit ${r.status}` : null),
    stdout: r.stdout,
    stderr: r.stderr,
    seconds,
  };
}

function pngSize(file) {
  const b = readFileSync(file);
  return [b.readUInt32BE(16), b.readUInt32BE(20)];
}

// [name, argv, expectation]: a RegExp = exit 2 with one matching line;
// a function = exit 0, then the function checks the result.
const ok = (check = () => {}) => check;
const imageCases = [
  [
    '1x1 PNG: info',
    ['info', bad('one-by-one.png'), '--json'],
    ok((r) => assert.deepEqual([JSON.parse(r.stdout).width, JSON.parse(r.stdout).height], [1, 1])),
  ],
  ...['meanshift', 'fh', 'slic', 'slico', 'quickshift', 'regiongrowth'].map((m) => [
    `1x1 PNG: segment ${m} gives one region`,
    ['segment', bad('one-by-one.png'), '--method', m, '--json'],
    ok((r) => assert.equal(JSON.parse(r.stdout).regions, 1)),
  ]),
  [
    '1x1 PNG: threshold',
    ['threshold', bad('one-by-one.png'), '-o', out('1x1.png')],
    ok(() => assert.deepEqual(pngSize(out('1x1.png')), [1, 1])),
  ],
  [
    '1x1 PNG: trace',
    ['trace', bad('one-by-one.png'), '-o', out('1x1.svg')],
    ok(() => assert.match(readFileSync(out('1x1.svg'), 'utf8'), /<svg/)),
  ],
  [
    '1x1 PNG: abstract',
    ['abstract', bad('one-by-one.png'), '-o', out('1x1a.png')],
    ok(() => assert.deepEqual(pngSize(out('1x1a.png')), [1, 1])),
  ],
  [
    '1x100000 PNG: info',
    ['info', bad('tall-1x100000.png'), '--json'],
    ok((r) => assert.equal(JSON.parse(r.stdout).height, 100000)),
  ],
  [
    '1x100000 PNG: threshold (fh)',
    ['threshold', bad('tall-1x100000.png'), '--method', 'fh', '-o', out('tall.png')],
    ok(() => assert.deepEqual(pngSize(out('tall.png')), [1, 100000])),
  ],
  [
    '1x100000 PNG: segment slic',
    ['segment', bad('tall-1x100000.png'), '--method', 'slic', '--json'],
    ok((r) => assert.ok(JSON.parse(r.stdout).regions >= 1)),
  ],
  ['1x100000 PNG: trace', ['trace', bad('tall-1x100000.png'), '-o', out('tall.svg')], ok()],
  [
    '16-bit PNG: info',
    ['info', bad('grey-16bit.png'), '--json'],
    ok((r) => assert.equal(JSON.parse(r.stdout).width, 32)),
  ],
  ['16-bit PNG: threshold', ['threshold', bad('grey-16bit.png'), '-o', out('g16.png')], ok()],
  [
    'palette PNG with transparency: threshold',
    ['threshold', bad('palette-transparent.png'), '-o', out('pal.png')],
    ok(),
  ],
  [
    'CMYK JPEG: info',
    ['info', bad('cmyk.jpg'), '--json'],
    ok((r) => assert.equal(JSON.parse(r.stdout).format, 'jpeg')),
  ],
  ['CMYK JPEG: threshold', ['threshold', bad('cmyk.jpg'), '-o', out('cmyk.png')], ok()],
  [
    'progressive JPEG: threshold',
    ['threshold', bad('progressive.jpg'), '-o', out('prog.png')],
    ok(() => assert.deepEqual(pngSize(out('prog.png')), [48, 32])),
  ],
  [
    'animated GIF: first frame',
    ['threshold', bad('animated.gif'), '-o', out('gif.png')],
    ok(() => assert.deepEqual(pngSize(out('gif.png')), [24, 16])),
  ],
  [
    'feature map of the wrong size',
    ['threshold', small, '--features', bad('features-wrong-size.png'), '-o', out('f.png')],
    /10x10.*64x43|64x43.*10x10/,
  ],
  [
    'feature map with 70,000 labels',
    [
      'threshold',
      bad('photo-280x250.png'),
      '--features',
      bad('features-70000.png'),
      // The default optimiser with its default parameters: its work bound
      // (max-visits, anneal.h) compresses the schedule on 70,000 regions.
      '--method',
      'slic',
      '-o',
      out('f70k.png'),
      '--report',
      out('f70k.json'),
    ],
    ok(() => {
      const rep = JSON.parse(readFileSync(out('f70k.json'), 'utf8'));
      assert.equal(rep.regions, 70000);
      assert.equal(rep.algorithm, 'default');
      assert.ok(rep.visits <= 3000000 + 70000, `visits ${rep.visits}`);
    }),
  ],
  [
    'feature map that is not an image',
    ['threshold', small, '--features', bad('text.png'), '-o', out('f.png')],
    /not a recognised image/,
  ],
  [
    'truncated label PNG for --labels',
    ['threshold', small, '--labels', bad('truncated.png'), '-o', out('f.png')],
    /truncated|corrupt/,
  ],
  ['trace of a directory', ['trace', bad('a-directory.png'), '-o', out('d.svg')], /is a directory/],
  ['abstract of an empty file', ['abstract', bad('empty.png'), '-o', out('e.png')], /empty file/],
  ['segment of a header that lies', ['segment', bad('huge-header.png')], /above the limit/],
  // Papercut and stencil (issue 19): a frame needs connect; widths must fit the picture; a
  // 1x1 picture is one piece (or none).
  [
    'threshold --frame with --connect none',
    ['threshold', small, '--frame', '3', '-o', out('c.png')],
    /frame: a frame is part of the piece that holds together; it needs --connect black or white/,
  ],
  [
    'threshold --connect with a bridge wider than the picture',
    ['threshold', small, '--connect', 'black', '--bridge-width', '60', '-o', out('c.png')],
    /bridge-width: 60 pixels is not narrower than the 64x43 picture/,
  ],
  [
    'threshold --connect with bridge-mm wider than the picture at its print size',
    [
      'threshold',
      small,
      '--connect',
      'white',
      '--physical-width',
      '10',
      '--bridge-mm',
      '8',
      '-o',
      out('c.png'),
    ],
    /bridge-mm: 8 mm is 51 pixels at 10 mm wide, not narrower than the 64x43 picture/,
  ],
  [
    'threshold --connect with a frame that leaves nothing',
    ['threshold', small, '--connect', 'black', '--frame', '30', '-o', out('c.png')],
    /frame: 30 pixels a side leaves nothing of the 64x43 picture/,
  ],
  [
    'threshold --connect black on a 1x1 picture',
    ['threshold', bad('one-by-one.png'), '--connect', 'black', '-o', out('c1.png')],
    /bridge-width: 3 pixels is not narrower than the 1x1 picture/,
  ],
];

// Arguments: every command, values of every bad kind.
const badValues = [
  ['NaN', 'NaN'],
  ['Inf', 'inf'],
  ['-Inf', '-inf'],
  ['negative', '-3'],
  ['huge', '1e308'],
  ['empty', ''],
  ['wrong type', 'abc'],
  ['trailing junk', '3x'],
  ['hex', '0x10'],
];
const argTargets = [
  ['segment', ['segment', small, '--method', 'slic'], ['slic-region-size', 'hs', 'fh-k']],
  ['threshold', ['threshold', small, '-o', out('t.png')], ['w-col', 'target-area', 'subgraph', 'seed']],
  ['trace', ['trace', small, '-o', out('t.svg')], ['alphamax', 'turdsize']],
  ['abstract', ['abstract', small, '-o', out('a.png')], ['hops', 'growth-k', 'palette-k']],
];
const argCases = [];
for (const [cmd, base, flags] of argTargets) {
  for (const flag of flags) {
    for (const [what, v] of badValues) {
      // '0x10' is 16 for strtod: a valid number where 16 is in range.
      if (what === 'hex') continue;
      if (what === 'negative' && flag === 'seed') continue; // covered below
      argCases.push([`${cmd} --${flag} ${what}`, [...base, `--${flag}`, v], new RegExp(flag)]);
    }
  }
}
argCases.push(
  ['threshold --seed negative', ['threshold', small, '-o', out('t.png'), '--seed', '-1'], /seed/],
  [
    'threshold --method of the wrong type',
    ['threshold', small, '-o', out('t.png'), '--method', '7'],
    /method/,
  ],
  ['threshold --preset unknown', ['threshold', small, '-o', out('t.png'), '--preset', 'nope'], /preset/],
  ['segment --br-radius NaN', ['segment', small, '--eval', small, '--br-radius', 'NaN'], /br-radius/],
  ['segment --br-radius negative', ['segment', small, '--eval', small, '--br-radius', '-2'], /br-radius/],
  ['segment --br-radius huge', ['segment', small, '--eval', small, '--br-radius', '1e308'], /br-radius/],
  [
    'trace --scale NaN',
    ['trace', small, '-o', out('s.svg'), '--png', out('s.png'), '--scale', 'NaN'],
    /scale/,
  ],
  [
    'trace --scale Inf',
    ['trace', small, '-o', out('s.svg'), '--png', out('s.png'), '--scale', 'inf'],
    /scale/,
  ],
  [
    'trace --scale negative',
    ['trace', small, '-o', out('s.svg'), '--png', out('s.png'), '--scale', '-1'],
    /scale/,
  ],
  [
    'trace --scale huge',
    ['trace', small, '-o', out('s.svg'), '--png', out('s.png'), '--scale', '1e308'],
    /scale/,
  ],
  [
    'trace --scale tiny',
    ['trace', small, '-o', out('s.svg'), '--png', out('s.png'), '--scale', '1e-9'],
    /scale/,
  ],
  [
    'trace --scale trailing junk',
    ['trace', small, '-o', out('s.svg'), '--png', out('s.png'), '--scale', '2x'],
    /scale/,
  ],
  ['abstract --k empty', ['abstract', small, '-o', out('a.png'), '--k', ''], /palette-k/],
  ['abstract --style unknown', ['abstract', small, '-o', out('a.png'), '--style', 'cubist'], /style/],
  ['segment --max-pixels below the image', ['segment', small, '--max-pixels', '100'], /above the limit/],
  [
    'threshold writing into a directory',
    ['threshold', small, '-o', bad('a-directory.png')],
    /a-directory.png/,
  ],
  [
    'fix list that is not JSON',
    ['threshold', small, '-o', out('t.png'), '--fix', bad('text.png')],
    /text.png/,
  ],
  [
    'fix list with a region out of range',
    ['threshold', small, '-o', out('t.png'), '--fix', out('fix-range.json')],
    /outside/,
  ],
  [
    'a feature fix for a feature the map lacks',
    [
      'threshold',
      small,
      '--features',
      out('features-ok.png'),
      '--fix-feature',
      '7=white',
      '-o',
      out('t.png'),
    ],
    /--fix-feature: fix 0: feature 7 does not exist \(the features are 0, 1\)/,
  ],
  [
    'a feature fix that is not ID=black|white|free',
    ['threshold', small, '--features', out('features-ok.png'), '--fix-feature', '1=grey', '-o', out('t.png')],
    /--fix-feature needs ID=black, ID=white or ID=free/,
  ],
  [
    'a feature fix without a feature map',
    ['threshold', small, '--fix-feature', '1=white', '-o', out('t.png')],
    /--fix-feature needs --features/,
  ],
  [
    'a fix list naming a feature without a feature map',
    ['threshold', small, '-o', out('t.png'), '--fix', out('fix-feature.json')],
    /fix 0: feature 2 does not exist: no features are painted or loaded/,
  ],
  [
    'fix list with a pixel out of range',
    ['threshold', small, '-o', out('t.png'), '--fix', out('fix-pixel.json')],
    /outside/,
  ],
  [
    'fix list with a NaN-like value',
    ['threshold', small, '-o', out('t.png'), '--fix', out('fix-nan.json')],
    /fix-nan.json/,
  ],
);
writeFileSync(out('fix-range.json'), '[{"region": 99999999, "value": "black"}]');
writeFileSync(out('fix-feature.json'), '[{"feature": 2, "value": "white"}]');
writeFileSync(
  out('features-ok.png'),
  encodeGreyPng(64, 43, (x) => (x < 32 ? 0 : 1)),
);
writeFileSync(out('fix-pixel.json'), '[{"x": 1e300, "y": -1e300, "value": 1}]');
writeFileSync(out('fix-nan.json'), '[{"x": NaN, "y": 0, "value": 1}]');

export const corpusSize = imageCases.length + argCases.length;

function check(kind, name, args, expect) {
  // CPU seconds; ASan+UBSan is ~3x slower, the wasm CLI ~1.3x plus V8's
  // up-front optimising compile of every function it calls (wasm/cli-pre.js).
  const limit = kind === 'asan' ? 15 : kind === 'wasm' ? 10 : 5;
  const r = run(kind, args);
  const err = r.stderr.toString();
  const where = `${kind}: ${name}: status ${r.status} ${r.signal ?? ''} ${err.slice(0, 500)}`;
  assert.doesNotMatch(err, /Sanitizer|runtime error|Aborted|RuntimeError/, where);
  if (expect instanceof RegExp) {
    assert.equal(r.status, 2, where);
    assert.equal(err.split('\n').filter(Boolean).length, 1, where);
    assert.match(err, expect, where);
  } else {
    assert.equal(r.status, 0, where);
    expect(r);
  }
  assert.ok(r.seconds < limit, `${where}: took ${r.seconds} s (limit ${limit} s)`);
}

// Runs every case and reports all failures at once.
function checkAll(kind, cases) {
  const failures = [];
  for (const [name, args, expect] of cases) {
    try {
      check(kind, name, args, expect);
    } catch (e) {
      failures.push(e.message.split('\n')[0]);
    }
  }
  assert.deepEqual(failures, []);
}

const kinds = process.env.WT_BAD_KINDS?.split(',') ?? [
  'native',
  'wasm',
  ...(existsSync(asanCli) ? ['asan'] : []),
];
for (const kind of kinds) {
  test(`${kind} CLI: bad and odd images (${imageCases.length} cases)`, () => {
    checkAll(kind, imageCases);
  });
  test(`${kind} CLI: bad argument values (${argCases.length} cases)`, () => {
    checkAll(kind, argCases);
  });
}
