# Sourced by the device_*.sh scripts on the GPU device: OpenGL through glvnd/EGL with the NVIDIA
# driver, the carried shared libraries, and the real stores unpacked once into $D.
for f in .gl/*.deb; do dpkg -x "$f" /; done
ldconfig
nv=/usr/local/nvidia/share/glvnd/egl_vendor.d/10_nvidia.json
[ -f "$nv" ] && export __EGL_VENDOR_LIBRARY_FILENAMES=$nv
D=/tmp/tc
mkdir -p "$D/test-stores" "$D/stores" "$D/lib" "$OUT"
# Every library the device binary links beyond glibc and libstdc++ (PROJ's, zstd's, ...), as a
# fallback behind .device/lib for whatever the device lacks.
[ -f .device/stores/libs.tar.zst ] && [ ! -f "$D/lib/.done" ] &&
  .device/bin/zstd -d -q -c .device/stores/libs.tar.zst | tar xf - -C "$D/lib" && touch "$D/lib/.done"
export LD_LIBRARY_PATH=$PWD/.device/lib:$D/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
unpack_stores() {
  [ -d "$D/test-stores/etopo5.tcs" ] || .device/bin/zstd -d -q --long=27 -c .device/stores/test-stores.tar.zst | tar xf - -C "$D/test-stores"
  [ -d "$D/stores/olinda.tcs" ] || [ ! -f .device/stores/stores.tar.zst ] ||
    .device/bin/zstd -d -q --long=27 -c .device/stores/stores.tar.zst | tar xf - -C "$D/stores"
}
