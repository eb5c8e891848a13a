// Mean shift with EDISON's defaults (hs 7, hr 6.5, min-region 20; our
// default high speed-up): a 481x321 BSDS photo and a 1024x680 box-resized
// copy (goal: under 700 ms natively at 1024x680, wasm at most 1.6x native).
// The "peers" are our own exact (ms-speedup none) and medium runs, natively,
// so the table shows what the speed-ups buy; EDISON itself is not packaged
// for Debian (REFERENCE.md: its medium speed-up takes ~0.7-0.9 s at 481x321
// and ~3.6 s at 1024x680 on this machine).
const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};

const args = (photo, out, extra = []) => [
  'segment',
  photo,
  '--method',
  'meanshift',
  ...extra,
  '--json',
  '-o',
  `${out}.png`,
];

export default {
  name: 'segment-meanshift',
  inputs: ({ resized1024, dataDir }) => [
    { label: 'bsds_108005 481x321', path: `${dataDir}/bsds_108005.jpg` },
    { label: 'bsds_108005 1024x680', path: resized1024('bsds_108005.jpg') },
  ],
  args: (photo, out) => args(photo, out),
  timeMs: (json) => json.timings.segment,
  extra: (json) => ({ regions: json.regions, peakRssKb: json.peakRssKb }),
  peers: async ({ photo, tmpDir, reps, runCli }) => {
    const out = [];
    for (const speed of ['medium', 'none']) {
      const n = speed === 'none' ? Math.min(reps, 3) : reps; // the exact run is slow
      const times = [];
      let regions;
      for (let i = 0; i < n; ++i) {
        const r = runCli('native', args(photo, `${tmpDir}/ms-${speed}`, ['--ms-speedup', speed]));
        times.push(r.json.timings.segment);
        regions = r.json.regions;
      }
      out.push({ name: `ours-${speed === 'none' ? 'exact' : speed}`, ms: median(times), extra: { regions } });
    }
    return out;
  },
};
