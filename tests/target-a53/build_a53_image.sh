#!/bin/sh
# Configures and builds the Cortex-A53 image next to a host build (the qemu-virt-a53 preset is
# this with HOST_BUILD_DIR = SOURCE_DIR/build):   SOURCE_DIR HOST_BUILD_DIR
set -eu
source_dir=$1
host_build=$2
if [ ! -x "$host_build/bin/rths" ]; then
  echo "build_a53_image: $host_build/bin/rths is missing: build the host first" >&2
  exit 1
fi
if ! command -v aarch64-linux-gnu-g++ > /dev/null; then
  echo "build_a53_image: aarch64-linux-gnu-g++ not found: install g++-aarch64-linux-gnu (host-tools/setup-debian.sh)" >&2
  exit 1
fi
# No ccache: as for the Cortex-M images (it would be harmless here, but keeps one rule).
CCACHE_DISABLE=1 cmake -S "$source_dir" -B "$host_build/qemu-virt-a53" -G Ninja \
      -DCMAKE_TOOLCHAIN_FILE="$source_dir/bsp/qemu-virt-a53/aarch64-none.cmake" \
      -DCMAKE_BUILD_TYPE=Release -DRTHS_HOST_BIN_DIR="$host_build/bin" >/dev/null
CCACHE_DISABLE=1 cmake --build "$host_build/qemu-virt-a53"
