// Region-growth abstraction with the opt-in growth budget, an approximation
// (NOT the paper's result): every region stops after its 2,000 cheapest
// pixels; ownership treats capped regions as larger than complete ones. The
// default (no budget) is the paper's result, see abstract.mjs. Same inputs as abstract.mjs, both
// sizes (see there for the seed counts).
export default {
  name: 'abstract-regiongrowth-budget2000',
  inputs: ({ resized1024, dataDir }) => [
    { label: 'tiger 481x321 ~1240 seeds', path: `${dataDir}/bsds_108005.jpg` },
    { label: 'tiger 1024x680 ~3970 seeds', path: resized1024('bsds_108005.jpg') },
  ],
  args: (photo, out) => [
    'abstract',
    photo,
    '-o',
    `${out}.png`,
    '--json',
    '--growth-budget',
    '2000',
    ...(photo.includes('1024x680') ? ['--detail-threshold', '1.5'] : []),
  ],
  timeMs: (json) => json.timings.abstract,
  extra: (json) => ({
    seeds: json.seeds.count,
    regionsAfter: json.regions.afterFlattening,
    pixelsVisited: json.pixelsVisited,
    averageOverlap: json.averageOverlap,
    growthMs: json.timings.growth,
    peakBytes: json.memory.peakBytes,
  }),
};
