#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) and runs each for $IHI_FUZZ_SECONDS
# (default 60) on a copy of the seed corpus in tests/fuzz/corpus. Exits non-zero on a finding
# (the crashing input is left in build-fuzz/findings/).
set -euo pipefail
cd "$(dirname "$0")/.."
# Deterministic: a fixed seed and a fixed number of runs per target (IHI_FUZZ_RUNS), capped in time.
SECONDS_EACH=${IHI_FUZZ_SECONDS:-60}
RUNS=${IHI_FUZZ_RUNS:-20000}
need=()
for p in clang-14 libclang-rt-14-dev; do dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p"); done
if [ ${#need[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi
FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1"
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DIHI_BUILD_TESTS=OFF -DIHI_BUILD_CLI=OFF -DIHI_BUILD_FUZZ=ON -DCMAKE_CXX_FLAGS="$FLAGS" >/dev/null
cmake --build build-fuzz -j "$(nproc)" --target fuzz_hull fuzz_scenario fuzz_table >/dev/null
mkdir -p build-fuzz/findings
status=0
for t in hull scenario table; do
  rm -rf "build-fuzz/corpus-$t" && cp -r "tests/fuzz/corpus/$t" "build-fuzz/corpus-$t"
  echo "fuzz_$t: $RUNS runs (at most ${SECONDS_EACH}s)"
  if ! UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ASAN_OPTIONS=detect_leaks=1 \
       "build-fuzz/tests/fuzz/fuzz_$t" -seed=1 -runs="$RUNS" -max_total_time="$SECONDS_EACH" -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
       -artifact_prefix="build-fuzz/findings/$t-" "build-fuzz/corpus-$t" > "build-fuzz/fuzz_$t.log" 2>&1; then
    echo "fuzz_$t: FINDING (see build-fuzz/fuzz_$t.log and build-fuzz/findings/)"; tail -30 "build-fuzz/fuzz_$t.log"; status=1
  else
    grep -E "^#[0-9]+ *DONE|Done [0-9]+ runs" "build-fuzz/fuzz_$t.log" | tail -1
  fi
done
exit $status
