// segment-fh: our Felzenszwalb-Huttenlocher (sigma 0.5, k 300, min 20;
// issue 3) against OpenCV 4.6 ximgproc graph segmentation with the same
// parameters, single thread, on the same photos (the slic stage's four, the
// 12 MP copy natively only). Ours runs twice per
// repetition: the paper's 8-connected graph (fewer regions for the same k)
// and the 4-connected graph OpenCV uses (the default; similar region count).
// Peer rows: ms and ours/peer use process CPU time (both sides measured the
// same way, alternately), which stays meaningful when other jobs load the
// machine; wall medians, region counts, BR and peak memory are in `extra`.
import { alternate, groundTruths, peerRow } from '../peers/opencv.mjs';

const fhArgs = ['--method', 'fh', '--fh-sigma', '0.5', '--fh-k', '300', '--fh-min-size', '20'];

export default {
  name: 'segment-fh',
  inputs: ({ resized1024, photo12mp, dataDir }) => [
    { label: 'bsds_108005 481x321', path: `${dataDir}/bsds_108005.jpg` },
    { label: 'coffee 1024x680', path: resized1024('skimage_coffee.png') },
    { label: 'RainDrops 1920x1200', path: `${dataDir}/mate_RainDrops.jpg` },
    { label: 'coffee 12MP 4000x3000', path: photo12mp(), nativeOnly: true },
  ],
  args: (photo) => ['segment', photo, ...fhArgs, '--json'],
  timeMs: (json) => json.timings.segment,
  extra: (json) => ({ regions: json.regions, peakRssKb: json.peakRssKb }),
  peers: async (ctx) => {
    const gts = groundTruths(ctx.dataDir, ctx.photo);
    const evalArgs = gts.length ? ['--eval', gts.join(',')] : [];
    const r = alternate(
      ctx,
      [
        '--method',
        'fh',
        '--sigma',
        '0.5',
        '--k',
        '300',
        '--min',
        '20',
        ...(gts.length ? ['--gt', gts.join(',')] : []),
      ],
      [
        ['segment', ctx.photo, ...fhArgs, '--fh-graph', '8-connected', '--json', ...evalArgs],
        ['segment', ctx.photo, ...fhArgs, '--fh-graph', '4-connected', '--json', ...evalArgs],
      ],
    );
    return [peerRow('opencv-fh/8conn cpu', r, 0), peerRow('opencv-fh/4conn cpu', r, 1)];
  },
};
