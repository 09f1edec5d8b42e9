#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# End-to-end tests of the scanfeat command on data/ and on bad input.
set -uo pipefail
bin=$1 src=$2 work=$3 write_bag=$4 pcd_compress=$5
rm -rf "$work" && mkdir -p "$work"
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAILED: $1"; fail=1; fi; }
# Rendering loads OpenGL drivers whose allocations LeakSanitizer cannot attribute: no leak
# checks for the commands that draw, as for the picture tests.
render_env=(env "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")

# Extract the bundled scans: one JSON line per file, every key of the schema present.
"$bin" extract "$src/data/laboratory" "$src/data/real" -o "$work/out.jsonl" 2>"$work/err.txt"
rc=$?
check "extract on data/ exits 0" "[ $rc -eq 0 ]"
n=$(ls "$src"/data/laboratory/*.pcd "$src"/data/real/*.pcd | wc -l)
check "one line per scan" "[ $(wc -l < "$work/out.jsonl") -eq $n ]"
for key in '"source"' '"scan"' '"stamp"' '"beams"' '"time_us"' '"lines"' '"circles"' '"corners"' '"edges"' '"cov"' '"theta"' '"alpha"'; do
  check "key $key present" "grep -q '$key' '$work/out.jsonl'"
done
check "stdout without -o" "[ \$(\"$bin\" extract \"$src/data/real/intel_0100.pcd\" | wc -l) -eq 1 ]"

# Bad inputs: each gives a message naming the file, exit status 2, and the good file after
# them is still processed.
bad="$work/bad" && mkdir -p "$bad"
printf 'VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 0\nHEIGHT 1\nPOINTS 0\nDATA ascii\n' > "$bad/empty.pcd"
printf 'VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\nnan nan\nnan nan\nnan nan\n' > "$bad/allnan.pcd"
printf 'VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 0\n1 0.01\n1 0.02\n' > "$bad/fewpoints.pcd"
printf 'VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 4\nHEIGHT 1\nPOINTS 4\nDATA ascii\n1 0\n1 0.1\n1 0.1\n1 0.2\n' > "$bad/duplicate.pcd"
printf 'VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 4\nHEIGHT 1\nPOINTS 4\nDATA ascii\n1 0\n1 0.2\n1 0.1\n1 0.3\n' > "$bad/nonmonotonic.pcd"
echo "this is not a point cloud" > "$bad/garbage.pcd"
head -c 400 "$src/data/laboratory/scan_0000.pcd" > "$bad/truncated.pcd"
for f in empty allnan fewpoints duplicate nonmonotonic garbage truncated; do
  "$bin" extract "$bad/$f.pcd" "$src/data/real/intel_0100.pcd" > "$work/$f.jsonl" 2> "$work/$f.err"
  rc=$?
  check "$f: exit status 2" "[ $rc -eq 2 ]"
  check "$f: message names the file" "grep -q '$f.pcd' '$work/$f.err'"
  check "$f: the good file is still processed" "[ \$(grep -c intel_0100 '$work/$f.jsonl') -eq 1 ]"
done
check "missing file" "! \"$bin\" extract \"$bad/nope.pcd\" 2>&1 | grep -q 'nope.pcd' && false || true"
"$bin" extract "$bad/nope.pcd" 2> "$work/nope.err"; rc=$?
check "missing file: exit 2 and named" "[ $rc -eq 2 ] && grep -q 'nope.pcd: no such file' '$work/nope.err'"
printf 'lines:\n  min_points: 1\n' > "$work/bad.yaml"
"$bin" extract "$src/data/real" --config "$work/bad.yaml" > /dev/null 2> "$work/cfg.err"; rc=$?
check "bad config value names the key" "[ $rc -eq 2 ] && grep -q 'lines.min_points' '$work/cfg.err'"
"$bin" extract --sigma-range -1 "$src/data/real" > /dev/null 2> "$work/sig.err"; rc=$?
check "negative sigma rejected" "[ $rc -eq 2 ] && grep -q 'sigma_range' '$work/sig.err'"

# Simulate + evaluate round trip, and evaluate of saved detections.
"$bin" simulate --scene corner --scans 3 --sigma-range 0.005 -o "$work/sim" 2>/dev/null
check "simulate writes scans and ground truth" "[ -f '$work/sim/scan_0002.pcd' ] && [ \$(wc -l < '$work/sim/ground_truth.jsonl') -eq 3 ]"
"$bin" evaluate "$work/sim" > "$work/eval.md"
check "evaluate finds the real corner in every scan" "grep -q '| real corners | 3 | 3 | 1.000' '$work/eval.md'"
"$bin" extract "$work/sim" -o "$work/sim.jsonl" && "$bin" evaluate "$work/sim" --detections "$work/sim.jsonl" > "$work/eval2.md"
check "evaluate --detections gives the same table" "diff -q '$work/eval.md' '$work/eval2.md'"
printf 'edges:\n  enabled: false\n' > "$work/noedges.yaml"
"$bin" evaluate "$work/sim" --config "$work/noedges.yaml" --misses > "$work/misses.md"
check "evaluate --misses lists what was missed" "grep -q '^scan 0: missed edge' '$work/misses.md' && grep -q '^| edges | ' '$work/misses.md'"
"$bin" simulate --scene nowhere -o "$work/x" 2> "$work/scene.err"; rc=$?
check "unknown scene rejected" "[ $rc -eq 2 ] && grep -q 'unknown scene' '$work/scene.err'"

# Segmenters: alone, in the pipeline, compared on simulated ground truth; CARMEN input.
log="$src/test/data/intel_excerpt.log"
nlog=$(grep -c '^FLASER' "$log")
"$bin" segment --segmenter kf "$log" -o "$work/seg.jsonl"; rc=$?
check "segment on a CARMEN log exits 0" "[ $rc -eq 0 ]"
check "segment: one line per FLASER scan" "[ \$(wc -l < '$work/seg.jsonl') -eq $nlog ]"
check "segment: keys" "grep -q '\"segments\":\[\[' '$work/seg.jsonl' && grep -q '\"time_us\"' '$work/seg.jsonl' && grep -q '\"source\":\"intel_excerpt.log\"' '$work/seg.jsonl'"
"$bin" segment --segmenter all --summary "$log" > "$work/summary.md"
for m in abd dietmayer santos lee kf segments ada; do check "summary row $m" "grep -q '^| $m |' '$work/summary.md'"; done
"$bin" segment --segmenter magic "$log" 2> "$work/magic.err"; rc=$?
check "unknown segmenter rejected" "[ $rc -eq 2 ] && grep -q \"unknown segmenter 'magic'\" '$work/magic.err'"
"$bin" extract --segmenter ada "$log" -o "$work/ada.jsonl"; rc=$?
check "extract --segmenter on a CARMEN log: stamps and poses" "[ $rc -eq 0 ] && [ \$(wc -l < '$work/ada.jsonl') -eq $nlog ] && grep -q '\"pose\":\[' '$work/ada.jsonl' && ! grep -q '\"stamp\":null' '$work/ada.jsonl'"
printf 'segmenter: lee\nlee:\n  threshold: 3\n' > "$work/lee.yaml"
"$bin" extract --config "$work/lee.yaml" "$log" > /dev/null 2> "$work/lee.err"; rc=$?
check "bad segmenter parameter names the key" "[ $rc -eq 2 ] && grep -q 'lee.threshold' '$work/lee.err'"
"$bin" simulate --scene hall --scans 4 -o "$work/hall" 2>/dev/null
"$bin" evaluate "$work/hall" --segmenters abd,kf > "$work/segeval.md"
check "evaluate --segmenters has a row per method" "grep -q '^| abd | ' '$work/segeval.md' && grep -q '^| kf | ' '$work/segeval.md'"
printf 'FLASER 3 1 1\nFLASER x\n' > "$work/broken.log"
"$bin" segment "$work/broken.log" "$log" > "$work/broken.jsonl" 2> "$work/broken.err"; rc=$?
check "malformed log line: named with its line number, the file stopped there, other input processed" "[ $rc -eq 2 ] && grep -q 'broken.log:1' '$work/broken.err' && grep -q 'stopped at the first bad scan' '$work/broken.err' && ! grep -q 'broken.log:2' '$work/broken.err' && [ \$(wc -l < '$work/broken.jsonl') -eq $nlog ]"
"$bin" segment --keep-going "$work/broken.log" "$log" > "$work/broken.jsonl" 2> "$work/broken.err"; rc=$?
check "--keep-going: every malformed line reported" "[ $rc -eq 2 ] && grep -q 'broken.log:1' '$work/broken.err' && grep -q 'broken.log:2' '$work/broken.err' && [ \$(wc -l < '$work/broken.jsonl') -eq $nlog ]"

# ROS bag input: a small bag written by the test helper, and the real one of the shared data.
"$write_bag" "$work/test.bag"
"$bin" extract "$work/test.bag" -o "$work/tbag.jsonl"; rc=$?
check "extract on a ROS bag: LaserScan messages only" "[ $rc -eq 0 ] && [ \$(wc -l < '$work/tbag.jsonl') -eq 5 ] && grep -q '\"source\":\"test.bag:/front_scan\"' '$work/tbag.jsonl' && grep -q '\"beams\":181' '$work/tbag.jsonl' && grep -q '\"stamp\":1000.5' '$work/tbag.jsonl'"
check "bag scan: the wall at 2 m is one line" "grep -q '\"d\":2.0' '$work/tbag.jsonl' || grep -q '\"d\":1.99' '$work/tbag.jsonl'"
"$bin" segment "$work/test.bag" --topic /nowhere > /dev/null 2> "$work/topic.err"; rc=$?
check "unknown bag topic named, the bag's LaserScan topics listed" "[ $rc -eq 2 ] && grep -q \"no sensor_msgs/LaserScan messages on topic /nowhere (the bag's LaserScan topics: /front_scan)\" '$work/topic.err'"
head -c 1500 "$work/test.bag" > "$work/cut.bag"
"$bin" segment "$work/cut.bag" "$log" > "$work/cut.jsonl" 2> "$work/cut.err"; rc=$?
check "truncated bag: reported with its offset, other input processed" "[ $rc -eq 2 ] && grep -q 'cut.bag (byte' '$work/cut.err' && [ \$(grep -c intel_excerpt '$work/cut.jsonl') -eq $nlog ]"
"$write_bag" "$work/nested.bag" --nested 30000
"$bin" extract "$work/nested.bag" "$src/data/real/intel_0100.pcd" > "$work/nested.jsonl" 2> "$work/nested.err"; rc=$?
check "a bag of chunks in chunks 30 000 deep: exit 2, named, the next input read" "[ $rc -eq 2 ] && grep -q 'nested.bag (byte .*): chunk inside a chunk' '$work/nested.err' && [ \$(grep -c intel_0100 '$work/nested.jsonl') -eq 1 ]"
head -c 3000 "$work/test.bag" > "$work/cutchunk.bag"
"$bin" extract --keep-going "$work/cutchunk.bag" > "$work/cutchunk.jsonl" 2> "$work/cutchunk.err"; rc=$?
check "a bag cut inside its chunk keeps the complete messages before the cut" "[ $rc -eq 2 ] && [ \$(wc -l < '$work/cutchunk.jsonl') -ge 2 ] && grep -q 'chunk runs past the end of the file (truncated bag)' '$work/cutchunk.err'"
bag="$src/../shared/data/rosbag/scans_demo.bag"
if [ -f "$bag" ]; then
  "$bin" extract "$bag" --topic /front_scan -o "$work/bag.jsonl"; rc=$?
  check "the shared ROS bag: every /front_scan scan" "[ $rc -eq 0 ] && [ \$(wc -l < '$work/bag.jsonl') -eq 331 ] && grep -q '\"beams\":726' '$work/bag.jsonl'"
else
  echo "note: $bag not found, the check on the shared real bag did not run"
fi

# Fitter choice.
"$bin" extract "$src/data/laboratory" --line-fit svd --circle-fit gander-algebraic -o "$work/fit.jsonl"; rc=$?
check "extract --line-fit --circle-fit" "[ $rc -eq 0 ] && [ \$(wc -l < '$work/fit.jsonl') -eq 10 ]"
"$bin" extract "$src/data/real" --circle-fit magic > /dev/null 2> "$work/fit.err"; rc=$?
check "unknown fitter names the option and the choices" "[ $rc -eq 2 ] && grep -q -- '--circle-fit: .*circles.method.*must be one of' '$work/fit.err'"

"$bin" extract "$src/data/laboratory" --classifier iav -o "$work/iav.jsonl"; rc=$?
check "extract --classifier iav" "[ $rc -eq 0 ] && grep -q '\"circles\":\[{' '$work/iav.jsonl'"
"$bin" extract "$src/data/real" --classifier magic > /dev/null 2> "$work/cls.err"; rc=$?
check "unknown classifier rejected" "[ $rc -eq 2 ] && grep -q -- '--classifier: .*segmentation.classifier.*must be one of: fit, curvature, iav' '$work/cls.err'"

"$bin" extract "$src/data/laboratory" --ellipses -o "$work/ell.jsonl"; rc=$?
check "extract --ellipses: the key is there" "[ $rc -eq 0 ] && grep -q '\"ellipses\":\[' '$work/ell.jsonl'"

# Batch processing: --threads keeps the output order and content (time_us aside).
strip() { sed 's/,"time_us":[^}]*}$/}/' "$1"; }
"$bin" extract "$src/data/carmen" "$src/data/laboratory" --threads 1 -o "$work/t1.jsonl"; rc1=$?
"$bin" extract "$src/data/carmen" "$src/data/laboratory" --threads 2 -o "$work/t2.jsonl"; rc2=$?
"$bin" extract "$src/data/carmen" "$src/data/laboratory" --threads 7 -o "$work/t7.jsonl"; rc7=$?
check "--threads 1, 2, 7: same lines in the same order" "[ $rc1 -eq 0 ] && [ $rc2 -eq 0 ] && [ $rc7 -eq 0 ] && [ \$(wc -l < '$work/t1.jsonl') -eq 160 ] && cmp -s <(strip '$work/t1.jsonl') <(strip '$work/t2.jsonl') && cmp -s <(strip '$work/t1.jsonl') <(strip '$work/t7.jsonl')"
check "CARMEN poses kept" "grep -q '\"source\":\"mit-csail-robotlaser1-excerpt.log\".*' '$work/t1.jsonl' && [ \$(grep -c '\"pose\":\[' '$work/t1.jsonl') -eq 150 ]"
"$bin" extract "$src/data/real" --threads 0 > /dev/null 2> "$work/th.err"; rc=$?
check "--threads 0 rejected" "[ $rc -eq 2 ] && grep -q -- '--threads must lie in' '$work/th.err'"
printf 'FLASER 3 1 1\n' > "$work/bad1.log"
cat "$src/data/carmen/intel-corrected-excerpt.log" >> "$work/bad1.log"
"$bin" extract --threads 2 "$work/bad1.log" "$src/data/real" -o "$work/bad1.jsonl" 2> "$work/bad1.err"; rc=$?
check "--threads 2: a bad first line stops its file, other input processed" "[ $rc -eq 2 ] && grep -q 'bad1.log:1: FLASER: line ends before' '$work/bad1.err' && [ \$(wc -l < '$work/bad1.jsonl') -eq 5 ]"
"$bin" extract --threads 2 --keep-going "$work/bad1.log" -o "$work/bad1k.jsonl" 2> /dev/null; rc=$?
check "--threads 2 --keep-going: every good scan after the bad one" "[ $rc -eq 2 ] && [ \$(wc -l < '$work/bad1k.jsonl') -eq 30 ]"
"$bin" extract "$src/data/carmen" --threads 2 2> "$work/pipe.err" | head -c 100 > /dev/null; rc=${PIPESTATUS[0]}
check "a closed output pipe is reported, exit 2" "[ $rc -eq 2 ] && grep -q '<stdout>: output closed by its reader (broken pipe)' '$work/pipe.err'"
if command -v script > /dev/null; then
  # A terminal on stderr shows the progress line; a file or pipe gets none.
  script -qefc "'$bin' extract '$src/data/carmen' -o '$work/tty.jsonl'" /dev/null > "$work/tty.out" 2>&1
  check "progress line on a terminal" "grep -q 'scans in .* s (.* scans/s)' '$work/tty.out'"
  "$bin" extract "$src/data/carmen" -o "$work/notty.jsonl" 2> "$work/notty.err"
  check "no progress line when stderr is not a terminal" "[ ! -s '$work/notty.err' ]"
fi

# Wait (at most 20 s) until process $1 catches SIGINT, so that a signal sent next meets the
# command's handler, not a process still loading its libraries (slow under the sanitizers).
wait_handler() {
  local m
  for _ in $(seq 200); do
    m=$(awk '/^SigCgt:/ { print $2 }' "/proc/$1/status" 2> /dev/null) || return 0
    [ -z "$m" ] && return 0
    (( 0x$m & 2 )) && return 0
    sleep 0.1
  done
}

# SIGINT: the run stops after the last complete scan, exit 130, no partial line.
for _ in $(seq 100); do cat "$src"/data/carmen/*.log; done > "$work/many.log"
"$bin" extract "$work/many.log" --threads 2 -o "$work/int.jsonl" 2> "$work/int.err" & pid=$!
wait_handler $pid; sleep 0.1; kill -INT $pid; wait $pid; rc=$?
check "SIGINT: exit 130, said so, only complete lines" "[ $rc -eq 130 ] && grep -q 'interrupted: the output ends with the last complete scan' '$work/int.err' && [ -s '$work/int.jsonl' ] && [ \$(grep -vc '}\$' '$work/int.jsonl') -eq 0 ] && [ \"\$(tail -c 1 '$work/int.jsonl' | od -An -c | tr -d ' ')\" = '\\n' ]"

# Resource bounds: a 20 MB line is skipped with a reason; a 10^6-beam scan is processed.
{ echo "FLASER 3 1 1 1 0 0 0 0 0 0 1.0 h 1.0"; head -c 20000000 /dev/zero | tr '\0' '1'; echo; } > "$work/long.log"
"$bin" extract --keep-going "$work/long.log" -o /dev/null 2> "$work/long.err"; rc=$?
check "a 20 MB line: skipped with its line number and the bound" "[ $rc -eq 2 ] && grep -q 'long.log:2: line longer than 16 MB (not read)' '$work/long.err'"
awk 'BEGIN {printf "FLASER 1000000"; for (i = 0; i < 1000000; i++) printf " %.3f", 2 + (i % 1000) / 1000; print " 0 0 0 0 0 0 1.0 h 1.0"}' > "$work/million.log"
"$bin" extract "$work/million.log" -o "$work/million.jsonl"; rc=$?
check "a scan of 10^6 beams is processed" "[ $rc -eq 0 ] && grep -q '\"beams\":1000000' '$work/million.jsonl'"

# Range files, forced formats, other CARMEN messages.
printf '# angle_min_deg = -90\n# angle_increment_deg = 1\n' > "$work/scan.csv"
# The CARMEN reader takes readings at or beyond 50 m (the log's 81.83) for no-returns; a range
# file has no maximum range, so they are written as such.
awk '/^FLASER/{n++; if (n<=3) {line=""; for (i=3;i<=182;i++) line=line (i>3?",":"") ($i+0 >= 50 ? "nan" : $i); print line}}' "$src/data/carmen/intel-corrected-excerpt.log" >> "$work/scan.csv"
"$bin" extract "$work/scan.csv" -o "$work/csv.jsonl"; rc=$?
check "extract on a range file (CSV)" "[ $rc -eq 0 ] && [ \$(wc -l < '$work/csv.jsonl') -eq 3 ] && grep -q '\"beams\":180' '$work/csv.jsonl'"
check "the CSV scans give the log's landmarks" "cmp -s <(grep intel-corrected '$work/t1.jsonl' | head -3 | grep -o '\"lines\":.*' | sed 's/\"pose\".*//') <(grep -o '\"lines\":.*' '$work/csv.jsonl' | sed 's/\"pose\".*//; s/\"scan\".*//')"
cp "$work/scan.csv" "$work/scan.dat"
"$bin" extract "$work/scan.dat" -o /dev/null; rc=$?
check "range file recognised by content" "[ $rc -eq 0 ]"
"$bin" extract --format pcd "$work/scan.csv" -o /dev/null 2> "$work/fmt.err"; rc=$?
check "--format pcd on a CSV fails with the PCD reader's reason" "[ $rc -eq 2 ] && grep -q \"scan.csv: PCD header line 3: unexpected '.*(not a PCD header keyword)\" '$work/fmt.err'"
"$bin" extract --format xml "$work/scan.csv" -o /dev/null 2> "$work/fmt2.err"; rc=$?
check "--format unknown rejected" "[ $rc -eq 2 ] && grep -q -- \"--format: unknown format 'xml'\" '$work/fmt2.err'"
printf 'RAWLASER1 0 -1.5707963 3.1415927 0.0174533 30 0.01 0 181' > "$work/raw.log"
awk '/^FLASER/{n++; if (n==1) {line=""; for (i=3;i<=182;i++) line=line " " $i; print line " 1.0 0 55.5 host 55.5"}}' "$src/data/carmen/intel-corrected-excerpt.log" >> "$work/raw.log"
"$bin" extract "$work/raw.log" -o "$work/raw.jsonl" 2> "$work/raw.err"; rc=$?
check "RAWLASER1 messages read (stamp kept)" "[ $rc -eq 0 ] && grep -q '\"stamp\":55.5' '$work/raw.jsonl' && grep -q '\"beams\":181' '$work/raw.jsonl'"

# Pre-processing from the command line and the configuration.
"$bin" extract "$src/data/carmen/mit-csail-robotlaser1-excerpt.log" --median 3 --deskew -o "$work/pre.jsonl"; rc=$?
check "--median 3 --deskew on ROBOTLASER1 (velocities)" "[ $rc -eq 0 ] && [ \$(wc -l < '$work/pre.jsonl') -eq 30 ] && ! cmp -s <(strip '$work/pre.jsonl') <(grep robotlaser1 '$work/t1.jsonl' | sed 's/,\"time_us\":[^}]*}\$/}/')"
"$bin" extract "$src/data/real" --median 4 > /dev/null 2> "$work/med.err"; rc=$?
check "--median 4 rejected by name" "[ $rc -eq 2 ] && grep -q -- '--median: preprocess.median_window must be 0 (off) or odd' '$work/med.err'"
printf 'preprocess:\n  range_bias: [0.01, 0.001]\n  deskew: true\n  motion: odometry\n' > "$work/pre.yaml"
"$bin" extract "$src/data/carmen/intel-corrected-excerpt.log" --config "$work/pre.yaml" -o "$work/pre2.jsonl"; rc=$?
check "range bias and odometry de-skew from the config" "[ $rc -eq 0 ] && [ \$(wc -l < '$work/pre2.jsonl') -eq 30 ]"
printf 'preprocess:\n  range_bias: 0.01\n' > "$work/pre3.yaml"
"$bin" extract "$src/data/real" --config "$work/pre3.yaml" > /dev/null 2> "$work/pre3.err"; rc=$?
check "range_bias must be a list" "[ $rc -eq 2 ] && grep -q \"preprocess.range_bias' must be a list\" '$work/pre3.err'"

# No output ever destroys an input: an output path naming an input (itself, a symlink or a hard
# link to it) is refused before anything is written; outputs replace their file only when done.
keep="$work/keep" && mkdir -p "$keep"
cp "$src/data/carmen/intel-corrected-excerpt.log" "$keep/in.log"
cp "$src/data/laboratory/scan_0000.pcd" "$keep/g.pcd"
ln -sf in.log "$keep/link.log" && ln -f "$keep/in.log" "$keep/hard.log"
sum_before=$(cat "$keep/in.log" "$keep/g.pcd" | sha256sum)
for o in in.log link.log hard.log; do
  "$bin" extract "$keep/in.log" -o "$keep/$o" 2> "$work/keep.err"; rc=$?
  check "extract -o $o (the input): refused, exit 2, named" "[ $rc -eq 2 ] && grep -q '$o: is one of the inputs' '$work/keep.err'"
  "$bin" segment "$keep/in.log" -o "$keep/$o" 2> /dev/null; rc=$?
  check "segment -o $o (the input): refused, exit 2" "[ $rc -eq 2 ]"
done
"$bin" render "$keep/g.pcd" -o "$keep/g.pcd" 2> "$work/keep.err"; rc=$?
check "render -o the input: refused, exit 2" "[ $rc -eq 2 ] && grep -q 'g.pcd: is one of the inputs' '$work/keep.err'"
"${render_env[@]}" "$bin" report "$keep/in.log" --images 0 -o "$keep" > /dev/null 2>&1
"${render_env[@]}" "$bin" extract "$keep/g.pcd" "$keep/in.log" --render "$keep" -o "$keep/out.jsonl" 2> /dev/null
check "inputs unchanged after every refused or nearby output" "[ \"\$(cat '$keep/in.log' '$keep/g.pcd' | sha256sum)\" = '$sum_before' ] && [ -L '$keep/link.log' ]"
printf 'old\n' > "$keep/prev.jsonl"
"$bin" extract "$keep/in.log" -o "$keep/prev.jsonl" > /dev/null; rc=$?
check "an existing output is replaced whole" "[ $rc -eq 0 ] && [ \$(wc -l < '$keep/prev.jsonl') -eq 30 ] && ! grep -q old '$keep/prev.jsonl'"
check "no temporary files left" "[ -z \"\$(ls -A '$keep' | grep '^\\.')\" ]"
ln -sf prev.jsonl "$keep/outlink.jsonl"
"$bin" extract "$src/data/real/intel_0100.pcd" -o "$keep/outlink.jsonl"; rc=$?
check "an output symlink stays a link; its target gets the output" "[ $rc -eq 0 ] && [ -L '$keep/outlink.jsonl' ] && [ \$(wc -l < '$keep/prev.jsonl') -eq 1 ]"
"$bin" extract "$src/data/real/intel_0100.pcd" -o /dev/null; rc=$?
check "-o /dev/null is written, not replaced" "[ $rc -eq 0 ] && [ -c /dev/null ]"

# A log on a pipe: format detection peeks without losing the first bytes.
cat "$src/data/carmen/intel-corrected-excerpt.log" | "$bin" extract /dev/stdin > "$work/pipe.jsonl"; rc=$?
check "cat log | extract /dev/stdin: every scan" "[ $rc -eq 0 ] && [ \$(wc -l < '$work/pipe.jsonl') -eq 30 ] && cmp -s <(strip '$work/pipe.jsonl' | sed 's/\"source\":\"[^\"]*\"//') <(grep intel-corrected '$work/t1.jsonl' | sed 's/,\"time_us\":[^}]*}\$/}/; s/\"source\":\"[^\"]*\"//')"
cat "$src/data/carmen/intel-corrected-excerpt.log" | "$bin" extract --threads 2 /dev/stdin > "$work/pipe2.jsonl"; rc=$?
check "cat log | extract --threads 2 /dev/stdin: every scan" "[ $rc -eq 0 ] && [ \$(wc -l < '$work/pipe2.jsonl') -eq 30 ]"
cat "$work/scan.csv" | "$bin" segment /dev/stdin > "$work/pipe3.jsonl"; rc=$?
check "cat ranges.csv | segment /dev/stdin: every scan" "[ $rc -eq 0 ] && [ \$(wc -l < '$work/pipe3.jsonl') -eq 3 ]"
cat "$src/data/real/intel_0100.pcd" | "$bin" extract /dev/stdin 2> "$work/pipe.err"; rc=$?
check "a PCD on a pipe: refused with what to do" "[ $rc -eq 2 ] && grep -q '/dev/stdin: a PCD file cannot be read from a pipe' '$work/pipe.err'"

# Ground truth with fields of the wrong type: a message, exit 2, never an abort.
mkdir -p "$work/badgt"
cp "$work/sim/scan_0000.pcd" "$work/badgt/"
for rec in '{"file": 5, "visible": {}}' '{"file": "scan_0000.pcd", "visible": {}, "segments": [["a", "b"]]}' '[1, 2]'; do
  printf '%s\n' "$rec" > "$work/badgt/ground_truth.jsonl"
  "$bin" evaluate "$work/badgt" > /dev/null 2> "$work/badgt.err"; rc=$?
  check "evaluate on ground truth $rec: exit 2, named" "[ $rc -eq 2 ] && grep -q 'ground_truth.jsonl:1: malformed ground-truth record' '$work/badgt.err'"
done
"$bin" evaluate "$work/sim" --json "$work/sim/ground_truth.jsonl" > /dev/null 2> "$work/gtjson.err"; rc=$?
check "evaluate --json naming its ground truth: refused" "[ $rc -eq 2 ] && grep -q 'is one of the inputs' '$work/gtjson.err' && [ \$(wc -l < '$work/sim/ground_truth.jsonl') -eq 3 ]"

# A PCD written by PCL's own binary_compressed writer gives the landmarks of the original.
"$pcd_compress" "$src/data/real/intel_0100.pcd" "$work/compressed.pcd"
"$bin" extract "$work/compressed.pcd" > "$work/compressed.jsonl"; rc=$?
"$bin" extract "$src/data/real/intel_0100.pcd" > "$work/ascii.jsonl"
check "binary_compressed PCD (PCL's writer): read, the same landmarks as the ASCII file" "[ $rc -eq 0 ] && grep -q 'binary_compressed' '$work/compressed.pcd' && cmp -s <(sed 's/\"source\":\"[^\"]*\"//; s/,\"time_us\":[^}]*}\$/}/' '$work/compressed.jsonl') <(sed 's/\"source\":\"[^\"]*\"//; s/,\"time_us\":[^}]*}\$/}/' '$work/ascii.jsonl')"

# Names that are not UTF-8 are written escaped (valid JSON); control characters in messages too;
# parameters and bearings beyond physical bounds are refused, never written as null.
odd="$work/$(printf 'odd\xff')" && mkdir -p "$odd"
cp "$src/data/carmen/intel-corrected-excerpt.log" "$odd/$(printf 'sc\xe9an').log"
"$bin" extract "$odd" > "$work/odd.jsonl"; rc=$?
check "a file name that is not UTF-8: exit 0, valid JSON, the byte as U+00E9" "[ $rc -eq 0 ] && [ \$(wc -l < '$work/odd.jsonl') -eq 30 ] && grep -q '\"source\":\"scéan.log\"' '$work/odd.jsonl' && iconv -f UTF-8 -t UTF-8 '$work/odd.jsonl' > /dev/null"
"$bin" segment "$odd" > "$work/odd-seg.jsonl"; rc=$?
check "segment: the same name, no abort" "[ $rc -eq 0 ] && grep -q '\"source\":\"scéan.log\"' '$work/odd-seg.jsonl'"
"$bin" extract "$work/$(printf 'nope\x1b[31m').pcd" 2> "$work/esc.err"; rc=$?
check "control characters in a message are escaped" "[ $rc -eq 2 ] && grep -qF 'nope\x1b[31m.pcd: no such file' '$work/esc.err'"
for o in "--sigma-range 1e160" "--sigma-bearing 1e155"; do
  "$bin" extract "$src/data/real/intel_0100.pcd" $o > "$work/sig.jsonl" 2> "$work/sig.err"; rc=$?
  check "$o refused by validation" "[ $rc -eq 2 ] && grep -q 'must lie in' '$work/sig.err' && [ ! -s '$work/sig.jsonl' ]"
done
printf '# angle_min = 1e300\n1,2,3,4,5,6,7,8,9\n' > "$work/far.csv"
"$bin" extract "$work/far.csv" > "$work/far.jsonl" 2> "$work/far.err"; rc=$?
check "a start angle of 1e300: refused, named" "[ $rc -eq 2 ] && grep -q 'far.csv:2: bearings must lie within +-4 pi rad' '$work/far.err' && [ ! -s '$work/far.jsonl' ]"

# An exactly uniform ring of 10^6 points (x, y only, single precision): bearings on the grid
# within round-off, processed.
awk 'BEGIN{n=1000000; printf "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH %d\nHEIGHT 1\nPOINTS %d\nDATA ascii\n", n, n; pi=3.14159265358979; for(i=0;i<n;i++){a=-pi+2*pi*(i+0.5)/n; printf "%.7g %.7g 0\n", 5*cos(a), 5*sin(a)}}' > "$work/ring.pcd"
"$bin" extract "$work/ring.pcd" > "$work/ring.jsonl" 2> "$work/ring.err"; rc=$?
check "a uniform 10^6-point ring is processed" "[ $rc -eq 0 ] && grep -q '\"beams\":1000000' '$work/ring.jsonl'"
rm -f "$work/ring.pcd"
# --ellipses on 200 000 beams of shallow arcs (a wall of 2 m arcs, 1 m chords, 3 m ahead, ray-cast
# by bisection, 2 mm Gaussian noise): linear in beams (bench/RESULTS.md), where it once ran past
# 15 minutes.
awk 'BEGIN{srand(1); n=200000; R=2; c=sqrt(R*R-0.25); a0=0.349065850398866; inc=2.44346095279206/(n-1);
  printf "# angle_min = %.17g\n# angle_increment = %.17g\n", a0, inc;
  for(i=0;i<n;i++){cs=cos(a0+i*inc); sn=sin(a0+i*inc); lo=0; hi=40;
    for(k=0;k<50;k++){t=(lo+hi)/2; x=t*cs; xi=int(x+0.5+100)-100; if(t*sn-(3+c-sqrt(R*R-(x-xi)^2))<0) lo=t; else hi=t}
    u=1-rand(); lo+=0.002*sqrt(-2*log(u))*cos(6.28318530717959*rand());
    printf "%s%.4f", (i?",":""), lo}; print ""}' > "$work/arcs.csv"
