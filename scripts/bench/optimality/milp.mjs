// milp.mjs - exact optimum of a dumped artistic-thresholding graph
// (`wholetone threshold --dump-graph`, format wholetone-graph/1) with the
// COIN-OR CBC MILP solver from Debian (installed here on demand, never a
// product dependency).
//
// Model (x_i = 1 for black):
//   C_col   = sum_i A_i/WH (dWhite_i + x_i (dBlack_i - dWhite_i))
//   z_e     = x_a XOR x_b, linearised: z >= x_a - x_b, z >= x_b - x_a,
//             z <= x_a + x_b, z <= 2 - x_a - x_b
//   C_alike = sum_e l_e d_e^k p_e (1 - z_e) / sum_e l_e p_e
//   C_opp   = sum_e l_e (1 - d_e^k) z_e / sum_e l_e
//   C_area  = t >= +-(sum_i A_i x_i / WH - T)
//   C_group = sum_k (1 - s_k / n_k) / M with s_k <= |2 u_k - n_k| through a
//             binary y_k (s_k <= 2u-n + 2n y_k, s_k <= n-2u + 2n (1-y_k))
//   minimise (sum_t w_t C_t) / sum_t w_t (constants added back afterwards).
import { spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';

export function ensureCbc() {
  if (spawnSync('dpkg', ['-s', 'coinor-cbc'], { stdio: 'ignore' }).status === 0) return;
  console.error('optimality: installing coinor-cbc from Debian (benchmark only)');
  let r = spawnSync('apt-get', ['install', '-y', 'coinor-cbc'], {
    stdio: 'inherit',
    env: { ...process.env, DEBIAN_FRONTEND: 'noninteractive' },
  });
  if (r.status !== 0) {
    spawnSync('apt-get', ['update'], { stdio: 'inherit' });
    r = spawnSync('apt-get', ['install', '-y', 'coinor-cbc'], {
      stdio: 'inherit',
      env: { ...process.env, DEBIAN_FRONTEND: 'noninteractive' },
    });
  }
  if (r.status !== 0) throw new Error('could not install coinor-cbc');
}

const pw = (d, k) => (d > 0 ? Math.pow(d, k) : 0);

// The paper's energy for an assignment (independent of the C++ engine).
export function energyOf(g, x) {
  const wh = g.width * g.height;
  const w = g.weights;
  let col = 0,
    black = 0;
  g.regions.forEach((r, i) => {
    col += (r.area * (x[i] ? r.dBlack : r.dWhite)) / wh;
    if (x[i]) black += r.area;
  });
  const area = Math.abs(black / wh - g.targetArea);
  let sumLp = 0,
    sumL = 0,
    alike = 0,
    opp = 0;
  for (const e of g.edges) {
    const de = pw(e.d, g.exponent);
    sumLp += e.length * e.p;
    sumL += e.length;
    if (x[e.a] === x[e.b]) alike += e.length * de * e.p;
    else opp += e.length * (1 - de);
  }
  if (sumLp > 0) alike /= sumLp;
  if (sumL > 0) opp /= sumL;
  let group = 0;
  const nf = g.numFeatures || 0;
  if (nf > 0) {
    const u = new Array(nf).fill(0),
      n = new Array(nf).fill(0);
    g.regions.forEach((r, i) => {
      if (r.feature >= 0) {
        n[r.feature]++;
        if (x[i]) u[r.feature]++;
      }
    });
    for (let k = 0; k < nf; ++k) if (n[k] > 0) group += 1 - Math.abs(2 * u[k] - n[k]) / n[k];
    group /= nf;
  }
  const ws = w.col + w.area + w.alike + w.opp + w.group;
  const total = (w.col * col + w.area * area + w.alike * alike + w.opp * opp + w.group * group) / ws;
  return { total, col, area, alike, opp, group };
}

const num = (v) => (Math.abs(v) < 1e-300 ? '0' : v.toPrecision(17));

// CPLEX LP text. The objective is multiplied by `scale` for the solver's
// tolerances; `offset` is the constant part (unscaled).
export function writeLp(g, scale = 1e6) {
  const wh = g.width * g.height;
  const w = g.weights;
  const ws = w.col + w.area + w.alike + w.opp + w.group;
  const obj = new Map();
  const add = (name, c) => obj.set(name, (obj.get(name) || 0) + c);
  let offset = 0;
  const cons = [];
  const bounds = [];
  const binaries = [];
  g.regions.forEach((r, i) => {
    binaries.push(`x${i}`);
    offset += (w.col * r.area * r.dWhite) / wh / ws;
    add(`x${i}`, (w.col * r.area * (r.dBlack - r.dWhite)) / wh / ws);
    if (r.fixed === 0 || r.fixed === 1) bounds.push(`x${i} = ${r.fixed}`);
  });
  let sumLp = 0,
    sumL = 0;
  for (const e of g.edges) {
    sumLp += e.length * e.p;
    sumL += e.length;
  }
  g.edges.forEach((e, k) => {
    const de = pw(e.d, g.exponent);
    const ca = sumLp > 0 ? (w.alike * e.length * de * e.p) / sumLp / ws : 0;
    const co = sumL > 0 ? (w.opp * e.length * (1 - de)) / sumL / ws : 0;
    offset += ca;
    const cz = co - ca;
    if (cz === 0) return;
    add(`z${k}`, cz);
    // Only the constraints that bind in the minimisation are needed:
    // cz > 0 wants z small (lower bounds), cz < 0 wants z large (upper bounds).
    if (cz > 0) {
      cons.push(`z${k} - x${e.a} + x${e.b} >= 0`, `z${k} + x${e.a} - x${e.b} >= 0`);
    } else {
      cons.push(`z${k} - x${e.a} - x${e.b} <= 0`, `z${k} + x${e.a} + x${e.b} <= 2`);
    }
    bounds.push(`0 <= z${k} <= 1`);
  });
  if (w.area > 0) {
    add('t', w.area / ws);
    const terms = g.regions.map((r, i) => `${num(r.area / wh)} x${i}`).join('\n  + ');
    cons.push(`t - ${terms.replace(/\n {2}\+ /g, '\n  - ')} >= ${num(-g.targetArea)}`);
    cons.push(`t + ${terms} >= ${num(g.targetArea)}`);
  }
  const nf = g.numFeatures || 0;
  if (w.group > 0 && nf > 0) {
    const members = Array.from({ length: nf }, () => []);
    g.regions.forEach((r, i) => {
      if (r.feature >= 0) members[r.feature].push(i);
    });
    members.forEach((m, k) => {
      const n = m.length;
      if (!n) return;
      offset += w.group / nf / ws;
      add(`s${k}`, -w.group / nf / n / ws);
      binaries.push(`y${k}`);
      const u = m.map((i) => `2 x${i}`).join('\n  + ');
      cons.push(`s${k} - ${u.replace(/\n {2}\+ /g, '\n  - ')} - ${2 * n} y${k} <= ${-n}`);
      cons.push(`s${k} + ${u} + ${2 * n} y${k} <= ${3 * n}`);
      bounds.push(`0 <= s${k} <= ${n}`);
    });
  }
  const lines = [
    'Minimize',
    ' obj: ' +
      ([...obj].map(([v, c]) => `${c >= 0 ? '+' : '-'} ${num(Math.abs(c) * scale)} ${v}`).join('\n  ') ||
        '0 x0'),
    'Subject To',
  ];
  cons.forEach((c, i) => lines.push(` c${i}: ${c}`));
  lines.push('Bounds', ...bounds.map((b) => ' ' + b), 'Binaries', ' ' + binaries.join(' '), 'End', '');
  return { lp: lines.join('\n'), offset, scale };
}

// Solves; returns the solver's assignment, its energy (recomputed exactly),
// whether optimality was proven, and the proven lower bound.
// The optimum depends only on the graph and weights (not on our annealer),
// so solutions are cached by a hash of the LP model (set WT_CBC_NOCACHE=1 to
// re-solve).
export function solveGraph(graphPath, { timeLimit = 60, workDir }) {
  const g = JSON.parse(readFileSync(graphPath, 'utf8'));
  const { lp, offset, scale } = writeLp(g);
  const cacheDir = path.join(os.tmpdir(), 'wt-cbc-cache');
  const key = createHash('sha1').update(lp).update(String(timeLimit)).digest('hex');
  const cacheFile = path.join(cacheDir, key + '.json');
  if (!process.env.WT_CBC_NOCACHE && existsSync(cacheFile)) {
    const c = JSON.parse(readFileSync(cacheFile, 'utf8'));
    return { ...c, energy: energyOf(g, c.x), graph: g, cached: true };
  }
  ensureCbc();
  const lpPath = `${workDir}/${graphPath.split('/').pop()}.lp`;
  const solPath = `${lpPath}.sol`;
  writeFileSync(lpPath, lp);
  const t0 = performance.now();
  const r = spawnSync(
    'cbc',
    [
      lpPath,
      'sec',
      String(timeLimit),
      'threads',
      '1',
      'ratioGap',
      '0',
      'allowableGap',
      '1e-7',
      'solve',
      'solution',
      solPath,
    ],
    { encoding: 'utf8', maxBuffer: 64 << 20 },
  );
  const ms = performance.now() - t0;
  if (r.status !== 0) throw new Error(`cbc failed: ${r.stderr || r.stdout}`);
  const out = r.stdout;
  const sol = readFileSync(solPath, 'utf8').split('\n');
  const status = sol[0] || '';
  const x = new Array(g.regions.length).fill(0);
  for (const line of sol.slice(1)) {
    const f = line.trim().split(/\s+/);
    if (f.length >= 3 && /^x\d+$/.test(f[1])) x[Number(f[1].slice(1))] = Math.round(Number(f[2]));
  }
  const proven = /^Optimal/.test(status);
  // Lower bound: "Objective value" when optimal, else the best possible value.
  let bound = null;
  const mb = out.match(/best possible ([-\d.e+]+)/i) || out.match(/Objective value:\s+([-\d.e+]+)/);
  if (mb) bound = Number(mb[1]) / scale + offset;
  mkdirSync(cacheDir, { recursive: true });
  writeFileSync(cacheFile, JSON.stringify({ x, proven, bound, status: status.trim(), ms }));
  return { x, energy: energyOf(g, x), proven, bound, status: status.trim(), ms, graph: g };
}
