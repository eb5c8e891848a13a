// Region-growth abstraction, the paper's exact result (as abstract.mjs), with
// the regions split into 2 lanes (--growth-threads 2): natively the lanes grow
// on 2 threads; the wasm CLI runs them one after another, so its column shows
// what the split costs on one core (lanes stop hidden regions a little later).
// The picture is byte-identical to the one-lane run (tests/unit/
// tests/unit/abstract/test_lanes.cpp, tests/node/abstract.test.mjs).
const full = process.env.BENCH_ABSTRACT_FULL === '1';
export default {
  name: 'abstract-regiongrowth-threads2',
  inputs: ({ resized1024, dataDir }) => [
    { label: 'tiger 481x321 ~1240 seeds', path: `${dataDir}/bsds_108005.jpg` },
    ...(full ? [{ label: 'tiger 1024x680 ~3970 seeds', path: resized1024('bsds_108005.jpg') }] : []),
  ],
  args: (photo, out) => [
    'abstract',
    photo,
    '-o',
    `${out}.png`,
    '--json',
    '--growth-threads',
    '2',
    ...(photo.includes('1024x680') ? ['--detail-threshold', '1.5'] : []),
  ],
  timeMs: (json) => json.timings.abstract,
  extra: (json) => ({
    seeds: json.seeds.count,
    pixelsVisited: json.pixelsVisited,
    hiddenRegions: json.regions.hiddenRegions,
    growthMs: json.timings.growth,
    peakBytes: json.memory.peakBytes,
  }),
};