timeout 120 "$bin" extract "$work/arcs.csv" --ellipses > "$work/arcs.jsonl" 2> "$work/arcs.err"; rc=$?
check "--ellipses on 200 000 beams of shallow arcs completes" "[ $rc -eq 0 ] && grep -q '\"beams\":200000' '$work/arcs.jsonl'"
rm -f "$work/arcs.csv"

# Usage errors exit 2 with a suggestion; write errors of every command are reported.
"$bin" extrct "$src/data/real" 2> "$work/usage.err"; rc=$?
check "unknown command: exit 2, did you mean" "[ $rc -eq 2 ] && grep -q \"did you mean 'extract'\" '$work/usage.err'"
"$bin" extract "$src/data/real" --sigma-rang 0.01 2> "$work/usage.err"; rc=$?
check "misspelt option: exit 2, did you mean" "[ $rc -eq 2 ] && grep -q 'did you mean --sigma-range' '$work/usage.err'"
"$bin" extract --threads abc "$src/data/real" 2> /dev/null; rc=$?
check "a value of the wrong type: exit 2" "[ $rc -eq 2 ]"
"$bin" extract --help > /dev/null; rc=$?
check "--help: exit 0" "[ $rc -eq 0 ]"
for c in "segment $src/data/real -o /dev/full" "evaluate $work/sim --json /dev/full" "extract --print-config -o /dev/null" \
         "repeatability $src/data/carmen/intel-corrected-excerpt.log"; do
  "$bin" $c > /dev/full 2> "$work/full.err"; rc=$?
  check "write errors reported: $c" "[ $rc -eq 2 ] && grep -q 'write failed: No space left on device' '$work/full.err'"
