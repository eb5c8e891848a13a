#!/usr/bin/env bash
# fuzz.sh - builds the libFuzzer targets (tests/fuzz/*.cpp) with clang into
# build/fuzz/, makes seed corpora in build/fuzz/corpus/<target>/ (never
# committed: some seeds come from ../shared/data), runs each target for a
# bounded time, then replays tests/fuzz/regressions/<target>/* through it.
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]    default 25 s, all targets
# Prints one line per target "fuzz TARGET: ok|FAIL (N execs ...)" and a final
# "fuzz: N passed, N failed"; exit 1 on any finding (crash, leak, timeout,
# sanitizer report). Crashers land in build/fuzz/artifacts/<target>/: copy one
# into tests/fuzz/regressions/<target>/ when you fix it.
set -uo pipefail
cd "$(dirname "$0")/.."
secs="${1:-25}"; shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_decode fuzz_threshold fuzz_features fuzz_json)
jobs="${WT_JOBS:-2}"
out=build/fuzz

if [ ! -f $out/CMakeCache.txt ]; then
  cmake -S . -B $out -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DWT_FUZZ=ON >/dev/null || exit 1
fi
cmake --build $out -j"$jobs" --target "${targets[@]}" > $out/build.log 2>&1 || { tail -30 $out/build.log; echo "fuzz: 0 passed, ${#targets[@]} failed"; exit 1; }

# Seed corpora (once).
corpus=$out/corpus
if [ ! -f $corpus/.done ]; then
  mkdir -p $corpus/images $corpus/fuzz_json
  cp tests/data/small.png tests/data/small.jpg $corpus/images/
  cp tests/data/exif/* $corpus/images/  # every orientation, PNG eXIf, malformed EXIF
  for f in tests/data/bad/*; do
    case "$f" in *.sh) continue ;; esac
    [ -f "$f" ] && [ -s "$f" ] && [ "$(stat -c%s "$f")" -lt 65536 ] && cp "$f" $corpus/images/
  done
  cli=build/native/wholetone
  shared=../shared/data
  if [ -x $cli ] && [ -d $shared ]; then
    n=0
    for p in "$shared"/*.jpg "$shared"/*.png; do
      [ -f "$p" ] || continue; n=$((n + 1)); [ $n -le 6 ] || break
      b=$(basename "${p%.*}")
      $cli resize "$p" 24x16 -o $corpus/images/$b.png >/dev/null 2>&1
    done
  fi
  printf '[{"region":0,"value":"black"},{"x":3,"y":4,"value":0}]' > $corpus/fuzz_json/fixes.json
  printf '{"fixes":[{"region":1,"value":null}],"a":[1.5e300,-0,"\\u00e9\\ud83d\\ude00",true,false]}' > $corpus/fuzz_json/obj.json
  printf '{"w-col":1,"method":"slic","nested":[[[[{}]]]]}' > $corpus/fuzz_json/settings.json
  # Structured targets: any bytes are a valid input; seed with a few fixed ones.
  for t in fuzz_threshold fuzz_features; do
    mkdir -p $corpus/$t
    head -c 300 tests/data/small.jpg > $corpus/$t/jpeg-bytes
    tail -c 300 tests/data/small.png > $corpus/$t/png-bytes
    printf '\x10\x10%0200d' 0 > $corpus/$t/flat
  done
  touch $corpus/.done
fi
corpusFor() { case "$1" in fuzz_decode) echo $corpus/images ;; *) echo $corpus/$1 ;; esac; }

passed=0; failed=0
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for t in "${targets[@]}"; do
  log=$out/$t.log; art=$out/artifacts/$t/; mkdir -p "$art"
  work=$out/work/$t; mkdir -p "$work"
  ok=1
  # Regressions first: every file ever found must now run clean.
  regs=(tests/fuzz/regressions/$t/*)
  if [ -e "${regs[0]}" ]; then
    $out/$t -rss_limit_mb=2048 -timeout=10 "${regs[@]}" > $out/$t.regressions.log 2>&1 || ok=0
  fi
  # Then a bounded fuzzing run from the seeds (+ what earlier runs found).
  $out/$t -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=4096 -print_final_stats=1 \
    -artifact_prefix="$art" "$work" "$(corpusFor "$t")" > "$log" 2>&1 || ok=0
  execs=$(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}')
  if [ $ok = 1 ]; then
    passed=$((passed + 1)); echo "fuzz $t: ok (${execs:-?} execs in ${secs} s, $(ls "$work" | wc -l) corpus files)"
  else
    failed=$((failed + 1)); echo "fuzz $t: FAIL (${execs:-?} execs; see $log and $out/$t.regressions.log, artifacts in $art)"
    grep -m3 -E 'ERROR: |runtime error|SUMMARY' "$log" $out/$t.regressions.log 2>/dev/null | cut -c1-300
  fi
done
echo "fuzz: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
