#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The fitters' accuracy study: docs/fitting.md and its charts docs/images/fitting-*.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DSCANFEAT_BUILD_BENCH=ON > /dev/null
mkdir -p docs/images
./build/bench/scanfeat_fitting_study docs/images > docs/fitting.md
echo "scanfeat: docs/fitting.md and docs/images/fitting-*.png written"
