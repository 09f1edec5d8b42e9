#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The main job on the bundled scans: extract every landmark (JSON Lines), draw pictures of
# them, write an HTML report, and evaluate the simulated laboratory against its ground truth.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DSCANFEAT_BUILD_TESTS=OFF -DSCANFEAT_BUILD_BENCH=OFF
mkdir -p out
./build/scanfeat extract data/laboratory data/corridor data/real data/carmen --threads 2 \
  -o out/landmarks.jsonl --render out/pictures
echo "scanfeat: landmarks of $(wc -l < out/landmarks.jsonl) scans in out/landmarks.jsonl, pictures in out/pictures/"
./build/scanfeat render data/laboratory --scan 0 -o out/laboratory.png
./build/scanfeat report data/laboratory data/corridor data/real data/carmen -o out/report --images 24
echo "scanfeat: report in out/report/index.html (open it in a browser; it works offline)"
./build/scanfeat evaluate data/laboratory | tee out/laboratory-evaluation.md
