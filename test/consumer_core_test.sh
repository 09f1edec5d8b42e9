#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Configure scanfeat as on a machine without VTK and X11 (their lookups disabled) with shared
# libraries (BUILD_SHARED_LIBS=ON), install it,
# and build and run a project that asks for COMPONENTS core only.
set -euo pipefail
src=$1 consumer=$2 work=$3
shift 3  # the rest: the parent build's compiler and linker flags (sanitizer builds)
rm -rf "$work"
no_gui=(-DCMAKE_DISABLE_FIND_PACKAGE_VTK=ON -DCMAKE_DISABLE_FIND_PACKAGE_X11=ON)
cmake -S "$src" -B "$work/lib" -DCMAKE_BUILD_TYPE=Release "${no_gui[@]}" -DSCANFEAT_BUILD_FUZZERS=OFF -DBUILD_SHARED_LIBS=ON "$@" \
  > "$work.configure.log"
grep -q "VTK or X11 not found" "$work.configure.log" || { echo "the library did not configure without VTK"; exit 1; }
cmake --build "$work/lib" -j"$(nproc)" > /dev/null
cmake --install "$work/lib" --prefix "$work/prefix" > /dev/null
if ls "$work/prefix"/lib*/cmake/scanfeat/scanfeat-visualization-targets.cmake > /dev/null 2>&1; then
  echo "a build without VTK installed the visualization layer"; exit 1
fi
cmake -S "$consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
  "${no_gui[@]}" "$@" > /dev/null
cmake --build "$work/consumer" > /dev/null
"$work/consumer/consumer_core"
