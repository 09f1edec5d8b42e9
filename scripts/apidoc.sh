#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# API reference from the headers (Doxygen; installed with apt-get when missing).
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v doxygen > /dev/null; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends doxygen > /dev/null
fi
mkdir -p out/api
doxygen Doxyfile
echo "scanfeat: API reference in out/api/html/index.html ($(wc -l < out/api/warnings.txt) warnings in out/api/warnings.txt)"
