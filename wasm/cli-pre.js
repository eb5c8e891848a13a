// Pre-js for the node build of the CLI.
// 1. Node 20's global fetch makes the runtime try to fetch the .wasm path
//    and fail (docs/toolchain.md), so hand it the bytes directly.
// 2. Wasm has no on-stack replacement: a stage that runs one long loop in
//    one call would stay in V8's baseline (Liftoff) code for the whole run.
//    A CLI process runs each stage once, so compile every function with the
//    optimising tier when it is first called (lazily, so a small command
//    compiles only what it uses; the page's worker calls its functions
//    repeatedly, so dynamic tier-up serves it there).
require('v8').setFlagsFromString('--no-liftoff');
// The benchmark (scripts/bench/run.mjs) sets WT_WASM_EAGER=1 so compilation
// happens before main() and stage timings measure the code, not the compiler.
if (process.env.WT_WASM_EAGER === '1') require('v8').setFlagsFromString('--no-wasm-lazy-compilation');
Module['wasmBinary'] = require('fs').readFileSync(require('path').join(__dirname, 'wholetone-cli.wasm'));
