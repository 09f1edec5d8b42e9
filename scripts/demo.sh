#!/usr/bin/env bash
# The main job on the bundled sample scans: extract every landmark, write JSON Lines.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DSCANFEAT_BUILD_TESTS=OFF -DSCANFEAT_BUILD_BENCH=OFF
mkdir -p out
./build/scanfeat extract data/laboratory data/corridor data/real -o out/landmarks.jsonl
echo "scanfeat: landmarks of $(wc -l < out/landmarks.jsonl) scans written to out/landmarks.jsonl"
./build/scanfeat evaluate data/laboratory | tee out/laboratory-evaluation.md
