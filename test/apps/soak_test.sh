#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Soak test: the shared logs and bag (the bundled data where they are absent) extracted 20 times
# over with --threads 2, with every malformed input file of test/data/bad/ interleaved. The run
# must end with status 2, write exactly the good scans 20 times, name every bad file, and stay
# under the stated peak memory.
# Usage: soak_test.sh SCANFEAT SOURCE_DIR WORK_DIR [MAX_MB]
# MAX_MB, the peak resident memory bound, is 200 MB; a build with AddressSanitizer passes a
# larger one (its shadow memory and quarantine: 433 MB measured).
set -u
bin=$1 src=$2 work=$3
max_kb=$((${4:-200} * 1024))
rm -rf "$work" && mkdir -p "$work"
good=("$src/../shared/data/carmen" "$src/../shared/data/rosbag")
[ -d "${good[0]}" ] || good=("$src/data/carmen" "$src/data/laboratory" "$src/data/real")
mapfile -t bad < <(awk -F'\t' '$2 == "input" { print $1 }' "$src/test/data/bad/EXPECTED.tsv")
"$bin" extract "${good[@]}" -o "$work/once.jsonl" 2> /dev/null
once=$(wc -l < "$work/once.jsonl")
# Some bad files still hold complete scans before their damage (a truncated bag).
"$bin" extract "${bad[@]/#/$src/test/data/bad/}" -o "$work/bad.jsonl" 2> /dev/null
from_bad=$(wc -l < "$work/bad.jsonl")
args=()
for round in $(seq 0 19); do
  args+=("${good[@]}")
  # Each bad file once, spread over the rounds.
  for ((k = round; k < ${#bad[@]}; k += 20)); do args+=("$src/test/data/bad/${bad[$k]}"); done
done
/usr/bin/time -f "%M" -o "$work/peak.txt" "$bin" extract --threads 2 "${args[@]}" \
  -o "$work/soak.jsonl" 2> "$work/soak.err"
rc=$?
peak=$(tail -1 "$work/peak.txt")
lines=$(wc -l < "$work/soak.jsonl")
fail=0
[ $rc -eq 2 ] || { echo "FAILED: exit status $rc, expected 2"; fail=1; }
want=$((20 * once + from_bad))
[ "$lines" -eq $want ] || { echo "FAILED: $lines lines, expected $want"; fail=1; }
for b in "${bad[@]}"; do
  grep -qF "$b" "$work/soak.err" || { echo "FAILED: $b is not named in the messages"; fail=1; }
done
[ "$peak" -lt "$max_kb" ] || { echo "FAILED: peak memory $peak KB, bound $max_kb KB"; fail=1; }
echo "soak: $lines lines (20 x $once + $from_bad from the bad files), ${#bad[@]} bad files named, exit $rc, peak $((peak / 1024)) MB"
exit $fail
