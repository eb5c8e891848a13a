// Progressive region abstraction (issue 16; abstract/abstraction.h): the
// page's 3 preview stages (growth budgets) before the exact run, on the
// development photos. Per stage: its own time (wall and CPU ms natively),
// and its closeness to the exact picture (share of pixels of equal colour,
// PSNR), from the report's "stages" (computed by the engine against the
// exact picture of the same run). The time column is the whole run.
export default {
  name: 'abstract-progressive',
  inputs: ({ dataDir }) =>
    ['bsds_108005.jpg', 'bsds_3096.jpg', 'bsds_42049.jpg', 'bsds_189080.jpg', 'skimage_chelsea.png'].map(
      (p) => ({ label: p.replace(/\.\w+$/, ''), path: `${dataDir}/${p}` }),
    ),
  args: (photo, out) => ['abstract', photo, '-o', `${out}.png`, '--preview-stages', '3', '--json'],
  timeMs: (json) => json.timings.abstract,
  extra: (json) => ({
    stages: json.stages,
    stageMs: json.timings.stages,
    stageCpuMs: json.timings.stagesCpu,
  }),
  describe: (row, json) =>
    json.native.stages.map((s, i) => {
      const w = json.wasm ? json.wasm.timings.stages[i] : NaN;
      const close = s.exact
        ? 'exact'
        : `${(100 * s.equalPixels).toFixed(1)} % equal, ${s.psnr.toFixed(1)} dB`;
      return (
        `stage ${s.stage}/${s.of} budget ${s.budget || 'none'}: ${json.native.timings.stages[i].toFixed(0)} ms ` +
        `(${json.native.timings.stagesCpu[i].toFixed(0)} CPU) natively, ${w.toFixed(0)} ms wasm; ${close}`
      );
    }),
};
