#!/usr/bin/env bash
# Installs every Debian package that the build, the data fetch, the tests and the benchmark need.
# Idempotent; run as root (or with sudo available) on Debian 12.
set -euo pipefail
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi
PKGS=(
  cmake pkg-config g++ make git ca-certificates
  libgeographiclib-dev libglfw3-dev libglm-dev
  libopenimageio-dev libopencolorio-dev libepoxy-dev
  libegl-dev libegl1-mesa-dev libgl1-mesa-dri libgles-dev
  libgdal-dev gdal-bin
  libgtest-dev googletest
  xvfb xauth time file
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
command -v npm >/dev/null 2>&1 || missing+=(npm)
if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all packages present"
fi
