// worker-harness.mjs - drives web/worker/worker-core.js with the real wasm
// module as the Web Worker does, but with a manual scheduler, so a test
// decides when optimiser slices run and can interleave requests mid-run.
import { createRequire } from 'node:module';
import path from 'node:path';
import { root } from './support.mjs';

const require = createRequire(import.meta.url);
export const Protocol = require(path.join(root, 'web/protocol.js'));
const { createWorkerCore } = require(path.join(root, 'web/worker/worker-core.js'));

// M: the loaded module. Returns {core, out (every message sent), req(type,
// fields), runSlices(n), last(type)}.
export function workerHarness(M) {
  const out = [];
  const tasks = [];
  const core = createWorkerCore(M, (msg) => out.push(msg), Protocol, {
    schedule: (fn) => tasks.push(fn),
    frameMs: 0,
  });
  let id = 1;
  const req = (type, fields) => core.handle(Protocol.request(type, id++, fields));
  const runSlices = (n = Infinity) => {
    for (let i = 0; i < n && tasks.length; ++i) tasks.shift()();
  };
  const last = (type) => out.filter((m) => m.type === type).at(-1);
  return { core, out, req, runSlices, last };
}
