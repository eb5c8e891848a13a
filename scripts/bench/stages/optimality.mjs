// Optimality stage (issue 4 "Optimality"): for BSDS photos x weight mixes,
// the annealer's best energy (default algorithm, timed natively and in wasm)
// against the exact optimum of the dumped graph from the CBC MILP solver
// (Debian coinor-cbc, installed by ../optimality/milp.mjs on first use, 60 s
// limit). The "peer" row is CBC: its ms is the solver's time, and the gap
// (ours - optimum) / optimum in % is printed per row and kept in extra.
// Goal: gap <= 0.1 % on every row. Standalone table:
//   node scripts/bench/optimality/run.mjs
import { mkdirSync, readFileSync, symlinkSync, existsSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { solveGraph, energyOf } from '../optimality/milp.mjs';
import { kMixes, pickMethod } from '../optimality/run.mjs';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../..');
const native = path.join(root, 'build/native/wholetone');
const work = path.join(os.tmpdir(), 'wt-bench-optimality');
// bsds_108005 (959 regions) is left to the standalone table: CBC cannot
// prove its optima within 60 s.
const photos = ['bsds_3096.jpg', 'bsds_42049.jpg', 'bsds_189080.jpg', 'bsds_253027.jpg'];
// Inputs are photo x mix; each gets its own path (a symlink) so args() can
// find the mix from the path alone.
const table = new Map();
let method = null;

export default {
  name: 'optimality',
  inputs: ({ dataDir }) => {
    mkdirSync(work, { recursive: true });
    method = method || pickMethod(native);
    const out = [];
    for (const p of photos)
      kMixes.forEach((mix, k) => {
        const link = path.join(work, `${p.replace(/\.\w+$/, '')}-mix${k}.jpg`);
        if (!existsSync(link)) symlinkSync(path.join(dataDir, p), link);
        table.set(link, mix);
        out.push({ label: `${p.replace(/\.jpg$/, '')} ${mix.name}`, path: link });
      });
    return out;
  },
  args: (photo, out) => [
    'threshold',
    photo,
    ...method,
    ...table.get(photo).flags,
    '-o',
    `${out}.png`,
    '--report',
    `${out}.report.json`,
    '--dump-graph',
    `${out}.graph.json`,
    '--json',
  ],
  timeMs: (json) => json.timings.anneal,
  peers: async (ctx) => {
    const out = path.join(ctx.tmpDir, `optimality-${path.basename(ctx.input.path)}`);
    const sol = solveGraph(`${out}.graph.json`, { timeLimit: 60, workDir: ctx.tmpDir });
    const report = JSON.parse(readFileSync(`${out}.report.json`, 'utf8'));
    const ours = energyOf(sol.graph, report.assignment).total;
    const ref = sol.proven ? sol.energy.total : Math.min(sol.energy.total, ours);
    const gapPct = (100 * (ours - ref)) / ref;
    console.log(
      `  optimality ${ctx.input.label}: N=${sol.graph.regions.length} ours ${ours.toFixed(8)} ` +
        `optimum ${sol.energy.total.toFixed(8)} (${sol.proven ? 'proven' : 'not proven, bound ' + sol.bound}) gap ${gapPct.toFixed(4)} %`,
    );
    return [
      {
        name: 'cbc-optimum',
        ms: sol.ms,
        extra: {
          ours,
          optimum: sol.energy.total,
          proven: sol.proven,
          bound: sol.bound,
          gapPct,
          regions: sol.graph.regions.length,
        },
      },
    ];
  },
};
