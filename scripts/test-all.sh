#!/usr/bin/env bash
# test-all.sh - `npm test`: install what is missing, build, run every tier,
# and end with one line "N passed, N failed" (counts of individual tests).
#   1. native Catch2 tests (ctest)          2. the same under ASan + UBSan
#   3. node --test: wasm module, worker logic, native-vs-wasm CLI
#   4. Playwright + Debian Chromium against the served page
#   5. libFuzzer targets, each for a bounded time (WT_FUZZ_SECONDS, default 25),
#      plus every saved crasher under tests/fuzz/regressions/ (scripts/fuzz.sh)
#   6. lint: clang-format, prettier, eslint (scripts/lint.sh; one test per tool)
set -uo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash scripts/setup.sh test || { echo "setup failed"; echo "0 passed, 1 failed"; exit 1; }

passed=0; failed=0; broken=()
log=build/test-logs; mkdir -p "$log"

tier() { echo; echo "=== $1 ($(( $(date +%s) - start )) s)"; }

# The first lines of each failure's message in a node --test log (the
# message, the replay command, the last actions), so that the summary alone
# says what failed where the log files are not kept.
failures() {
  awk '/^not ok|^    not ok/ {n = 0; p = 1} p && /^ *error: / {e = 1} p && e {print; if (++n >= 45) {p = 0; e = 0}}
       p && /^ *(stack|location|code|failureType): / && n > 0 {p = 0; e = 0}' "$1" | cut -c1-240
}

count_ctest() {  # "100% tests passed, 0 tests failed out of 13"
  local line; line=$(grep -E 'tests passed, [0-9]+ tests? failed out of [0-9]+' "$1" | tail -1)
  if [ -z "$line" ]; then failed=$((failed + 1)); broken+=("$2"); return; fi
  local f t; f=$(echo "$line" | sed -E 's/.* ([0-9]+) tests? failed out of ([0-9]+).*/\1/')
  t=$(echo "$line" | sed -E 's/.* failed out of ([0-9]+).*/\1/')
  passed=$((passed + t - f)); failed=$((failed + f))
  [ "$f" = 0 ] || broken+=("$2")
}
count_node() {  # "# pass N" / "# fail N"
  local p f; p=$(grep -E '^# pass [0-9]+' "$1" | tail -1 | awk '{print $3}')
  f=$(grep -E '^# fail [0-9]+' "$1" | tail -1 | awk '{print $3}')
  if [ -z "$p" ]; then failed=$((failed + 1)); broken+=("$2"); return; fi
  passed=$((passed + p)); failed=$((failed + ${f:-0}))
  [ "${f:-0}" = 0 ] || broken+=("$2")
}

tier "build native + wasm"
if ! bash scripts/build.sh native wasm > "$log/build.log" 2>&1; then
  tail -30 "$log/build.log"; echo "build failed"; echo "$passed passed, $((failed + 1)) failed"; exit 1
fi

tier "1. native Catch2 (ctest)"
(cd build/native && ctest --output-on-failure -j2 --timeout 600) > "$log/ctest.log" 2>&1
tail -4 "$log/ctest.log"; count_ctest "$log/ctest.log" "native ctest"

tier "2. ASan + UBSan (ctest)"
if bash scripts/build.sh asan > "$log/build-asan.log" 2>&1; then
  (cd build/asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --output-on-failure -j2 --timeout 900) > "$log/ctest-asan.log" 2>&1
  tail -4 "$log/ctest-asan.log"; count_ctest "$log/ctest-asan.log" "asan ctest"
else
  tail -20 "$log/build-asan.log"; failed=$((failed + 1)); broken+=("asan build")
fi

tier "3. node: wasm module, worker logic, native vs wasm CLI"
node --test --test-concurrency=2 tests/node/ > "$log/node.log" 2>&1
grep -E '^not ok|^# (pass|fail)' "$log/node.log" | cut -c1-300; failures "$log/node.log"; count_node "$log/node.log" "node tests"

tier "4. browser (Playwright + /usr/bin/chromium)"
node --test --test-concurrency=1 tests/e2e/ > "$log/e2e.log" 2>&1
grep -E '^not ok|^# (pass|fail)' "$log/e2e.log" | cut -c1-300; failures "$log/e2e.log"; count_node "$log/e2e.log" "browser tests"

tier "4b. random interaction in the browser (seed ${WT_RANDOM_SEED:-20261223}, ${WT_RANDOM_ACTIONS:-120} actions)"
node --test tests/random/ > "$log/random.log" 2>&1
grep -E '^not ok|^# (pass|fail)' "$log/random.log" | cut -c1-300
failures "$log/random.log"
count_node "$log/random.log" "random interaction"

tier "5. fuzzing (libFuzzer + ASan + UBSan, ${WT_FUZZ_SECONDS:-25} s per target)"
bash scripts/fuzz.sh "${WT_FUZZ_SECONDS:-25}" > "$log/fuzz.log" 2>&1
grep -E '^fuzz ' "$log/fuzz.log" | cut -c1-300
count_fuzz() {  # "fuzz: N passed, N failed" (one test per target)
  local line; line=$(grep -E '^fuzz: [0-9]+ passed, [0-9]+ failed' "$1" | tail -1)
  if [ -z "$line" ]; then failed=$((failed + 1)); broken+=("$2"); return; fi
  local p f; p=$(echo "$line" | awk '{print $2}'); f=$(echo "$line" | awk '{print $4}')
  passed=$((passed + p)); failed=$((failed + f))
  [ "$f" = 0 ] || broken+=("$2")
}
count_fuzz "$log/fuzz.log" "fuzzing"

tier "6. lint (clang-format, prettier, eslint)"
bash scripts/lint.sh > "$log/lint.log" 2>&1
grep -E '^lint ' "$log/lint.log" | cut -c1-300
count_lint() {  # "lint: N passed, N failed" (one test per tool)
  local line; line=$(grep -E '^lint: [0-9]+ passed, [0-9]+ failed' "$1" | tail -1)
  if [ -z "$line" ]; then failed=$((failed + 1)); broken+=("$2"); return; fi
  local p f; p=$(echo "$line" | awk '{print $2}'); f=$(echo "$line" | awk '{print $4}')
  passed=$((passed + p)); failed=$((failed + f))
  [ "$f" = 0 ] || broken+=("$2")
}
count_lint "$log/lint.log" "lint"

echo
echo "npm test took $(( $(date +%s) - start )) s; logs in $log/"
[ ${#broken[@]} -eq 0 ] || { echo "failing tiers: ${broken[*]}"; for f in "$log"/*.log; do grep -lE '^not ok|FAILED|Failed' "$f" >/dev/null && echo "  see $f"; done; }
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
