// run.mjs - optimality table: our annealer's best energy against CBC's
// proven optimum on dumped region graphs, for several weight mixes.
//   node scripts/bench/optimality/run.mjs [--photos a.jpg,b.jpg] [--method meanshift]
//        [--time 60] [--extra "--algorithm paper"] [--native build/native/wholetone]
// Prints one row per photo x mix and a JSON summary on the last line.
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, existsSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { solveGraph, energyOf } from './milp.mjs';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../..');
const dataDir = path.resolve(root, '../shared/data');

export const kMixes = [
  { name: 'colour only', flags: ['--w-col', '1', '--w-area', '0', '--w-alike', '0', '--w-opp', '0'] },
  { name: 'colour+boundary', flags: ['--w-col', '1', '--w-area', '0', '--w-alike', '1', '--w-opp', '1'] },
  { name: 'boundary-heavy', flags: ['--w-col', '0.5', '--w-area', '0', '--w-alike', '2', '--w-opp', '1'] },
  {
    name: 'col+bnd+area 0.2',
    flags: ['--w-col', '1', '--w-area', '1', '--target-area', '0.2', '--w-alike', '1', '--w-opp', '1'],
  },
  {
    name: 'col+bnd+area 0.86',
    flags: ['--w-col', '1', '--w-area', '2', '--target-area', '0.86', '--w-alike', '1', '--w-opp', '1'],
  },
];

// Segmenter: mean shift when this build has it, else Felzenszwalb.
export function pickMethod(native) {
  const r = spawnSync(native, [
    'segment',
    path.join(dataDir, 'bsds_3096.jpg'),
    '--method',
    'meanshift',
    '--json',
  ]);
  return r.status === 0 ? ['--method', 'meanshift'] : ['--method', 'fh', '--fh-k', '100'];
}

export function optimalityRow({ native, photo, mix, method, extra = [], timeLimit = 60, workDir }) {
  const base = path.join(
    workDir,
    `${path.basename(photo).replace(/\.\w+$/, '')}-${mix.name.replace(/\W+/g, '_')}`,
  );
  const args = [
    'threshold',
    photo,
    ...method,
    ...mix.flags,
    ...extra,
    '-o',
    `${base}.png`,
    '--report',
    `${base}.report.json`,
    '--dump-graph',
    `${base}.graph.json`,
    '--json',
  ];
  const r = spawnSync(native, args, { encoding: 'utf8' });
  if (r.status !== 0) throw new Error(`${args.join(' ')}: ${r.stderr}`);
  const json = JSON.parse(r.stdout);
  const report = JSON.parse(readFileSync(`${base}.report.json`, 'utf8'));
  const sol = solveGraph(`${base}.graph.json`, { timeLimit, workDir });
  const ours = energyOf(sol.graph, report.assignment).total; // re-evaluated independently
  const ref = sol.proven ? sol.energy.total : Math.min(sol.energy.total, ours);
  return {
    photo: path.basename(photo),
    mix: mix.name,
    regions: json.regions,
    ours,
    engineEnergy: report.energy.total,
    optimum: sol.energy.total,
    proven: sol.proven,
    bound: sol.bound,
    gapPct: (100 * (ours - ref)) / ref,
    annealMs: json.timings.anneal,
    solverMs: sol.ms,
  };
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const opt = (name, def) => {
    const i = process.argv.indexOf(`--${name}`);
    return i > 0 ? process.argv[i + 1] : def;
  };
  const native = path.resolve(root, opt('native', 'build/native/wholetone'));
  if (!existsSync(native)) throw new Error(`build the CLI first: ${native}`);
  const photos = opt(
    'photos',
    'bsds_3096.jpg,bsds_42049.jpg,bsds_108005.jpg,bsds_189080.jpg,bsds_253027.jpg',
  ).split(',');
  const method = opt('method') ? opt('method').split(' ') : pickMethod(native);
  const extra = opt('extra') ? opt('extra').split(' ') : [];
  const mixes = opt('mixes') ? kMixes.filter((m, i) => opt('mixes').split(',').includes(String(i))) : kMixes;
  const workDir = mkdtempSync(path.join(os.tmpdir(), 'wt-opt-'));
  const rows = [];
  console.log(`segmenter: ${method.join(' ')}  extra: ${extra.join(' ') || '-'}`);
  console.log(
    'photo'.padEnd(18) +
      'mix'.padEnd(20) +
      'N'.padStart(6) +
      'ours'.padStart(14) +
      'optimum'.padStart(14) +
      'proven'.padStart(8) +
      'gap %'.padStart(10) +
      'anneal ms'.padStart(11) +
      'cbc ms'.padStart(10),
  );
  for (const p of photos)
    for (const mix of mixes) {
      const row = optimalityRow({
        native,
        photo: path.join(dataDir, p),
        mix,
        method,
        extra,
        timeLimit: Number(opt('time', 60)),
        workDir,
      });
      rows.push(row);
      console.log(
        row.photo.padEnd(18) +
          row.mix.padEnd(20) +
          String(row.regions).padStart(6) +
          row.ours.toFixed(8).padStart(14) +
          row.optimum.toFixed(8).padStart(14) +
          String(row.proven).padStart(8) +
          row.gapPct.toFixed(4).padStart(10) +
          row.annealMs.toFixed(0).padStart(11) +
          row.solverMs.toFixed(0).padStart(10),
      );
    }
  const worst = Math.max(...rows.map((r) => r.gapPct));
  console.log(
    JSON.stringify({ worstGapPct: worst, mean: rows.reduce((s, r) => s + r.gapPct, 0) / rows.length, rows }),
  );
}