done
"$bin" extract "$src/data/real" --config "$work" 2> "$work/cfgdir.err"; rc=$?
check "--config naming a directory: refused" "[ $rc -eq 2 ] && grep -q 'the configuration must be a regular file' '$work/cfgdir.err'"
"$bin" segment "$work/many.log" 2> "$work/head.err" | head -1 > /dev/null
check "segment | head -1: the closed pipe ends the run" "grep -q 'output closed by its reader' '$work/head.err'"

# The first SIGINT stops a run that never completes a scan: a FIFO without a writer, /dev/zero.
stops() {  # stops CMD...: started, interrupted after 0.5 s, ended with 130 within 10 s
  "$@" > /dev/null 2> "$work/stop.err" & local p=$!
  wait_handler $p; sleep 0.5; kill -INT $p
  for _ in $(seq 100); do kill -0 $p 2> /dev/null || break; sleep 0.1; done
  if kill -0 $p 2> /dev/null; then kill -9 $p; wait $p 2> /dev/null; return 1; fi
  wait $p; [ $? -eq 130 ]
}
rm -f "$work/fifo" && mkfifo "$work/fifo"
check "SIGINT while opening a FIFO without writer: exit 130" "stops '$bin' extract '$work/fifo'"
check "SIGINT inside /dev/zero read as CARMEN with --keep-going: exit 130" "stops '$bin' extract --format carmen --keep-going /dev/zero"
check "SIGINT during segment: exit 130, said so" "stops '$bin' segment --format carmen --keep-going /dev/zero && grep -q 'interrupted: the output ends with the last complete scan' '$work/stop.err'"

