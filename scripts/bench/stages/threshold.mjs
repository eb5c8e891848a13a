// Artistic thresholding stage (Xu & Kaplan 2008, sections 4 and 6): the full
// annealing schedule to convergence on a 1024x680 photo's region graph
// (about 1,600 regions). Goal: under 1 s natively, under 1.5 s in wasm, for
// the paper schedule; the default algorithm (with polish) is timed too.
// The segmentation is done once up front (`segment -o labels.png`, mean
// shift when the build has it, else Felzenszwalb with k chosen for ~1,600
// regions), so only graph + annealing is timed; sweeps/s and
// region-visits/s come from the CLI's --json.
import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../..');
const native = path.join(root, 'build/native/wholetone');
const work = path.join(os.tmpdir(), 'wt-bench-threshold');

function labelsFor(photoPath) {
  mkdirSync(work, { recursive: true });
  const out = path.join(work, path.basename(photoPath).replace(/\.\w+$/, '') + '.labels.png');
  if (!existsSync(out)) {
    let r = spawnSync(native, ['segment', photoPath, '--method', 'meanshift', '-o', out, '--json'], {
      encoding: 'utf8',
    });
    if (r.status !== 0) {
      r = spawnSync(native, ['segment', photoPath, '--method', 'fh', '--fh-k', '55', '-o', out, '--json'], {
        encoding: 'utf8',
      });
    }
    if (r.status !== 0) throw new Error(`segment ${photoPath}: ${r.stderr}`);
    console.error(
      `threshold stage: ${path.basename(photoPath)} -> ${JSON.parse(r.stdout).method}, ${JSON.parse(r.stdout).regions} regions`,
    );
  }
  return out;
}

const stage = (name, algorithm) => ({
  name,
  inputs: ({ resized1024 }) => [
    // mean shift (EDISON defaults) gives 1,400 and 2,035 regions at 1024x680
    { label: 'bsds_253027 1024x680', path: resized1024('bsds_253027.jpg') },
    { label: 'bsds_108005 1024x680', path: resized1024('bsds_108005.jpg') },
  ],
  args: (photo, out) => [
    'threshold',
    photo,
    '--labels',
    labelsFor(photo),
    '--algorithm',
    algorithm,
    '--json',
    '-o',
    out + '.png',
  ],
  timeMs: (json) => json.timings.graph + json.timings.anneal,
  extra: (json) => ({
    regions: json.regions,
    steps: json.temperatureSteps,
    energy: json.energy.total,
    sweepsPerSec: Math.round(json.sweepsPerSec),
    visitsPerSec: Math.round(json.visitsPerSec),
    annealMs: json.timings.anneal,
  }),
});

export default stage('threshold-paper', 'paper');
export const defaultAlgorithm = stage('threshold-default', 'default');
