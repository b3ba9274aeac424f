#!/usr/bin/env bash
# Installs the Debian 12 packages mesowall needs (as root), only if something is missing.
set -euo pipefail
# python3-vtk9: the tests load every VTK file with VTK's own readers and the pipeline renders the
# walls (off-screen under xvfb-run: xvfb, xauth); chromium: a test loads report.html headless.
pkgs=(build-essential cmake lld libdeal.ii-dev libeigen3-dev libgtest-dev googletest libbenchmark-dev
      nlohmann-json3-dev
      python3-matplotlib python3-numpy python3-vtk9 xvfb xauth chromium)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all packages present"
fi
