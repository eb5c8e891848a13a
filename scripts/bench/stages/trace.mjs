// Trace stage: our Selinger 2003 tracer (`wholetone trace`) against Debian's
// potrace on the same bitmaps (photos thresholded at 50% grey, as PBM).
//   - trace time: ours (json.timings.trace) vs libpotrace's potrace_trace()
//     alone (scripts/bench/peers/potrace_peer.c, a fresh process per
//     repetition, so both are first calls);
//   - whole process: `wholetone trace X.pbm -o X.svg` vs `potrace -s X.pbm`;
//   - Bezier segments (a corner counts as one, as potrace counts) and SVG
//     bytes, ours / potrace's;
//   - fidelity: both SVGs rendered by rsvg-convert, % of pixels clearly on
//     the other side (< 64 where the bitmap is white, > 192 where black).
// Times are wall-clock medians; the CPU-time medians (process CPU clock for
// the trace calls, user+sys from wait4 for whole processes) are in
// `extra` and printed too: on a loaded machine they are the fairer ratio.
// Goals (issue 5): trace <= 1.5x potrace_trace, whole CLI <= 1x potrace -s,
// segments and bytes within 1.2x, disagreement no worse than potrace's.
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { decodePng } from '../../../tests/node/png.mjs';

const work = mkdtempSync(path.join(tmpdir(), 'wt-bench-trace-'));

function run(cmd, args, opts = {}) {
  const t0 = process.hrtime.bigint();
  const r = spawnSync(cmd, args, { maxBuffer: 256 << 20, ...opts });
  const ms = Number(process.hrtime.bigint() - t0) / 1e6;
  if (r.status !== 0) throw new Error(`${cmd} ${args.join(' ')}: ${r.stderr || r.error}`);
  return { ms, stdout: r.stdout.toString() };
}

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};

// Debian packages the peers need, installed once (idempotent).
function ensurePackages() {
  const want = ['potrace', 'libpotrace-dev', 'librsvg2-bin'];
  const missing = want.filter((p) => spawnSync('dpkg', ['-s', p]).status !== 0);
  if (missing.length) {
    console.error(`trace bench: installing ${missing.join(' ')}`);
    spawnSync('apt-get', ['update', '-qq'], { stdio: 'inherit' });
    run('apt-get', ['install', '-y', '-qq', '--no-install-recommends', ...missing], {
      env: { ...process.env, DEBIAN_FRONTEND: 'noninteractive' },
    });
  }
}

// Runs a command under peers/cputime.c: CPU (user + sys) ms of the process.
let cputimeExe = null;
function timed(cmd, args) {
  const r = spawnSync(cputimeExe, [cmd, ...args], { maxBuffer: 256 << 20 });
  if (r.status !== 0) throw new Error(`${cmd} ${args.join(' ')}: ${r.stderr}`);
  const m = /WTCPU ([\d.]+)/.exec(r.stderr.toString());
  return { cpuMs: Number(m[1]), stdout: r.stdout.toString() };
}

function buildPeer(root) {
  const src = path.join(root, 'scripts/bench/peers/potrace_peer.c');
  const exe = path.join(work, 'potrace_peer');
  if (!existsSync(exe)) run('cc', ['-O2', src, '-lpotrace', '-o', exe]);
  cputimeExe = path.join(work, 'cputime');
  if (!existsSync(cputimeExe))
    run('cc', ['-O2', path.join(root, 'scripts/bench/peers/cputime.c'), '-o', cputimeExe]);
  return exe;
}

// An 8-bit PNG file as {w, h, ch, px} (tests/node/png.mjs).
function readPng(file) {
  const png = decodePng(readFileSync(file));
  return { w: png.width, h: png.height, ch: png.channels, px: png.data };
}

function readPbm(file) {
  const d = readFileSync(file);
  const m = /^P4\s+(\d+)\s+(\d+)\s/.exec(d.toString('latin1', 0, 64));
  const w = Number(m[1]),
    h = Number(m[2]),
    off = m[0].length,
    rb = (w + 7) >> 3;
  const bits = new Uint8Array(w * h);
  for (let y = 0; y < h; ++y)
    for (let x = 0; x < w; ++x) bits[y * w + x] = (d[off + y * rb + (x >> 3)] >> (7 - (x & 7))) & 1;
  return { w, h, bits };
}

function disagreementPercent(svg, bm) {
  const png = svg.replace(/\.svg$/, '') + '-rsvg.png';
  run('rsvg-convert', ['-b', 'white', '-w', String(bm.w), '-h', String(bm.h), '-o', png, svg]);
  const r = readPng(png);
  let bad = 0;
  for (let i = 0; i < bm.w * bm.h; ++i) {
    const g = r.px[i * r.ch];
    if ((bm.bits[i] && g > 192) || (!bm.bits[i] && g < 64)) ++bad;
  }
  return (100 * bad) / (bm.w * bm.h);
}

// The thresholded bitmaps, made once with our CLI (50% grey -> PBM).
const pbmCache = new Map();
function pbmOf(root, image, label) {
  if (!pbmCache.has(image)) {
    const out = path.join(work, label.replace(/[^\w]+/g, '_') + '.pbm');
    run(path.join(root, 'build/native/wholetone'), ['trace', image, '--pbm', out]);
    pbmCache.set(image, out);
  }
  return pbmCache.get(image);
}

