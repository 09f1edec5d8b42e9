#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Pictures and reports end to end: scanfeat render / extract --render / report on bundled real
# and simulated scans (and on ../shared/data when it is beside the project), the report opened
# in headless Chromium and its screenshot checked.
# Usage: report_test.sh SCANFEAT SOURCE_DIR WORK_DIR PNG_CHECK
set -u
bin="$1"; src="$2"; work="$3"; png="$4"
rm -rf "$work"; mkdir -p "$work"
fails=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAILED: $1"; fails=$((fails + 1)); fi; }
unset DISPLAY  # the commands must start their own X server

"$bin" render "$src/data/laboratory" --scan 2 -o "$work/lab.png" --width 900 --height 700 2> "$work/render.err"; rc=$?
check "render exits 0" "[ $rc -eq 0 ]"
check "render: picture of the asked size, not blank" "'$png' '$work/lab.png' 900 700 0.01 > /dev/null"
"$bin" render "$src/data/carmen/mit-csail-robotlaser1-excerpt.log" --scan 5 -o "$work/robot.png" 2>/dev/null; rc=$?
check "render a ROBOTLASER1 scan" "[ $rc -eq 0 ] && '$png' '$work/robot.png' 1200 900 0.005 > /dev/null"
"$bin" render "$src/data/laboratory" --scan 999 -o "$work/none.png" 2> "$work/none.err"; rc=$?
check "render: a scan that does not exist is named" "[ $rc -eq 2 ] && grep -q 'there is no scan 999 (the inputs hold 10)' '$work/none.err'"
"$bin" render "$src/data/laboratory" -o "$work/missing-dir/x.png" 2> "$work/dir.err"; rc=$?
check "render: missing output directory named" "[ $rc -eq 2 ] && grep -q 'does not exist' '$work/dir.err'"
PATH=/nonexistent "$bin" render "$src/data/laboratory" -o "$work/noX.png" 2> "$work/nox.err"; rc=$?
check "render without X and without Xvfb says what to install" "[ $rc -eq 2 ] && grep -q 'apt-get install xvfb' '$work/nox.err'"

"$bin" extract "$src/data/real" "$src/data/carmen/intel-corrected-excerpt.log" --render "$work/pics" --render-every 10 \
  -o "$work/x.jsonl" 2> "$work/extract.err"; rc=$?
