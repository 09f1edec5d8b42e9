#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Throughput of the whole command: read a CARMEN log, extract, write JSON Lines to a file.
# The Intel log (910 scans) is repeated 20 times so that process start-up (about 20 ms of
# dynamic linking) does not weigh in. Runs with 1 and 2 threads alternate, 15 of each, and
# the medians are compared, so that a slow phase of a shared machine hits both alike.
# Usage: bench/throughput.sh [LOG] [REPEAT]
set -euo pipefail
cd "$(dirname "$0")/.."
log=${1:-../shared/data/carmen/intel-corrected.log}
rep=${2:-20}
[ -f "$log" ] || { echo "throughput: $log not found" >&2; exit 2; }
bash scripts/build.sh > /dev/null
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for _ in $(seq "$rep"); do cat "$log"; done > "$tmp/big.log"
./build/scanfeat extract "$tmp/big.log" -o "$tmp/out.jsonl"
scans=$(wc -l < "$tmp/out.jsonl")
echo "input: $(basename "$log") x $rep = $scans scans, $(du -m "$tmp/big.log" | cut -f1) MB; output $(du -m "$tmp/out.jsonl" | cut -f1) MB"
run() {  # seconds of one run
  local t0 t1
  t0=$(date +%s%N)
  "$@"
  t1=$(date +%s%N)
  echo "$(( (t1 - t0) / 1000 ))" | awk '{printf "%.4f\n", $1 / 1e6}'
}
: > "$tmp/t1"; : > "$tmp/t2"; : > "$tmp/pair"; : > "$tmp/core"
for _ in $(seq 15); do
  # One core: the process pinned to CPU 0 (the output writer thread shares it).
  run taskset -c 0 ./build/scanfeat extract "$tmp/big.log" --threads 1 -o "$tmp/o0.jsonl" >> "$tmp/core"
  run ./build/scanfeat extract "$tmp/big.log" --threads 1 -o "$tmp/o1.jsonl" >> "$tmp/t1"
  run ./build/scanfeat extract "$tmp/big.log" --threads 2 -o "$tmp/o2.jsonl" >> "$tmp/t2"
  # The machine's own ceiling: two independent single-threaded runs at once.
  run bash -c "./build/scanfeat extract $tmp/big.log -o $tmp/p1.jsonl & ./build/scanfeat extract $tmp/big.log -o $tmp/p2.jsonl; wait" >> "$tmp/pair"
done
med() { sort -g "$1" | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}'; }
m0=$(med "$tmp/core"); m1=$(med "$tmp/t1"); m2=$(med "$tmp/t2"); mp=$(med "$tmp/pair")
awk -v m="$m0" -v n="$scans" 'BEGIN {printf "one core (taskset -c 0, --threads 1): median %.3f s, %.0f scans/s\n", m, n / m}'
awk -v m="$m1" -v n="$scans" 'BEGIN {printf "--threads 1: median %.3f s, %.0f scans/s\n", m, n / m}'
awk -v m="$m2" -v n="$scans" 'BEGIN {printf "--threads 2: median %.3f s, %.0f scans/s\n", m, n / m}'
awk -v a="$m1" -v b="$m2" -v c="$m0" 'BEGIN {printf "speed-up with 2 threads: %.2fx over --threads 1, %.2fx over one core\n", a / b, c / b}'
awk -v a="$m1" -v p="$mp" 'BEGIN {printf "two independent single-threaded runs at once: %.2fx the work of one per unit time\n", 2 * a / p}'
cmp -s <(sed 's/"time_us":[^}]*}$//' "$tmp/o1.jsonl") <(sed 's/"time_us":[^}]*}$//' "$tmp/o2.jsonl") &&
  echo "outputs of 1 and 2 threads identical (time_us aside)"
