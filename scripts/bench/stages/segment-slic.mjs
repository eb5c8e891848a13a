// segment-slic: our SLIC (region 10, compactness 10, 10 iterations; issue 3)
// against OpenCV 4.6 ximgproc SLIC (region 10, ruler 10, 10 iterations,
// connectivity 25 %, single thread, CIELAB float input; conversion included
// in its time) on the same photos: a BSDS photo with ground truth (boundary
// recall of both), a 1024x680 copy, a full-size 1920x1200 photo and a 12 MP (4000x3000)
// copy of web/samples/coffee.png (issue 15; native only, no wasm run).
// Peer rows: ms and ours/peer use process CPU time (both sides measured the
// same way, alternately), which stays meaningful when other jobs load the
// machine; wall medians, region counts, BR and peak memory are in `extra`.
import { alternate, groundTruths, peerRow } from '../peers/opencv.mjs';

const slicArgs = [
  '--method',
  'slic',
  '--slic-region-size',
  '10',
  '--slic-compactness',
  '10',
  '--slic-iterations',
  '10',
];

export default {
  name: 'segment-slic',
  inputs: ({ resized1024, photo12mp, dataDir }) => [
    { label: 'bsds_108005 481x321', path: `${dataDir}/bsds_108005.jpg` },
    { label: 'coffee 1024x680', path: resized1024('skimage_coffee.png') },
    { label: 'RainDrops 1920x1200', path: `${dataDir}/mate_RainDrops.jpg` },
    { label: 'coffee 12MP 4000x3000', path: photo12mp(), nativeOnly: true },
  ],
  args: (photo) => ['segment', photo, ...slicArgs, '--json'],
  timeMs: (json) => json.timings.segment,
  extra: (json) => ({ regions: json.regions, peakRssKb: json.peakRssKb }),
  peers: async (ctx) => {
    const gts = groundTruths(ctx.dataDir, ctx.photo);
    const evalArgs = gts.length ? ['--eval', gts.join(',')] : [];
    const r = alternate(
      ctx,
      [
        '--method',
        'slic',
        '--region',
        '10',
        '--ruler',
        '10',
        '--iters',
        '10',
        ...(gts.length ? ['--gt', gts.join(',')] : []),
      ],
      [['segment', ctx.photo, ...slicArgs, '--json', ...evalArgs]],
    );
    return [peerRow('opencv-slic (cpu)', r, 0)];
  },
};
