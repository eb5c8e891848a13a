// Region-growth abstraction (GI 2020), exactly as the paper: no growth
// budget (growth-budget 0), default growth-mode fast: every region that may
// own a pixel is grown to completion; regions that provably own none stop
// early, which leaves the result byte-identical (tests/unit/
// tests/unit/abstract/test_growth_exact.cpp). The speed goals of issue 6 are for about
// 1,200 seeds at 480x320 and about 4,000 seeds at 1024x680; the tiger photo
// gives ~1,240 seeds at its own 481x321 with the default detail threshold (3),
// and ~3,970 at 1024x680 with threshold 1.5 (the upscaled copy is smoother).
// The paper's rule floods: most regions cover most of the image (~1,200
// region-pixels per image pixel at 481x321, ~3,000 at 1024x680), and the
// regions that own pixels are large too, so the exact run stays slow: the
// 1024x680 run takes minutes and is only in the stage when
// BENCH_ABSTRACT_FULL=1. abstract-budget.mjs has the opt-in approximation at
// both sizes. Paper: 5 s (480x320, 1,200 seeds) and 67 s (1024x680, ~4,200
// seeds) on an i7-6700.
const full = process.env.BENCH_ABSTRACT_FULL === '1';
export default {
  name: 'abstract-regiongrowth',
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
    ...(photo.includes('1024x680') ? ['--detail-threshold', '1.5'] : []),
  ],
  timeMs: (json) => json.timings.abstract,
  extra: (json) => ({
    seeds: json.seeds.count,
    regionsBefore: json.regions.beforeFlattening,
    regionsAfter: json.regions.afterFlattening,
    pixelsVisited: json.pixelsVisited,
    hiddenRegions: json.regions.hiddenRegions,
    averageOverlap: json.averageOverlap,
    growthMs: json.timings.growth,
    peakBytes: json.memory.peakBytes,
    nsPerVisit: (json.timings.growth * 1e6) / json.pixelsVisited,
  }),
  // Issue 16: the growth kernel's cost per visited pixel (growth wall time
  // over pixels visited, one thread), natively and in wasm, and the lower
  // bound of issue 6 (every hidden region grown past the largest owner).
  describe: (row, json) => {
    const ns = (j) => (j && j.pixelsVisited ? (j.timings.growth * 1e6) / j.pixelsVisited : NaN);
    const n = ns(json.native),
      w = ns(json.wasm);
    const bound = row.input.includes('1024') ? '1.40 G' : '122 M';
    return [
      `growth: ${n.toFixed(1)} ns/visit natively, ${w.toFixed(1)} in wasm (wasm/native ${(w / n).toFixed(2)}; ` +
        `goal <= 25 ns, <= 1.4); ${(json.native.pixelsVisited / 1e6).toFixed(1)} M visits (issue 6 lower bound ${bound})`,
    ];
  },
};
