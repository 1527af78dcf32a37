#!/usr/bin/env bash
# The sanitizer stage (issue 9): a separate clang build with AddressSanitizer and
# UndefinedBehaviorSanitizer in build-asan/ (-O1, frame pointers, the first finding
# aborts), then the GoogleTest suite, the CLI test and the pytest suite under it
# (the module through the preloaded ASan runtime), then each libFuzzer target in
# fuzz/ for FUZZ_SECONDS (60) from its seed corpus. Not under the sanitizers: the
# Blender tests and the CGAL reference (bench/). Run by scripts/test.sh.
#   FUZZ_SECONDS=0 bash scripts/sanitize.sh   # the suites only
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build-asan"
fuzz_seconds=${FUZZ_SECONDS:-60}
cmake_bin=$(command -v /usr/bin/cmake || command -v cmake)
ctest_bin=$(command -v /usr/bin/ctest || command -v ctest)
bash "$root/scripts/setup.sh"  # clang-14, its runtimes, llvm-symbolizer
start=$(date +%s)
stage() { echo "sanitize: $1 ($(( $(date +%s) - start )) s)"; }

# Debian 12's clang 14 with its runtimes (scripts/setup.sh installs them).
export CC=clang-14 CXX=clang++-14
mkdir -p "$build"
"$cmake_bin" -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DDGPC_SANITIZE=ON -DDGPC_BUILD_FUZZ=ON -DDGPC_BUILD_BENCH=OFF > "$build/build.log" 2>&1 \
  || { cat "$build/build.log"; exit 1; }
"$cmake_bin" --build "$build" -j2 >> "$build/build.log" 2>&1 || { tail -n 60 "$build/build.log"; exit 1; }
stage "build ok (log in build-asan/build.log)"

asan_runtime=$(clang++-14 -print-file-name=libclang_rt.asan-x86_64.so)
symbolizer=$(command -v llvm-symbolizer-14 || true)
[ -z "$symbolizer" ] || export ASAN_SYMBOLIZER_PATH="$symbolizer"
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1

# GoogleTest and the CLI test (ctest). Left out by name: tests run by a Python or
# Blender (lower-case names starting py, blender, bpy, extension; pytest follows
# below, with the runtime preloaded). GoogleTest names start with a capital letter.
# A test too slow for this build is not added when DGPC_SANITIZE is ON (CMake).
cd "$build"
"$ctest_bin" --output-on-failure -j2 -E '^(py|blender|bpy|extension)'
stage "GoogleTest and CLI ok"

# pytest with the module under ASan: CPython itself is not instrumented, so the
# runtime is preloaded, and its leaks (interned objects at exit) are not ours.
PYTHONPATH="$build/python:$build/addon" DGPC_CLI="$build/bin/dgpc" LD_PRELOAD="$asan_runtime" \
  ASAN_OPTIONS=detect_leaks=0 PYTHONMALLOC=malloc \
  /usr/bin/python3.11 -m pytest -q -p no:cacheprovider "$root/tests/python"
stage "pytest ok"

# Fuzzing, the three targets at once for FUZZ_SECONDS each: new inputs go to
# build-asan/corpus, findings to build-asan/fuzz-findings. First each target runs
# once over the reproducers of fixed findings in fuzz/findings/TARGET (so they stay
# fixed; open ones wait in fuzz/findings/open/TARGET, moved up when fixed).
# Targets named in KNOWN_FINDINGS (empty: none is open now) print their findings
# without failing the stage, for a target with an open finding that fuzzing finds
# every time.
known_findings=${KNOWN_FINDINGS-}
fuzz_failed=0
fuzz_target() {  # fuzz_target NAME: regression run, then fuzzing; returns libFuzzer's status
  local target=$1 binary="$build/fuzz/fuzz_$1" status=0
  local saved=("$root"/fuzz/findings/"$target"/*)
  if [ -e "${saved[0]}" ]; then
    "$binary" -timeout=10 -rss_limit_mb=2048 "${saved[@]}" > "$build/fuzz-$target-findings.log" 2>&1 \
      || { echo "regression: a saved finding in fuzz/findings/$target fails"; \
           tail -n 20 "$build/fuzz-$target-findings.log"; status=1; }
  fi
  mkdir -p "$build/corpus/$target"
  "$binary" -max_total_time="$fuzz_seconds" -timeout=10 -rss_limit_mb=2048 -seed=1 \
    -artifact_prefix="$build/fuzz-findings/$target-" -print_final_stats=1 \
    "$build/corpus/$target" "$root/fuzz/corpus/$target" > "$build/fuzz-$target.log" 2>&1 || status=1
  return $status
}
if [ "$fuzz_seconds" -gt 0 ]; then
  rm -rf "$build/fuzz-findings"
  mkdir -p "$build/fuzz-findings"
  targets=(read_obj read_off mesh_query)
  pids=()
  for target in "${targets[@]}"; do
    LD_PRELOAD="$asan_runtime" fuzz_target "$target" > "$build/fuzz-$target-stage.log" 2>&1 &
    pids+=($!)
  done
  for i in "${!targets[@]}"; do
    target=${targets[$i]}
    status=0
    wait "${pids[$i]}" || status=$?
    runs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$build/fuzz-$target.log" 2>/dev/null | grep -o '[0-9]*$' || true)
    rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$build/fuzz-$target.log" 2>/dev/null | grep -o '[0-9]*$' || true)
    if [ "$status" -eq 0 ]; then
      stage "fuzz_$target ok: ${runs:-?} runs in ${fuzz_seconds} s (${rate:-?}/s)"
      continue
    fi
    cat "$build/fuzz-$target-stage.log"
    tail -n 40 "$build/fuzz-$target.log" 2>/dev/null || true
    if [[ " $known_findings " == *" $target "* ]]; then
      stage "fuzz_$target: a finding (above, in build-asan/fuzz-findings) in a target with a known open one; not failing"
    else
      stage "fuzz_$target FAILED: a finding (above; the input is in build-asan/fuzz-findings)"
      fuzz_failed=1
    fi
  done
fi
[ "$fuzz_failed" -eq 0 ] || exit 1
stage "done"