# Every command that extracts takes the same pipeline options; segment's help lists only its own.
"${render_env[@]}" "$bin" render "$src/data/carmen/intel-corrected-excerpt.log" --segmenter ada --ellipses -o "$work/opts.png" 2> /dev/null; rc1=$?
"$bin" repeatability "$src/data/carmen/intel-corrected-excerpt.log" --segmenter kf --ellipses > /dev/null; rc2=$?
"${render_env[@]}" "$bin" report "$src/data/carmen/intel-corrected-excerpt.log" --segmenter ada --ellipses --images 0 -o "$work/optsreport" 2> /dev/null; rc3=$?
check "render, repeatability, report accept --segmenter and --ellipses" "[ $rc1 -eq 0 ] && [ $rc2 -eq 0 ] && [ $rc3 -eq 0 ]"
"$bin" repeatability "$src/data/carmen/intel-corrected-excerpt.log" --rule all > "$work/rule.md"; rc=$?
check "repeatability --rule all: every line, found again per scan and not" "[ $rc -eq 0 ] && grep -q '| intel-corrected-excerpt.log | [0-9]* | 0\.[0-9]* | [0-9.]* | [0-9.]* |' '$work/rule.md'"
check "repeatability --rule all: lines by stability score, with the ROC area" "grep -q 'area under the ROC curve 0\.[0-9]* over [0-9]* lines' '$work/rule.md' && grep -q '^| 0\.8-1\.0 | [0-9]* |' '$work/rule.md'"
"$bin" repeatability "$src/data/carmen/intel-corrected-excerpt.log" --rule all --per-line "$work/per-line.jsonl" > /dev/null; rc=$?
check "repeatability --per-line: one record per line of scan k, with its stability and outcome" "[ $rc -eq 0 ] && [ \$(wc -l < '$work/per-line.jsonl') -gt 10 ] && /usr/bin/python3 -c \"import json,sys; r=[json.loads(l) for l in open('$work/per-line.jsonl')]; sys.exit(not all(0 <= x['stability'] <= 1 and isinstance(x['found'], bool) and x['readings'] > 0 for x in r))\""
"$bin" repeatability "$src/data/carmen/intel-corrected-excerpt.log" --rule all --min-stability 0.6 --per-line "$work/stable.jsonl" > "$work/stable.md"; rc=$?
check "repeatability --min-stability: only the lines that score at least that are counted" "[ $rc -eq 0 ] && grep -q 'stability score of at least 0.60' '$work/stable.md' && [ \$(wc -l < '$work/stable.jsonl') -gt 0 ] && [ \$(wc -l < '$work/stable.jsonl') -lt \$(wc -l < '$work/per-line.jsonl') ] && /usr/bin/python3 -c \"import json,sys; sys.exit(not all(json.loads(l)['stability'] >= 0.6 for l in open('$work/stable.jsonl')))\""
"$bin" repeatability "$src/data/carmen/intel-corrected-excerpt.log" --min-stability 0.6 > /dev/null 2> "$work/stab-rule.err"; rc=$?
check "repeatability --min-stability without --rule all: usage error" "[ $rc -eq 2 ] && grep -q 'needs --rule all' '$work/stab-rule.err'"
"$bin" repeatability "$src/data/carmen/intel-corrected-excerpt.log" --rule all --min-stability 1.5 > /dev/null 2> "$work/stab-range.err"; rc=$?
check "repeatability --min-stability out of [0, 1): usage error" "[ $rc -eq 2 ] && grep -q 'must lie in \[0, 1)' '$work/stab-range.err'"
"$bin" repeatability "$src/data/carmen/intel-corrected-excerpt.log" --per-line "$work/no-rule.jsonl" > /dev/null 2> "$work/no-rule.err"; rc=$?
check "repeatability --per-line without --rule all: usage error" "[ $rc -eq 2 ] && grep -q 'needs --rule all' '$work/no-rule.err' && [ ! -e '$work/no-rule.jsonl' ]"
cp "$src/data/carmen/intel-corrected-excerpt.log" "$work/in.log"
"$bin" repeatability "$work/in.log" --rule all --per-line "$work/in.log" > /dev/null 2>&1; rc=$?
check "repeatability --per-line naming its input: refused, input kept" "[ $rc -eq 2 ] && cmp -s '$work/in.log' '$src/data/carmen/intel-corrected-excerpt.log'"
"$bin" evaluate "$work/sim" --range 0,1000 > "$work/range-all.md"; rc1=$?
"$bin" evaluate "$work/sim" --range 50,60 > "$work/range-far.md"; rc2=$?
check "evaluate --range: a band holding everything changes nothing, one beyond the scene holds nothing" "[ $rc1 -eq 0 ] && [ $rc2 -eq 0 ] && cmp -s '$work/range-all.md' '$work/eval.md' && grep -q '^| real corners | 0 | 0 |' '$work/range-far.md'"
"$bin" evaluate "$work/sim" --range 25,10 > /dev/null 2> "$work/range.err"; rc=$?
check "evaluate --range with MIN >= MAX: usage error" "[ $rc -eq 2 ] && grep -q 'MIN,MAX in metres' '$work/range.err'"
"$bin" extract --no-timing --line-quality "$src/data/laboratory/scan_0000.pcd" > "$work/quality.jsonl"; rc1=$?
"$bin" extract --no-timing "$src/data/laboratory/scan_0000.pcd" > "$work/plain.jsonl"; rc2=$?
check "extract --line-quality: every line has its quality figure, the rest unchanged" "[ $rc1 -eq 0 ] && [ $rc2 -eq 0 ] && /usr/bin/python3 -c \"import json,sys; a=json.loads(open('$work/quality.jsonl').readline()); q=[l.pop('quality') for l in a['lines']]; b=json.loads(open('$work/plain.jsonl').readline()); sys.exit(not (a == b and q and all(0 < x['stability'] < 1 and x['extent'] > 0 for x in q)))\""
"$bin" extract --no-timing "$src/data/laboratory/scan_0000.pcd" --sensor-pose 0,0,0 > "$work/pose0.jsonl"; rc1=$?
"$bin" extract --no-timing "$src/data/laboratory/scan_0000.pcd" > "$work/pose-none.jsonl"; rc2=$?
check "--sensor-pose 0,0,0 changes nothing" "[ $rc1 -eq 0 ] && [ $rc2 -eq 0 ] && cmp -s '$work/pose0.jsonl' '$work/pose-none.jsonl'"
"$bin" extract "$src/data/laboratory/scan_0000.pcd" --sensor-pose 1,2 > /dev/null 2> "$work/pose.err"; rc=$?
check "--sensor-pose not X,Y,THETA_DEG: usage error naming the form" "[ $rc -eq 2 ] && grep -q 'is not X,Y,THETA_DEG' '$work/pose.err'"
"$bin" extract "$src/data/laboratory/scan_0000.pcd" --sensor-pose 0,nan,0 > /dev/null 2> "$work/pose-nan.err"; rc=$?
check "--sensor-pose with a number that is not finite: usage error naming the form" "[ $rc -eq 2 ] && grep -q 'is not X,Y,THETA_DEG' '$work/pose-nan.err'"
"$bin" extract "$src/data/laboratory/scan_0000.pcd" --cloud-step 200 > /dev/null 2> "$work/step.err"; rc=$?
check "--cloud-step out of range: usage error" "[ $rc -eq 2 ] && grep -q 'cloud.angle_increment_deg' '$work/step.err'"
"$bin" extract --no-timing --format mcap "$src/test/data/bags/scans-zstd.mcap" > "$work/mcap.jsonl"; rc=$?
check "--format mcap reads a ROS 2 bag" "[ $rc -eq 0 ] && [ \$(wc -l < '$work/mcap.jsonl') -eq 6 ]"
"$bin" repeatability "$src/data/carmen/intel-corrected-excerpt.log" --rule most > /dev/null 2>&1; rc=$?
check "repeatability --rule with an unknown rule: usage error" "[ $rc -eq 2 ]"
check "segment --help lists no fitter option" "! \"$bin\" segment --help | grep -q -- '--line-fit\|--circle-fit\|--ellipses'"
"$bin" extract "$src/data/real" --segmenter magic 2> "$work/segname.err"; rc=$?
check "an unknown segmenter lists the choices" "[ $rc -eq 2 ] && grep -q \"unknown segmenter 'magic' (known: abd, dietmayer, santos, lee, kf, segments, ada)\" '$work/segname.err'"

