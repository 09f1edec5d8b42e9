#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The whole test suite built with AddressSanitizer and UndefinedBehaviorSanitizer (GCC, into
# build-asan), then a short run of every fuzz target (clang, libFuzzer; scripts/fuzz.sh).
# Usage: scripts/sanitize.sh [FUZZ_SECONDS_PER_TARGET]   (default 15; 0 skips fuzzing)
set -euo pipefail
cd "$(dirname "$0")/.."
fuzz_seconds=${1:-15}
bash scripts/deps.sh
# Eigen turns its own aligned allocator on under ASan; PCL (built without) allocates with
# malloc, so both sides must agree that malloc is aligned, or freeing each other's clouds breaks.
flags="-O1 -g1 -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -DEIGEN_MALLOC_ALREADY_ALIGNED=1"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=None -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DSCANFEAT_BUILD_TESTS=ON -DSCANFEAT_BUILD_BENCH=OFF -DSCANFEAT_BUILD_EXAMPLES=ON > /dev/null
cmake --build build-asan -j"$(nproc)"
# Leaks inside the system's OpenGL, X and fontconfig libraries (used by VTK) are theirs.
export LSAN_OPTIONS="suppressions=$PWD/test/lsan.supp:print_suppressions=0"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
(cd build-asan && ctest --output-on-failure -j"$(nproc)")
if [ "$fuzz_seconds" -gt 0 ]; then
  bash scripts/fuzz.sh "$fuzz_seconds"
fi
