#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz/ with clang-14 (ASan + UBSan, coverage;
# the OBJ and image parsers compiled in, instrumented) in their own build directory,
# then runs each for FUZZ_SECONDS (default 60) from its seed corpus in
# tests/fuzz/corpus/<name>/. New inputs go to a scratch corpus in the build directory,
# so the repository's seeds are only read. Prints the executions each target ran;
# exits non-zero if any target found a crash, a leak or a sanitizer report (the
# reproducer is kept under <build>/artifacts/).
#
# tests/fuzz/<name>.dict, when there is one, is passed as the target's dictionary
# (fuzz_lines takes raster.dict: both read raw floats).
#
# FUZZ_SEED (default 1) fixes libFuzzer's random seed, so a CI verdict belongs to the
# commit rather than to the draw: the same binary and seeds mutate the same way, and a
# run only differs in how far it gets in FUZZ_SECONDS. FUZZ_SEED=0 lets libFuzzer
# pick a new seed each run (its own default), for exploring beyond what CI covers.
#
# Environment: FUZZ_BUILD (default build/fuzz), FUZZ_SECONDS, FUZZ_SEED, FUZZ_TARGETS (default
# "obj image raster lines cli"), FUZZ_PARALLEL (targets run at once, default 2), JOBS (default
# 2), CXX_FUZZ (default clang++-14).
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
build=${FUZZ_BUILD:-$root/build/fuzz}
seconds=${FUZZ_SECONDS:-60}
seed=${FUZZ_SEED:-1}
targets=${FUZZ_TARGETS:-obj image raster lines cli}
jobs=${JOBS:-2}
parallel=${FUZZ_PARALLEL:-2}
cxx=${CXX_FUZZ:-clang++-14}

start=$(date +%s)
mkdir -p "$build"
CXX=$cxx cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DTILESHADE_FUZZ=ON -DTILESHADE_BUILD_BENCH=OFF \
    > "$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
build_targets=()
for t in $targets; do build_targets+=(--target "fuzz_$t"); done
cmake --build "$build" -j "$jobs" "${build_targets[@]}"
echo "fuzz: built in $(( $(date +%s) - start ))s"

# The harness checks its own invariants with abort(); sanitizers halt on the first report.
export ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1:allocator_may_return_null=0
export UBSAN_OPTIONS=halt_on_error=1:abort_on_error=1:print_stacktrace=1

declare -A max_len=([obj]=16384 [image]=16384 [raster]=8192 [lines]=8192 [cli]=1024)
# fuzz_one TARGET: one bounded run; its summary line goes to $build/result_TARGET, and
# the exit code says whether it found anything.
fuzz_one() {
    local t=$1 seeds=$root/tests/fuzz/corpus/$1 work=$build/corpus/$1 log=$build/fuzz_$1.log rc=0 runs
    mkdir -p "$work" "$build/artifacts"
    local dict=()
    local dict_name=$t
    [ "$t" = lines ] && dict_name=raster  # the same float edges
    [ -f "$root/tests/fuzz/$dict_name.dict" ] && dict=(-dict="$root/tests/fuzz/$dict_name.dict")
    "$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -seed="$seed" -timeout=20 -rss_limit_mb=4096 \
        -max_len="${max_len[$t]:-16384}" -print_final_stats=1 -artifact_prefix="$build/artifacts/fuzz_$t-" \
        "${dict[@]}" "$work" "$seeds" > "$log" 2>&1 || rc=$?
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
    if [ $rc -eq 0 ]; then
        echo "fuzz_$t: ${runs:-?} executions in ${seconds}s, no findings" > "$build/result_$t"
    else
        echo "fuzz_$t: FINDING after ${runs:-?} executions (exit $rc); log $log" > "$build/result_$t"
        grep -E 'ERROR|SUMMARY|runtime error|fuzz_[a-z]*:|Test unit written|deadly signal|timeout|out-of-memory' "$log" | head -n 20 || true
    fi
    return $rc
}

# FUZZ_PARALLEL targets at a time (default 2: one a core), each single-threaded.
status=0
running=0
for t in $targets; do
    echo "fuzz: fuzz_$t for ${seconds}s (seeds: $(ls "$root/tests/fuzz/corpus/$t" | wc -l))"
    rm -f "$build/result_$t"
    fuzz_one "$t" &
    running=$((running + 1))
    if [ $running -ge "$parallel" ]; then
        wait -n || status=1
        running=$((running - 1))
    fi
done
while [ $running -gt 0 ]; do
    wait -n || status=1
    running=$((running - 1))
done
summary=()
for t in $targets; do
    if [ -f "$build/result_$t" ]; then summary+=("$(cat "$build/result_$t")"); else summary+=("fuzz_$t: no result"); status=1; fi
done
echo "fuzz: summary ($(( $(date +%s) - start ))s in all)"
printf '  %s\n' "${summary[@]}"
exit $status