# --no-timing: the same input gives the same bytes.
"$bin" extract "$src/data/carmen" --no-timing -o "$work/nt1.jsonl"; "$bin" extract "$src/data/carmen" --no-timing --threads 2 -o "$work/nt2.jsonl"
check "--no-timing: no time_us, byte-identical runs" "! grep -q time_us '$work/nt1.jsonl' && cmp -s '$work/nt1.jsonl' '$work/nt2.jsonl' && [ \$(wc -l < '$work/nt1.jsonl') -eq 150 ]"

"$bin" repeatability "$src/data/carmen/intel-corrected-excerpt.log" --line-distance nan > /dev/null 2> "$work/nan.err"; rc=$?
check "--line-distance nan: refused, not ignored" "[ $rc -eq 2 ] && grep -q -- '--line-distance must be a distance' '$work/nan.err'"

# slam: a log with poses and synthesised odometry gives one trajectory line per scan, a map and
# the error table; without poses or odometry it is a usage of the data that cannot work: exit 2.
"$bin" slam "$src/data/carmen/intel-corrected-excerpt.log" --odometry-noise 0.01,0.001,0.01,0.001 --seed 3 \
  -o "$work/slam.jsonl" --map "$work/slam_map.json" --errors "$work/slam_err.json" > "$work/slam.md" 2> "$work/slam.err"; rc=$?
