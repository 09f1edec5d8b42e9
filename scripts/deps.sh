#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Install the Debian packages scanfeat needs, if any is missing (Debian bookworm).
set -euo pipefail
pkgs=(build-essential cmake pkg-config
      libpcl-dev libeigen3-dev libflann-dev libvtk9-dev
      libgtest-dev libgmock-dev libbenchmark-dev
      libcli11-dev nlohmann-json3-dev libyaml-cpp-dev
      libbz2-dev liblz4-dev libzstd-dev libsqlite3-dev zlib1g-dev libceres-dev
      xvfb xauth libgl1-mesa-dri libx11-dev fonts-dejavu-core time
      python3-jsonschema
      python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib python3-distributed
      chromium)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "scanfeat: installing ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
