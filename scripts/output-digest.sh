#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Digests of `scanfeat extract` on the bundled data and the shared logs (time_us removed), one
# line per run, compared with the recorded test/golden/extract.sha256 so that a change that was
# meant to keep the output cannot change it unnoticed.
# Usage: scripts/output-digest.sh SCANFEAT_BINARY [--record]
# The shared logs (../shared/data beside the repository) are compared when they are there.
set -uo pipefail
bin=$1
mode=${2:-check}
root=$(cd "$(dirname "$0")/.." && pwd)
golden="$root/test/golden/extract.sha256"
shared="$root/../shared/data"
cd "$root"
runs=(
  "default|data/laboratory"
  "default|data/corridor"
  "default|data/real"
  "default|data/carmen"
  "ellipses-ada-deskew|data/carmen|--ellipses --segmenter ada --deskew"
  "iav-lrm-median|data/laboratory data/real|--classifier iav --line-fit lrm --median 3"
)
if [ -d "$shared" ]; then
  for f in "$shared"/carmen/*.log "$shared"/rosbag/*.bag; do
    runs+=("default|../shared/data/${f#"$shared"/}")
  done
fi
actual=$(mktemp)
trap 'rm -f "$actual"' EXIT
for r in "${runs[@]}"; do
  IFS='|' read -r name inputs opts <<< "$r"
  # shellcheck disable=SC2086
  sum=$("$bin" extract $inputs $opts 2>/dev/null | sed -E 's/"time_us":[^,}]*//' | sha256sum | cut -d' ' -f1)
  echo "$sum  $name $inputs" >> "$actual"
done
if [ "$mode" = "--record" ]; then
  cp "$actual" "$golden"
  echo "recorded $(wc -l < "$golden") digests in $golden"
  exit 0
fi
fail=0 checked=0
while read -r sum name inputs; do
  want=$(grep -F "  $name $inputs" "$golden" | head -1 | cut -d' ' -f1)
  if [ -z "$want" ]; then echo "FAILED: no recorded digest for '$name $inputs'"; fail=1; continue; fi
  checked=$((checked + 1))
  if [ "$sum" = "$want" ]; then echo "ok: $name $inputs"; else echo "FAILED: $name $inputs: output changed"; fail=1; fi
done < "$actual"
[ -d "$shared" ] || echo "note: $shared is absent; only the bundled data was compared"
echo "$checked digests compared"
exit $fail