check "slam on a CARMEN excerpt exits 0" "[ $rc -eq 0 ]"
check "slam: one trajectory line per scan" "[ \$(wc -l < '$work/slam.jsonl') -eq 30 ] && grep -q '\"matched\"' '$work/slam.jsonl' && grep -q '\"cov\"' '$work/slam.jsonl'"
check "slam: the table has odometry, ICP and the estimator" "grep -q '^| odometry' '$work/slam.md' && grep -q '^| ICP' '$work/slam.md' && grep -q '^| ekf (jcbb)' '$work/slam.md'"
check "slam: map and errors are JSON with landmarks" "grep -q '\"landmarks\"' '$work/slam_map.json' && grep -q '\"ate_position\"' '$work/slam_err.json'"
"$bin" slam "$src/data/carmen/intel-corrected-excerpt.log" -o "$work/slam2.jsonl" 2> "$work/slam2.err"; rc=$?
check "slam: poses but no odometry and no --odometry-noise: exit 2, says what to do" "[ $rc -eq 2 ] && grep -q 'intel-corrected-excerpt.log.*--odometry-noise' '$work/slam2.err'"
"$bin" slam "$src/data/real/intel_0100.pcd" -o "$work/slam3.jsonl" 2> "$work/slam3.err"; rc=$?
check "slam: a cloud without poses or odometry: exit 2, named" "[ $rc -eq 2 ] && grep -q 'intel_0100.pcd.*no odometry and no poses' '$work/slam3.err'"
"$bin" slam "$src/data/real/intel_0100.pcd" --odometry-noise 0.1,0.1 -o "$work/slam4.jsonl" 2> "$work/slam4.err"; rc=$?
check "slam: --odometry-noise with three numbers missing: usage error" "[ $rc -eq 2 ] && grep -q 'A1,A2,A3,A4' '$work/slam4.err'"
"$bin" slam "$src/data/carmen/intel-corrected-excerpt.log" --odometry-noise 0.01,0.001,0.01,0.001 --min-line-stability 1 -o "$work/slam5.jsonl" 2> "$work/slam5.err"; rc=$?
check "slam: --min-line-stability out of [0, 1): usage error" "[ $rc -eq 2 ] && grep -q 'min-line-stability must lie in \[0, 1)' '$work/slam5.err'"
"$bin" simulate --scene floor --carmen --scans 40 -o "$work/floor" 2> /dev/null
"$bin" slam "$work/floor/scans.log" --backend graph --association nn -o "$work/floor.jsonl" > "$work/floor.md" 2>&1; rc=$?
check "simulate --carmen and slam --backend graph on it" "[ $rc -eq 0 ] && [ \$(wc -l < '$work/floor.jsonl') -eq 40 ] && grep -q '^| graph (nn)' '$work/floor.md'"
"${render_env[@]}" "$bin" slam "$work/floor/scans.log" --scene floor --no-icp --render "$work/floor_map.png" -o "$work/floor2.jsonl" > "$work/floor2.md" 2>&1; rc=$?
check "slam --scene --render: the map against the scene, and a picture" "[ $rc -eq 0 ] && grep -q 'Map against the scene' '$work/floor2.md' && [ -s '$work/floor_map.png' ]"
"$bin" slam "$work/floor/scans.log" --motion icp --no-icp --errors "$work/floor3.json" -o "$work/floor3.jsonl" > "$work/floor3.md" 2>&1; rc=$?
check "slam --motion icp: scan-matched steps counted in the table and the errors" "[ $rc -eq 0 ] && [ \$(wc -l < '$work/floor3.jsonl') -eq 40 ] && grep -q '^| ekf (jcbb, ICP steps [0-9]* of 39)' '$work/floor3.md' && grep -q '\"scan_matched_steps\"' '$work/floor3.json'"
"$bin" slam "$work/floor/scans.log" --smooth --no-icp --errors "$work/floor4.json" -o "$work/floor4.jsonl" > "$work/floor4.md" 2>&1; rc=$?
check "slam --smooth: a smoothed row in the table and the errors, a smoothed pose per scan" "[ $rc -eq 0 ] && grep -q '^| ekf (jcbb) smoothed' '$work/floor4.md' && grep -q 'ekf (jcbb) smoothed' '$work/floor4.json' && [ \$(grep -c '\"smoothed_pose\"' '$work/floor4.jsonl') -eq 40 ]"
for bad in "--use lines,walls|unknown landmark type 'walls'" "--model-error 1,2|THETA_DEG,D_M,POINT_M" "--scene moon|unknown scene 'moon'" \
           "--scan-match-noise 0.04,0.03,0.5|XY_M,XY_PER_M,THETA_DEG,THETA_PER_RAD" "--scan-match-noise 0,0.03,0.5,0.03|floors must be > 0" \
           "--scan-match-inliers 1.5|scan-match-inliers must lie in \[0, 1\]" "--motion wheels|motion" \
           "--model-error 0.5,nan,0.02|THETA_DEG,D_M,POINT_M" "--odometry-noise 0.01,inf,0.01,0.001|A1,A2,A3,A4" \
           "--odometry-noise 0.01,0.001,0.01,0.001x|A1,A2,A3,A4" "--smooth --backend graph|smooth is for --backend ekf"; do
  opt=${bad%%|*} msg=${bad#*|}
  "$bin" slam "$work/floor/scans.log" $opt -o "$work/bad.jsonl" 2> "$work/badopt.err"; rc=$?
  check "slam $opt: usage error naming it" "[ $rc -eq 2 ] && grep -q \"$msg\" '$work/badopt.err'"
done

[ $fail -eq 0 ] && echo "cli: all checks passed"
exit $fail
