#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Checks of the source layout (run by ctest as source_layout):
#  - modules include only modules below them, so that there is no include cycle; the order is
#      core < preprocessing, segmentation < features < fitting < landmarks
#        < io, simulation, visualization, slam < evaluation
#    (core: include/scanfeat/*.h, include/scanfeat/impl/, src/core/);
#  - every source file carries an SPDX licence identifier;
#  - no function (defined at namespace scope) is 150 lines or longer.
set -uo pipefail
cd "$(dirname "$0")/.."
declare -A rank=([core]=0 [preprocessing]=1 [segmentation]=1 [features]=2 [fitting]=3 [landmarks]=4
                 [io]=5 [simulation]=5 [visualization]=5 [slam]=5 [evaluation]=6)
module_of_file() {  # the module a source or header file belongs to
  case "$1" in
    include/scanfeat/impl/*) echo core ;;
    include/scanfeat/*/*) local m=${1#include/scanfeat/}; echo "${m%%/*}" ;;
    include/scanfeat/*) echo core ;;
    src/*/*) local m=${1#src/}; echo "${m%%/*}" ;;
  esac
}
module_of_include() {  # the module of an #include "scanfeat/..." path
  local p=${1#scanfeat/}
  case "$p" in
    impl/*) echo core ;;
    */*) echo "${p%%/*}" ;;
    *) echo core ;;
  esac
}
fail=0
files=$(git ls-files --cached --others --exclude-standard 'include/scanfeat/*' 'src/*' | grep -E '\.(h|hpp|cpp)$')
for f in $files; do
  m=$(module_of_file "$f")
  if [ -z "${rank[$m]+x}" ]; then echo "FAILED: $f: module '$m' is not in the layer order"; fail=1; continue; fi
  while IFS= read -r inc; do
    [ -z "$inc" ] && continue
    d=$(module_of_include "$inc")
    [ "$d" = "$m" ] && continue
    if [ -z "${rank[$d]+x}" ]; then echo "FAILED: $f includes $inc of unknown module '$d'"; fail=1; continue; fi
    if [ "${rank[$d]}" -ge "${rank[$m]}" ]; then
      echo "FAILED: $f ($m) includes $inc ($d), which is not below it"
      fail=1
    fi
  done < <(grep -oE '^#include "scanfeat/[^"]+"' "$f" | sed 's/#include "//; s/"$//')
done
missing=$(git ls-files --cached --others --exclude-standard | grep -E '\.(cpp|h|hpp|sh|py|pyi|cmake|in)$|CMakeLists.txt$|^\.ci/run$' | grep -v '^fuzz/corpus/' |
          while read -r f; do grep -q 'SPDX-License-Identifier: BSD-3-Clause' "$f" || echo "$f"; done)
if [ -n "$missing" ]; then echo "FAILED: no SPDX licence identifier in:"; echo "$missing"; fail=1; fi
# A definition at namespace scope runs from the line at column 0 that begins it (through a
# signature over several lines) to its closing brace at column 0.
long=$(git ls-files --cached --others --exclude-standard 'include/*' 'src/*' 'apps/*' | grep -E '\.(h|hpp|cpp)$' |
       xargs awk '
         FNR == 1 { cand = 0; start = 0 }
         /^[A-Za-z]/ && !/^(namespace|struct|class|template|enum|using|typedef|extern|static_assert|union)[ ({<]/ &&
           !cand && !start { cand = FNR; name = $0 }
         cand && !start && /\{ *$/ { start = cand }
         cand && !start && /; *$/ { cand = 0 }
         /^}/ { if (start && FNR - start + 1 >= 150)
                  printf "%s:%d: %d lines: %s\n", FILENAME, start, FNR - start + 1, substr(name, 1, 80)
                start = 0; cand = 0 }')
if [ -n "$long" ]; then echo "FAILED: functions of 150 lines or more:"; echo "$long"; fail=1; fi
n=$(echo "$files" | wc -l)
[ $fail -eq 0 ] && echo "layout: $n files follow the module order, every source file has its SPDX identifier, no function of 150 lines or more"
exit $fail
