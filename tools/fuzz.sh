#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/: clang, ASan + UBSan, the whole
# tree instrumented for coverage) and runs each for SECONDS over its seed
# corpus: the committed seeds and regression inputs (tests/fuzz/corpus/T/)
# and seeds made from the bundled scenes (tools/fuzz_seeds.py). Prints each
# target's executions and coverage; exits 1 on a finding, whose input is
# left under $build/findings/T/ (once fixed, copy it into
# tests/fuzz/corpus/T/ so every later run replays it).
#   tools/fuzz.sh SECONDS [gltf|request|http ...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:?usage: tools/fuzz.sh SECONDS [gltf|request|http ...]}"
shift
targets=("$@")
((${#targets[@]})) || targets=(gltf request http)
build="${TESSERA_FUZZ_BUILD:-build-fuzz}"

CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTESSERA_FUZZ=ON >/dev/null
cmake --build "$build" --parallel "$(nproc)" --target "${targets[@]/%/_fuzz}"
python3 tools/fuzz_seeds.py "$build/fuzz-seeds"

status=0
for t in "${targets[@]}"; do
  work="$build/fuzz-corpus/$t"   # what the fuzzer finds, kept between runs
  mkdir -p "$work" "$build/findings/$t"
  log="$build/findings/$t.log"
  # Leaks are checked by the test suite's ASan build; here a leak report at
  # exit would hide the statistics.
  if ! ASAN_OPTIONS=detect_leaks=0 "$build/tests/fuzz/${t}_fuzz" -max_total_time="$seconds" -timeout=30 \
      -rss_limit_mb=3072 -max_len=1048576 -print_final_stats=1 -artifact_prefix="$build/findings/$t/" \
      "$work" "tests/fuzz/corpus/$t" "$build/fuzz-seeds/$t" >"$log" 2>&1; then
    echo "fuzz $t: FINDING (log $log, input in $build/findings/$t/)"
    tail -n 40 "$log"
    status=1
    continue
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  cov=$(grep -o 'cov: [0-9]* ft: [0-9]*' "$log" | tail -n 1)
  units=$(find "$work" -type f | wc -l)
  echo "fuzz $t: ${execs:-0} executions in ${seconds} s, ${cov:-cov: ?}, corpus ${units} inputs"
done
exit "$status"
