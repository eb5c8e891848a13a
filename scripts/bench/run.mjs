// run.mjs - the benchmark harness (see README "Benchmarks").
//
// Every stage file in scripts/bench/stages/*.mjs exports {name, photos or
// inputs, args(photo, out, input), timeMs(json), extra?(json, input),
// peers?(ctx)}; extra.goalMs, when given, is printed beside the median. For each photo the harness
// runs `wholetone ARGS` natively and in wasm (node) alternately, BENCH_REPS
// times (default 5), takes the median of timeMs(stdout JSON) for each, then
// asks the stage's peers for their figures on the same input, and prints a
// table of medians and ratios plus bench-results/bench-<time>.json.
//   node scripts/bench/run.mjs [stage-name-substring ...]
//   BENCH_INPUTS=12MP node scripts/bench/run.mjs segment   only inputs whose label has "12MP"
// An input with nativeOnly: true runs natively only (the 12 MP cases).
import { readdirSync, mkdirSync, writeFileSync, existsSync, mkdtempSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const dataDir = path.resolve(root, '../shared/data');
const reps = Number(process.env.BENCH_REPS || 5);
const filters = process.argv.slice(2);
const tmpDir = mkdtempSync(path.join(tmpdir(), 'wt-bench-'));
const native = path.join(root, 'build/native/wholetone');
const wasmCli = path.join(root, 'build/wasm/wholetone-cli.js');

if (!existsSync(dataDir)) {
  console.error('bench: ../shared/data not found next to the project; the benchmark needs its photos');
  process.exit(2);
}

export function runCli(kind, args) {
  const [cmd, argv] = kind === 'native' ? [native, args] : [process.execPath, [wasmCli, ...args]];
  const t0 = process.hrtime.bigint();
  // Wasm: compile everything before main() (wasm/cli-pre.js), so a stage's
  // time is the engine's work, as in the page where the module is compiled once.
  const r = spawnSync(cmd, argv, {
    cwd: root,
    maxBuffer: 256 << 20,
    env: kind === 'native' ? process.env : { ...process.env, WT_WASM_EAGER: '1' },
  });
  const wallMs = Number(process.hrtime.bigint() - t0) / 1e6;
  if (r.status !== 0) throw new Error(`${kind} ${args.join(' ')}: ${r.stderr}`);
  return { json: JSON.parse(r.stdout.toString()), wallMs };
}

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};

// A 1024x680 copy of a photo (the size the issues' speed goals use).
const resizedCache = new Map();
function resized1024(photo) {
  if (!resizedCache.has(photo)) {
    const out = path.join(tmpDir, path.basename(photo).replace(/\.\w+$/, '') + '-1024x680.png');
    const r = spawnSync(native, ['resize', path.join(dataDir, photo), '1024x680', '-o', out]);
    if (r.status !== 0) throw new Error(`resize ${photo}: ${r.stderr}`);
    resizedCache.set(photo, out);
  }
  return resizedCache.get(photo);
}

// A 12 MP (4000x3000) copy of the CC0 sample web/samples/coffee.png (issue
// 15's full-resolution goals), made once with `wholetone resize` and kept in
// build/bench so repeated runs reuse it.
function photo12mp() {
  const out = path.join(root, 'build/bench/coffee-4000x3000.png');
  if (!existsSync(out)) {
    mkdirSync(path.dirname(out), { recursive: true });
    const src = path.join(root, 'web/samples/coffee.png');
    const r = spawnSync(native, ['resize', src, '4000x3000', '-o', out]);
    if (r.status !== 0) throw new Error(`resize coffee.png to 4000x3000: ${r.stderr}`);
  }
  return out;
}

const stageDir = path.join(root, 'scripts/bench/stages');
const stages = [];
for (const f of readdirSync(stageDir)
  .filter((f) => f.endsWith('.mjs'))
  .sort()) {
  const mod = await import(pathToFileURL(path.join(stageDir, f)));
  const s = mod.default;
  if (filters.length && !filters.some((x) => s.name.includes(x))) continue;
  stages.push(s);
}

