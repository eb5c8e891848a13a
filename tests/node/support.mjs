// support.mjs - shared helpers for the node test tier: load the real wasm
// module, run the native and the wasm CLI, find ../shared/data.
import { createRequire } from 'node:module';
import { readFileSync, existsSync, statSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

export const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
export const nativeCli = path.join(root, 'build/native/wholetone');
export const wasmCli = path.join(root, 'build/wasm/wholetone-cli.js');
export const fixtures = path.join(root, 'tests/data');

const shared = path.resolve(root, '../shared/data');
export const dataDir = existsSync(shared) && statSync(shared).isDirectory() ? shared : null;

// Call at the top of a test that needs ../shared/data: returns false and
// marks the test skipped, loudly, when the folder is absent.
export function needData(t) {
  if (dataDir) return true;
  t.skip('SKIPPED: ../shared/data not found next to the project; this test needs it');
  return false;
}

export async function loadModule() {
  const dir = path.join(root, 'web/engine');
  const create = createRequire(import.meta.url)(path.join(dir, 'wholetone.js'));
  return create({ wasmBinary: readFileSync(path.join(dir, 'wholetone.wasm')) });
}

// Runs the CLI ('native' or 'wasm') and returns { status, stdout, stderr } (Buffers).
export function runCli(kind, args, opts = {}) {
  const cmd = kind === 'native' ? nativeCli : process.execPath;
  const argv = kind === 'native' ? args : [wasmCli, ...args];
  const r = spawnSync(cmd, argv, {
    cwd: opts.cwd ?? root,
    timeout: opts.timeout ?? 120000,
    maxBuffer: 256 << 20,
  });
  return { status: r.status, signal: r.signal, stdout: r.stdout, stderr: r.stderr, error: r.error };
}