check "extract --render exits 0" "[ $rc -eq 0 ]"
check "extract --render: one picture per PCD scan and every 10th log scan" "[ \$(ls '$work/pics' | wc -l) -eq 8 ]"
check "extract --render: pictures named by source and scan" "[ -f '$work/pics/intel-corrected-excerpt.log-20.png' ]"
"$bin" extract "$src/data/laboratory" "$src/data/corridor" --render "$work/pics2" -o /dev/null 2> /dev/null
check "extract --render: same file names in two directories give distinct pictures" "[ \$(ls '$work/pics2' | wc -l) -eq 20 ] && [ -f '$work/pics2/scan_0000.pcd-0-2.png' ]"
for f in "$work"/pics/*.png; do
  check "picture $(basename "$f") not blank" "'$png' '$f' 1200 900 0.005 > /dev/null"
done

"$bin" report "$src/data/laboratory" "$src/data/carmen" -o "$work/report" --images 6 2> "$work/report.err"; rc=$?
check "report exits 0" "[ $rc -eq 0 ]"
check "report: index.html" "[ -f '$work/report/index.html' ]"
check "report: six pictures" "[ \$(ls '$work/report/scans' | wc -l) -eq 6 ]"
check "report: every image it references exists (offline)" \
  "grep -o 'src=\"[^\"]*\"' '$work/report/index.html' | sed 's/src=\"//; s/\"\$//' | while read -r f; do [ -f '$work/report/'\"\$f\" ] || exit 1; done"
check "report: no remote resources" "! grep -q 'http' '$work/report/index.html'"
check "report: counts, timing, parameters and the table of all scans" \
  "grep -q '<h2>Landmarks</h2>' '$work/report/index.html' && grep -q 'p99' '$work/report/index.html' && grep -q 'sigma_range' '$work/report/index.html' && [ \$(grep -c '<tr><td class=l>' '$work/report/index.html') -ge 160 ]"
for c in counts time totals; do
  check "chart $c not blank" "'$png' '$work/report/charts/$c.png' 0 0 0.005 > /dev/null"
done
# Fifteen sources (ten PCD files, five logs): a row and a chart of its own for each.
check "report: a per-source table with a row per source" \
  "grep -q '<h2>Per source</h2>' '$work/report/index.html' && [ \$(sed -n '/<h2>Per source/,/<\/table>/p' '$work/report/index.html' | grep -c '<tr><td class=l>') -eq 15 ]"
check "report: a chart per source, not blank" "[ -f '$work/report/charts/source-14.png' ] && '$png' '$work/report/charts/source-14.png' 0 0 0.005 > /dev/null"
"$bin" report "$src/data/carmen/intel-corrected-excerpt.log" -o "$work/one" --images 0 2> /dev/null
check "report of one source: no per-source section" "! grep -q 'Per source' '$work/one/index.html'"
# report --slam: the SLAM section of scanfeat slam's run, its outputs beside the page.
"$bin" report "$src/data/carmen/intel-corrected-excerpt.log" --images 0 --slam \
  --odometry-noise 0.01,0.001,0.01,0.001 --seed 3 -o "$work/slam" 2> /dev/null; rc=$?
check "report --slam: exit 0, a SLAM section with odometry, ICP and ekf rows" \
  "[ $rc -eq 0 ] && grep -q '<h2>SLAM</h2>' '$work/slam/index.html' && grep -q '<td class=l>odometry</td>' '$work/slam/index.html' && grep -q '<td class=l>ekf (jcbb)</td>' '$work/slam/index.html'"
check "report --slam: trajectory, map and errors beside it, the map picture not blank" \
  "[ \$(wc -l < '$work/slam/slam/trajectory.jsonl') -eq 30 ] && grep -q '\"landmarks\"' '$work/slam/slam/map.json' && grep -q ate_position '$work/slam/slam/errors.json' && '$png' '$work/slam/slam/map.png' 0 0 0.003 > /dev/null"
"$bin" report "$src/data/carmen/intel-corrected-excerpt.log" --slam --odometry-noise 1,2 -o "$work/slambad" 2> "$work/slambad.err"; rc=$?
check "report --slam with a bad --odometry-noise: usage error before any work" \
  "[ $rc -eq 2 ] && grep -q 'A1,A2,A3,A4' '$work/slambad.err' && [ ! -e '$work/slambad/index.html' ]"
"$bin" report "$src/data/laboratory" --images 0 --slam -o "$work/slampcd" 2> "$work/slampcd.err"; rc=$?
check "report --slam on clouds without odometry: the report, the problem named, exit 2" \
  "[ $rc -eq 2 ] && grep -q 'no odometry and no poses' '$work/slampcd.err' && grep -q 'SLAM reported problems' '$work/slampcd/index.html'"
browser=$(command -v chromium || command -v chromium-browser || true)
check "chromium is installed" "[ -n '$browser' ]"
if [ -n "$browser" ]; then
  timeout 120 "$browser" --headless=new --no-sandbox --disable-gpu --hide-scrollbars --window-size=1300,2000 \
    --screenshot="$work/shot.png" "file://$work/report/index.html" > "$work/chromium.log" 2>&1
  check "chromium renders the report" "[ -f '$work/shot.png' ]"
  # The page's charts and pictures make it far from blank; a page whose images failed is mostly white.
  check "report screenshot shows its charts and pictures" "'$png' '$work/shot.png' 1300 2000 0.05"
fi

"$bin" repeatability "$src/data/carmen" "$src/data/laboratory/scan_0000.pcd" --failures "$work/fail" --max-failures 2 \
  > "$work/rep.md" 2> "$work/rep.err"; rc=$?
check "repeatability: a row per log, the PCD without poses said so" "[ $rc -eq 0 ] && grep -q '^| intel-corrected-excerpt.log | 29 | 0\.' '$work/rep.md' && grep -q 'scan_0000.pcd | - | (no poses' '$work/rep.md'"
check "repeatability: pictures of failures" "[ -f '$work/fail/failure-1.png' ] && [ -f '$work/fail/failure-2.png' ] && '$png' '$work/fail/failure-1.png' 1200 900 0.003 > /dev/null"

if [ -d "$src/../shared/data" ]; then
  "$bin" report "$src/../shared/data/carmen" "$src/../shared/data/rosbag" -o "$work/shared-report" \
    --images 8 --threads 2 2> "$work/shared-report.err"; rc=$?
  check "report over every file of the shared data, no error" "[ $rc -eq 0 ] && [ \$(wc -l < '$work/shared-report.err') -eq 1 ] && grep -q '^scanfeat: report of 3705 scans' '$work/shared-report.err'"
  for f in "$src"/../shared/data/carmen/*.log "$src"/../shared/data/rosbag/*.bag; do
    "$bin" render "$f" --scan 10 -o "$work/shared-$(basename "$f").png" 2>/dev/null; rc=$?
    check "render scan 10 of $(basename "$f")" "[ $rc -eq 0 ] && '$png' '$work/shared-$(basename "$f").png' 1200 900 0.003 > /dev/null"
  done
fi
echo "$fails failed"
[ $fails -eq 0 ]
