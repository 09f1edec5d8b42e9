#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Install scanfeat into a scratch prefix, build an outside project with find_package(scanfeat)
# and run it.
set -euo pipefail
build=$1 src=$2 work=$3
shift 3  # the rest: the parent build's compiler and linker flags (sanitizer builds)
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$work/build" >/dev/null
"$work/build/consumer"
"$work/build/other_point_type"
