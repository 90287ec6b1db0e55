#!/usr/bin/env bash
# Sanitizer builds, each in its own directory, halting on the first report:
#   1. ASan + UBSan (-DTILESHADE_SANITIZE=ON): the whole test suite through ctest,
#      then the soak (tests/soak.cpp) under LeakSanitizer with SOAK_FRAMES frames;
#   2. TSan (-DTILESHADE_TSAN=ON): the parallel tests (tileshade_thread_tests, built
#      from test_threads, test_tess_pipeline, test_postprocess and test_frame) with the
#      Catch2 tags in TSAN_TESTS. Debian's libtbb is not instrumented; raster/parallel.hpp
#      states the fork and join edges of every parallel loop to TSan, and
#      tests/sanitize/tsan.supp names the TBB-internal reports that remain (see there).
# Each build first runs tileshade_sanitizer_canary (tests/sanitize/canary.cpp): a heap
# overflow, a signed overflow and a leak must be caught by the first, a race between
# two tasks of one parallelFor by the second, with the options and suppressions below;
# otherwise a clean run would prove nothing.
# Exits non-zero on any failed test, sanitizer report or uncaught canary. Prints how
# long each part took.
#
# Environment: SANITIZE_BUILD_ROOT (default build/, giving build/asan and build/tsan),
#   JOBS (default 2), SOAK_FRAMES (default 100), TSAN_TESTS, SANITIZE_PARTS (default
#   "asan tsan").
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
build_root=${SANITIZE_BUILD_ROOT:-$root/build}
jobs=${JOBS:-2}
soak_frames=${SOAK_FRAMES:-100}
tsan_tests=${TSAN_TESTS:-[threads],[postprocess],[frame]}
parts=${SANITIZE_PARTS:-asan tsan}

# Halt at the first report with a non-zero exit (not abort(): Catch2's SIGABRT handler
# can deadlock inside the sanitizer runtimes). Leaks are reported at exit.
# No detect_stack_use_after_return: with GCC 12 its fake stack frames crash (SEGV at
# a small address, no report) in test_lines.cpp's litBoth, whose locals hold 64-byte
# aligned AVX-512 lanes; the same binary passes every test without it.
export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:check_initialization_order=1:strict_init_order=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export LSAN_OPTIONS=report_objects=0
# history_size=7 (the most: 4M accesses a thread, against 128K by default): a
# suppression matches a report by the stacks of its two accesses, and the older one is
# restored only while it is in that history ("failed to restore the stack" otherwise).
# Costs about 20 s here. It did not cover tbb::parallel_for's wait node on the
# caller's stack, which is why a TSan build forks through a task_group instead
# (raster/parallel.hpp).
tsan_options="halt_on_error=1:second_deadlock_stack=1:history_size=7:suppressions=$root/tests/sanitize/tsan.supp"

stamp() { date +%s; }

configure_and_build() {  # DIR CMAKE_ARGS... -- TARGETS...
    local dir=$1
    shift
    local args=() targets=()
    while [ $# -gt 0 ] && [ "$1" != "--" ]; do args+=("$1"); shift; done
    [ $# -gt 0 ] && shift
    for t in "$@"; do targets+=(--target "$t"); done
    mkdir -p "$dir"
    cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE=Release -DTILESHADE_BUILD_BENCH=OFF "${args[@]}" > "$dir/configure.log" 2>&1 ||
        { cat "$dir/configure.log"; return 1; }
    cmake --build "$dir" -j "$jobs" "${targets[@]}"
}

status=0
summary=()

# canary DIR MODE PATTERN: the canary's fault must end the run with PATTERN in its output.
canary() {
    local dir=$1 mode=$2 pattern=$3 out rc attempt
    for attempt in 1 2 3; do
        rc=0
        out=$("$dir/tests/tileshade_sanitizer_canary" "$mode" 2>&1) || rc=$?
        [ $rc -ne 77 ] && break  # 77: the race's tasks all ran on one thread; try again
    done
    if [ $rc -ne 0 ] && [ $rc -ne 77 ] && grep -q -- "$pattern" <<< "$out"; then
        summary+=("canary $mode: caught ($pattern)")
    else
        summary+=("canary $mode: NOT CAUGHT (exit $rc)")
        printf '%s\n' "$out" | tail -n 20
        status=1
    fi
}

if [[ " $parts " == *" asan "* ]]; then
    start=$(stamp)
    dir=$build_root/asan
    echo "== sanitize: ASan + UBSan build in $dir"
    # GCC 12 with -fsanitize=address warns inside <regex> (Catch2 uses it): a false
    # positive, https://gcc.gnu.org/bugzilla/show_bug.cgi?id=105616.
    configure_and_build "$dir" -DTILESHADE_SANITIZE=ON -DCMAKE_CXX_FLAGS=-Wno-maybe-uninitialized -- all tileshade_sanitizer_canary
    built=$(stamp)
    canary "$dir" heap-overflow "AddressSanitizer: heap-buffer-overflow"
    canary "$dir" signed-overflow "runtime error: signed integer overflow"
    canary "$dir" leak "LeakSanitizer: detected memory leaks"
    echo "== sanitize: ASan + UBSan: the whole test suite"
    if ctest --test-dir "$dir" --output-on-failure -j "$jobs" --timeout 1500; then
        summary+=("asan+ubsan ctest: passed")
    else
        summary+=("asan+ubsan ctest: FAILED")
        status=1
    fi
    tested=$(stamp)
    echo "== sanitize: soak under LeakSanitizer, $soak_frames frames"
    # Leaks and determinism only: ASan's quarantine holds freed memory, so RSS says
    # nothing here (the steady-memory check is the release soak's).
    if "$dir/tests/tileshade_soak" --frames "$soak_frames" --replay 10 --growth-mb 1000000; then
        summary+=("asan soak ($soak_frames frames, LSan): passed")
    else
        summary+=("asan soak ($soak_frames frames, LSan): FAILED")
        status=1
    fi
    summary+=("asan: build $((built - start))s, ctest $((tested - built))s, soak $(( $(stamp) - tested ))s")
fi

if [[ " $parts " == *" tsan "* ]]; then
    start=$(stamp)
    dir=$build_root/tsan
    echo "== sanitize: TSan build in $dir"
    configure_and_build "$dir" -DTILESHADE_TSAN=ON -- tileshade_thread_tests tileshade_sanitizer_canary
    built=$(stamp)
    export TSAN_OPTIONS=$tsan_options
    canary "$dir" race "ThreadSanitizer: data race"
    echo "== sanitize: TSan: tileshade_thread_tests \"$tsan_tests\""
    if "$dir/tests/tileshade_thread_tests" "$tsan_tests"; then
        summary+=("tsan $tsan_tests: passed")
    else
        summary+=("tsan $tsan_tests: FAILED")
        status=1
    fi
    unset TSAN_OPTIONS
    summary+=("tsan: build $((built - start))s, tests $(( $(stamp) - built ))s")
fi

echo "== sanitize: summary"
printf '  %s\n' "${summary[@]}"
exit $status
