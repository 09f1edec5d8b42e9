#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Build everything and run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DSCANFEAT_BUILD_TESTS=ON
cd build
ctest --output-on-failure -j"$(nproc)"
