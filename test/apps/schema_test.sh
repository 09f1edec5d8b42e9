#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The JSON Lines of every command that writes them (extract with several option sets, segment
# alone and with every segmenter) validate against docs/schema.json (Debian's python3-jsonschema
# under /usr/bin/python3).
# Usage: schema_test.sh SCANFEAT SOURCE_DIR WORK_DIR
set -euo pipefail
bin=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
bag="$src/../shared/data/rosbag"
"$bin" extract "$src/data/laboratory" "$src/data/real" "$src/data/carmen" -o "$work/extract.jsonl"
"$bin" extract "$src/data/carmen" --ellipses --segmenter ada --deskew -o "$work/extract-options.jsonl"
"$bin" extract "$src/data/real" --no-timing -o "$work/extract-no-timing.jsonl"
"$bin" extract "$src/data/real" "$src/data/carmen" --line-quality -o "$work/extract-line-quality.jsonl"
[ -d "$bag" ] && "$bin" extract "$bag" -o "$work/extract-bag.jsonl"
# ROS 1 (bz2, lz4) and ROS 2 (MCAP, .db3) bags: records with frame_id.
"$bin" extract "$src/test/data/bags" -o "$work/extract-bags.jsonl"
"$bin" segment "$src/data/carmen" -o "$work/segment.jsonl"
"$bin" segment --segmenter all "$src/data/real" -o "$work/segment-all.jsonl"
/usr/bin/python3 "$src/test/apps/schema_test.py" "$src/docs/schema.json" "$work"/*.jsonl
