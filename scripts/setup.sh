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
  libgdal-dev gdal-bin libproj-dev proj-data libzstd-dev liblerc-dev zlib1g-dev
  libgtest-dev googletest
  libimgui-dev libcli11-dev nlohmann-json3-dev
  xvfb xauth time file ffmpeg
  clang libclang-rt-14-dev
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

# Dear ImGui's GLFW and OpenGL 3 backends ship in libimgui-dev only as documentation examples,
# which minimal images drop (dpkg path-exclude for /usr/share/doc): keep a copy from the .deb
# itself in .deps/imgui-backends/ (git-ignored) where CMake looks for them.
B=/usr/share/doc/libimgui-dev/examples/backends
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ ! -f "$B/imgui_impl_glfw.cpp" ] && [ ! -f "$ROOT/.deps/imgui-backends/imgui_impl_glfw.cpp" ]; then
  t="$(mktemp -d)"
  (cd "$t" && apt-get download -q libimgui-dev >/dev/null 2>&1) || { echo "setup: cannot download libimgui-dev" >&2; exit 1; }
  dpkg-deb -x "$t"/libimgui-dev_*.deb "$t/x"
  mkdir -p "$ROOT/.deps/imgui-backends"
  cp "$t/x$B/imgui_impl_glfw.cpp" "$t/x$B/imgui_impl_opengl3.cpp" "$ROOT/.deps/imgui-backends/"
  rm -rf "$t"
  echo "setup: Dear ImGui backends copied to .deps/imgui-backends/"
fi