const results = [];
const fmt = (x) => (x === undefined || x === null ? '-' : x >= 100 ? x.toFixed(0) : x.toFixed(2));
console.log(`wholetone benchmark: ${reps} repetitions, medians in ms (lower is better)\n`);
console.log(
  ['stage', 'input', 'native', 'wasm', 'wasm/native', 'peer', 'peer ms', 'ours/peer']
    .map((h, i) => (i < 2 ? h.padEnd(i ? 30 : 34) : h.padStart(12)))
    .join(''),
);
for (const stage of stages) {
  const inputs =
    typeof stage.inputs === 'function'
      ? stage.inputs({ resized1024, photo12mp, dataDir })
      : (stage.photos || []).map((p) => ({ label: p, path: path.join(dataDir, p) }));
  // BENCH_INPUTS=a,b: only the inputs whose label contains one of them.
  const only = (process.env.BENCH_INPUTS || '').split(',').filter(Boolean);
  for (const input of inputs.filter((x) => !only.length || only.some((o) => x.label.includes(o)))) {
    const out = path.join(tmpDir, `${stage.name}-${path.basename(input.path)}`);
    const times = { native: [], wasm: [] };
    let lastJson = {};
    const lastByKind = {};
    // nativeOnly inputs (12 MP) skip the wasm CLI: the peers' comparison is native.
    const kinds = input.nativeOnly ? ['native'] : ['native', 'wasm'];
    for (let i = 0; i < reps; ++i) {
      for (const kind of i % 2 ? [...kinds].reverse() : kinds) {
        const r = runCli(kind, stage.args(input.path, out, input));
        times[kind].push(stage.timeMs(r.json, r));
        if (kind === 'native') lastJson = r.json;
        lastByKind[kind] = r.json;
      }
    }
    const row = {
      stage: stage.name,
      input: input.label,
      native: median(times.native),
      wasm: times.wasm.length ? median(times.wasm) : undefined,
      samples: times,
      extra: stage.extra ? stage.extra(lastJson, input) : undefined,
    };
    row.wasmRatio = row.wasm === undefined ? undefined : row.wasm / row.native;
    row.peers = stage.peers
      ? await stage.peers({
          root,
          dataDir,
          tmpDir,
          reps,
          input,
          photo: input.path,
          resized1024,
          photo12mp,
          ours: row,
          runCli,
        })
      : [];
    results.push(row);
    const peers = row.peers.length ? row.peers : [{}];
    peers.forEach((p, k) => {
      const cells =
        k === 0
          ? [stage.name, input.label, fmt(row.native), fmt(row.wasm), fmt(row.wasmRatio)]
          : ['', '', '', '', ''];
      const ratio = p.ms ? (p.compare ?? row.native) / p.ms : undefined;
      console.log(
        [...cells, p.name ?? '-', fmt(p.ms), fmt(ratio)]
          .map((c, i) => {
            const cut = String(c).slice(0, i < 2 ? (i ? 29 : 33) : 12);
            return i < 2 ? cut.padEnd(i ? 30 : 34) : cut.padStart(12);
          })
          .join(''),
      );
    });
    // A stage's own lines (stage.describe(row, {native, wasm} JSON of the last runs)).
    if (stage.describe)
      for (const line of stage.describe(row, lastByKind)) console.log(`${''.padEnd(34)}${line}`);
    // A stage's goal (extra.goalMs) beside the measurement.
    if (row.extra && row.extra.goalMs !== undefined)
      console.log(
        `${''.padEnd(34)}goal < ${row.extra.goalMs} ms natively: ${fmt(row.native)} ms, ` +
          (row.native < row.extra.goalMs
            ? 'met'
            : `missed (${(row.native / row.extra.goalMs).toFixed(2)}x the goal)`),
      );
  }
}
mkdirSync(path.join(root, 'bench-results'), { recursive: true });
const file = path.join(root, 'bench-results', `bench-${new Date().toISOString().replace(/[:.]/g, '-')}.json`);
writeFileSync(file, JSON.stringify({ date: new Date().toISOString(), reps, results }, null, 1));
console.log(`\nwrote ${path.relative(root, file)}`);
