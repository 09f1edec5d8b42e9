#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Soak test: the shared logs and bag (the bundled data where they are absent) extracted 20 times
# over with --threads 2, with every malformed input file of test/data/bad/ interleaved. The run
# must end with status 2, write exactly the good scans 20 times, name every bad file, and stay
# under the stated peak memory; so must a run over scans of the largest allowed size.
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

# Scans of the largest size a scan may have (10^6 beams) in each text format and as a cloud,
# and one beyond it, with --threads 2: the same peak bound holds (memory is bounded by one
# scan, not by the input), the oversized scan is refused by name.
awk 'BEGIN {for (s = 0; s < 6; s++) {printf "FLASER 1000000"; for (i = 0; i < 1000000; i++) printf " %.3f", 2 + ((i + s) % 1000) / 1000; print " 0 0 0 0 0 0 1.0 h 1.0"}}' > "$work/huge.log"
awk 'BEGIN {for (i = 0; i < 1000000; i++) printf "%s%.3f", (i ? "," : ""), 3 + (i % 500) / 1000; print ""}' > "$work/huge.csv"
awk 'BEGIN {for (i = 0; i <= 1000000; i++) printf "%s2", (i ? "," : ""); print ""}' > "$work/over.csv"
awk 'BEGIN {n = 1000000; printf "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH %d\nHEIGHT 1\nPOINTS %d\nDATA ascii\n", n, n; pi = 3.14159265358979; for (i = 0; i < n; i++) {a = -pi + 2 * pi * (i + 0.5) / n; printf "%.7g %.7g 0\n", 5 * cos(a), 5 * sin(a)}}' > "$work/huge.pcd"
/usr/bin/time -f "%M" -o "$work/peak_huge.txt" "$bin" extract --threads 2 --keep-going \
  "$work/huge.log" "$work/over.csv" "$work/huge.csv" "$work/huge.pcd" -o "$work/huge.jsonl" 2> "$work/huge.err"
rc=$?
peak=$(tail -1 "$work/peak_huge.txt")
lines=$(wc -l < "$work/huge.jsonl")
[ $rc -eq 2 ] || { echo "FAILED: huge scans: exit status $rc, expected 2"; fail=1; }
[ "$lines" -eq 8 ] || { echo "FAILED: huge scans: $lines lines, expected 8"; fail=1; }
grep -q 'over.csv:1: more ranges than a scan may have (1000000)' "$work/huge.err" ||
  { echo "FAILED: the oversized scan is not refused by name"; fail=1; }
[ "$peak" -lt "$max_kb" ] || { echo "FAILED: huge scans: peak memory $peak KB, bound $max_kb KB"; fail=1; }
echo "huge scans: $lines of 10^6 beams written, the oversized one refused, exit $rc, peak $((peak / 1024)) MB"
rm -f "$work"/huge.* "$work/over.csv"
exit $fail
