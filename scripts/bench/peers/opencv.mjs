// opencv.mjs - shared by the segment-* benchmark stages: installs Debian's
// OpenCV contrib (idempotently), builds scripts/bench/peers/opencv_seg.cpp
// into build/bench/opencv_seg, and runs it alternately with our native CLI
// on the same input so both sides see the same machine load.
import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, statSync, readdirSync } from 'node:fs';
import path from 'node:path';

function sh(cmd, opts = {}) {
  const r = spawnSync('bash', ['-c', cmd], { encoding: 'utf8', maxBuffer: 64 << 20, ...opts });
  if (r.status !== 0) throw new Error(`${cmd}: ${(r.stderr || r.stdout || '').slice(-2000)}`);
  return r.stdout;
}

let built = null;
export function ensureOpenCvPeer(root) {
  if (built) return built;
  sh(
    'dpkg -s libopencv-contrib-dev >/dev/null 2>&1 || ' +
      '(export DEBIAN_FRONTEND=noninteractive; apt-get install -y -qq libopencv-contrib-dev >/dev/null 2>&1 || ' +
      '(apt-get update -qq && apt-get install -y -qq libopencv-contrib-dev >/dev/null))',
  );
  const src = path.join(root, 'scripts/bench/peers/opencv_seg.cpp');
  const lib = path.join(root, 'build/native/libwt_engine.a');
  const out = path.join(root, 'build/bench/opencv_seg');
  mkdirSync(path.dirname(out), { recursive: true });
  const stale =
    !existsSync(out) || statSync(out).mtimeMs < Math.max(statSync(src).mtimeMs, statSync(lib).mtimeMs);
  if (stale) {
    sh(
      `g++ -O2 -std=c++17 -I${root}/engine/include -I/usr/include/opencv4 ${src} ${lib} ` +
        `-lopencv_ximgproc -lopencv_imgcodecs -lopencv_imgproc -lopencv_core -o ${out}`,
    );
  }
  built = out;
  return out;
}

// Ground-truth PNGs of a BSDS photo at its original size (none otherwise).
export function groundTruths(dataDir, photoPath) {
  const m = path.basename(photoPath).match(/^(bsds_\d+)\.jpg$/);
  if (!m) return [];
  return readdirSync(dataDir)
    .filter((f) => f.startsWith(`${m[1]}_gt`) && f.endsWith('.png'))
    .sort()
    .map((f) => path.join(dataDir, f));
}

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};

// Runs the peer (one timed repetition per call) and each of `ours` (native
// CLI argument lists) alternately ctx.reps times. Returns, for the peer and
// each of ours, the median wall ms, the median process CPU ms (robust when
// other jobs share the machine) and the last JSON.
export function alternate(ctx, peerArgs, ours) {
  const exe = ensureOpenCvPeer(ctx.root);
  const peer = { wall: [], cpu: [], json: null };
  const us = ours.map(() => ({ wall: [], cpu: [], json: null }));
  for (let i = 0; i < ctx.reps; ++i) {
    const runPeer = () => {
      peer.json = JSON.parse(
        sh(`${exe} ${[ctx.photo, ...peerArgs, '--reps', '1'].map((a) => `'${a}'`).join(' ')}`),
      );
      peer.wall.push(peer.json.ms);
      peer.cpu.push(peer.json.cpuMs);
    };
    const runOurs = () =>
      ours.forEach((args, k) => {
        const r = ctx.runCli('native', args);
        us[k].json = r.json;
        us[k].wall.push(r.json.timings.segment);
        us[k].cpu.push(r.json.cpuTimings.segment);
      });
    if (i % 2) {
      runOurs();
      runPeer();
    } else {
      runPeer();
      runOurs();
    }
  }
  const fold = (x) => ({ wallMs: median(x.wall), cpuMs: median(x.cpu), json: x.json });
  return { peer: fold(peer), ours: us.map(fold) };
}

// One harness peer row: ms and compare are CPU medians (ratio ours/peer);
// extra holds wall medians, region counts, boundary recall and memory.
export function peerRow(name, r, k) {
  const p = r.peer,
    o = r.ours[k];
  return {
    name,
    ms: p.cpuMs,
    compare: o.cpuMs,
    extra: {
      peerWallMs: p.wallMs,
      ourWallMs: o.wallMs,
      peerCpuMs: p.cpuMs,
      ourCpuMs: o.cpuMs,
      peerRegions: p.json.regions,
      ourRegions: o.json.regions,
      peerBR: p.json.boundaryRecall,
      ourBR: o.json.eval?.boundaryRecall,
      ourPeakRssKb: o.json.peakRssKb,
      peerPeakRssKb: p.json.peakRssKb,
    },
  };
}
