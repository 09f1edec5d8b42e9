#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Every malformed file in test/data/bad/ (listed in EXPECTED.tsv with its expected message) is
# given to scanfeat extract together with a good scan: exit status 2, a message naming the file
# and the reason, and the good scan still processed. Configuration files (mode "config") must
# be rejected before any input is read. "truncated" files must also yield their complete scans.
# Usage: bad_files_test.sh SCANFEAT SOURCE_DIR WORK_DIR
set -u
bin="$1"; src="$2"; work="$3"
bad="$src/test/data/bad"; good="$src/data/real/intel_0100.pcd"
rm -rf "$work"; mkdir -p "$work"
fails=0; n=0
while IFS=$'\t' read -r file mode expect; do
  case "$file" in ''|'#'*) continue ;; esac
  n=$((n + 1))
  out="$work/$file.jsonl"; err="$work/$file.err"
  if [ "$mode" = config ]; then
    "$bin" extract --config "$bad/$file" "$good" -o "$out" 2> "$err"; rc=$?
    ok=$([ $rc -eq 2 ] && grep -qF "$file" "$err" && grep -qF -- "$expect" "$err" && [ ! -s "$out" ] && echo y)
  else
    "$bin" extract "$bad/$file" "$good" -o "$out" 2> "$err"; rc=$?
    ok=$([ $rc -eq 2 ] && grep -qF "$file" "$err" && grep -qF -- "$expect" "$err" &&
         [ "$(grep -c intel_0100 "$out")" -eq 1 ] && echo y)
    if [ "$mode" = truncated ] && [ -n "$ok" ]; then
      ok=$([ "$(grep -c "\"source\":\"$file\"" "$out")" -eq 2 ] && echo y)
    fi
  fi
  if [ -n "$ok" ]; then
    echo "ok: $file"
  else
    echo "FAILED: $file (exit $rc; expected: $expect)"; sed 's/^/  | /' "$err"
    fails=$((fails + 1))
  fi
done < "$bad/EXPECTED.tsv"
echo "$n malformed files, $fails failed"
[ $n -ge 30 ] && [ $fails -eq 0 ]