const root = path.resolve(path.dirname(new URL(import.meta.url).pathname), '../../..');

export default {
  name: 'trace',
  inputs: ({ resized1024, dataDir }) => [
    { label: 'bsds_3096 1024x680', path: pbmOf(root, resized1024('bsds_3096.jpg'), 'bsds_3096_1024') },
    { label: 'FreshFlower 1600x1203', path: pbmOf(root, `${dataDir}/mate_FreshFlower.jpg`, 'flower') },
    { label: 'RainDrops 1920x1200', path: pbmOf(root, `${dataDir}/mate_RainDrops.jpg`, 'raindrops') },
  ],
  args: (pbm, out) => ['trace', pbm, '-o', out + '.svg', '--json'],
  timeMs: (json) => json.timings.trace,
  extra: (json) => ({ segments: json.segments, svgBytes: json.svgBytes, paths: json.paths }),
  peers: async (ctx) => {
    ensurePackages();
    const peer = buildPeer(ctx.root);
    const pbm = ctx.photo;
    const base = path.join(work, path.basename(pbm, '.pbm'));
    const ours = path.join(ctx.root, 'build/native/wholetone');
    // Alternate the three measurements so machine load hits them alike.
    const lib = [],
      libCpu = [],
      potraceWall = [],
      oursWall = [],
      oursTrace = [],
      oursCpu = [];
    const potraceProcCpu = [],
      oursProcCpu = [];
    let info = {};
    for (let i = 0; i < ctx.reps; ++i) {
      info = JSON.parse(run(peer, [pbm, '1']).stdout);
      lib.push(info.ms);
      libCpu.push(info.cpuMs);
      const r = run(ours, ['trace', pbm, '-o', base + '-ours.svg', '--json']);
      oursWall.push(r.ms);
      const j = JSON.parse(r.stdout);
      oursTrace.push(j.timings.trace);
      oursCpu.push(j.timings.traceCpu);
      potraceWall.push(run('potrace', ['-s', pbm, '-o', base + '-potrace.svg']).ms);
      oursProcCpu.push(timed(ours, ['trace', pbm, '-o', base + '-ours.svg']).cpuMs);
      potraceProcCpu.push(timed('potrace', ['-s', pbm, '-o', base + '-potrace.svg']).cpuMs);
    }
    const warm = JSON.parse(run(peer, [pbm, String(Math.max(3, ctx.reps))]).stdout);
    const bm = readPbm(pbm);
    const oursJson = JSON.parse(run(ours, ['trace', pbm, '-o', base + '-ours.svg', '--json']).stdout);
    const oursBytes = statSync(base + '-ours.svg').size;
    const potraceBytes = statSync(base + '-potrace.svg').size;
    const oursDis = disagreementPercent(base + '-ours.svg', bm);
    const potraceDis = disagreementPercent(base + '-potrace.svg', bm);
    const fidelity = {
      oursSegments: oursJson.segments,
      potraceSegments: info.segments,
      segmentRatio: oursJson.segments / info.segments,
      oursBytes,
      potraceBytes,
      bytesRatio: oursBytes / potraceBytes,
      oursDisagreePct: oursDis,
      potraceDisagreePct: potraceDis,
    };
    const cpu = {
      oursTraceCpuMs: median(oursCpu),
      potraceTraceCpuMs: median(libCpu),
      traceCpuRatio: median(oursCpu) / median(libCpu),
      oursProcessCpuMs: median(oursProcCpu),
      potraceProcessCpuMs: median(potraceProcCpu),
      processCpuRatio: median(oursProcCpu) / median(potraceProcCpu),
    };
    console.log(
      `  trace ${path.basename(pbm)}: CPU time trace ${cpu.oursTraceCpuMs.toFixed(2)} vs ` +
        `potrace_trace ${cpu.potraceTraceCpuMs.toFixed(2)} ms = ${cpu.traceCpuRatio.toFixed(2)}x; ` +
        `whole process ${cpu.oursProcessCpuMs.toFixed(0)} vs potrace -s ` +
        `${cpu.potraceProcessCpuMs.toFixed(0)} ms = ${cpu.processCpuRatio.toFixed(2)}x`,
    );
    console.log(
      `  trace ${path.basename(pbm)}: segments ${oursJson.segments}/${info.segments} = ` +
        `${fidelity.segmentRatio.toFixed(3)}, bytes ${oursBytes}/${potraceBytes} = ` +
        `${fidelity.bytesRatio.toFixed(3)}, disagreement ours ${oursDis.toFixed(3)}% vs potrace ` +
        `${potraceDis.toFixed(3)}%, potrace_trace warm ${warm.ms.toFixed(2)} ms`,
    );
    return [
      {
        name: 'potrace_trace',
        ms: median(lib),
        compare: median(oursTrace),
        extra: { warmMs: warm.ms, oursTraceMs: median(oursTrace), ...cpu, ...fidelity },
      },
      {
        name: 'potrace -s',
        ms: median(potraceWall),
        compare: median(oursWall),
        extra: { oursWallMs: median(oursWall) },
      },
    ];
  },
};
