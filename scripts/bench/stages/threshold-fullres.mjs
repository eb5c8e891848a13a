// threshold-fullres: issue 15's full-resolution goals, natively on one core:
// `wholetone threshold PHOTO -o out.png` end to end (decode -> PNG) at
// 12 MP (goal < 5 s) and 40 MP (goal < 20 s), every pixel optimised, the
// default pipeline (mean shift); and the same 12 MP photo with a 3 MP and a
// 1 MP working copy (the output still at 4000x3000, drawn from the vectors).
// Time: the process CPU time of the whole run as the report gives it
// (`cpuTimings.total`), so other jobs on the machine do not count; `extra`
// holds each stage's CPU ms, the goal and whether it is met.
// Inputs: copies of the CC0 sample web/samples/coffee.png made once with
// `wholetone resize` into build/bench/ (12 MP by the harness, 40 MP here).
import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../..');

function photo40mp() {
  // 7300x5470 = 39.9 MP, just inside the default max-pixels of 40,000,000.
  const out = path.join(root, 'build/bench/coffee-7300x5470.png');
  if (!existsSync(out)) {
    mkdirSync(path.dirname(out), { recursive: true });
    const r = spawnSync(path.join(root, 'build/native/wholetone'), [
      'resize',
      path.join(root, 'web/samples/coffee.png'),
      '7300x5470',
      '-o',
      out,
    ]);
    if (r.status !== 0) throw new Error(`resize coffee.png to 7300x5470: ${r.stderr}`);
  }
  return out;
}

const GOALS = { '12MP': 5000, '40MP': 20000 };
const cpuTotal = (json) => json.cpuTimings.total;

// The phone-like JPEG: the same photo upscaled with a little grain
// (tests/e2e/big-photo.mjs, made in Chromium by the e2e tier or by
// `node scripts/bench/web.mjs --only big`, cached under build/photos/).
// Grain gives mean shift about 2.5x the regions and windows of the smooth
// copy, so it is the harder and more realistic case.
function grainy12mp() {
  const file = path.join(root, 'build/photos/coffee-4000x3000-o1.jpg');
  if (existsSync(file))
    return [{ label: 'coffee 12MP grainy JPEG', path: file, nativeOnly: true, goal: '12MP' }];
  console.error(
    'threshold-fullres: no build/photos/coffee-4000x3000-o1.jpg (made by the e2e tier or ' +
      '`node scripts/bench/web.mjs --only big`): the grainy 12 MP row is skipped',
  );
  return [];
}

export default {
  name: 'threshold-fullres',
  inputs: ({ photo12mp }) => [
    { label: 'coffee 12MP 4000x3000', path: photo12mp(), nativeOnly: true, goal: '12MP' },
    ...grainy12mp(),
    { label: 'coffee 40MP 7300x5470', path: photo40mp(), nativeOnly: true, goal: '40MP' },
    { label: 'coffee 12MP, 3 MP working', path: photo12mp(), nativeOnly: true, working: 3e6 },
    { label: 'coffee 12MP, 1 MP working', path: photo12mp(), nativeOnly: true, working: 1e6 },
  ],
  // input: the row above (its working size, if any).
  args: (photo, out, input) => [
    'threshold',
    photo,
    '-o',
    out + '.png',
    '--json',
    ...(input && input.working ? ['--working-pixels', String(input.working)] : []),
  ],
  timeMs: (json) => cpuTotal(json),
  extra: (json, input) => {
    const goal = input && input.goal ? GOALS[input.goal] : undefined;
    const total = cpuTotal(json);
    return {
      cpuMs: json.cpuTimings,
      regions: json.regions,
      working: `${json.workingWidth}x${json.workingHeight} of ${json.width}x${json.height}`,
      goalMs: goal,
      met: goal === undefined ? undefined : total < goal,
    };
  },
};
