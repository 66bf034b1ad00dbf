#!/bin/sh
# Configures and builds the QEMU images next to a host build:
#   SOURCE_DIR HOST_BUILD_DIR TEST.json [Q31_TEST.json]
# Same options as the mps2-an386 preset (which is this with HOST_BUILD_DIR = SOURCE_DIR/build).
set -eu
source_dir=$1
host_build=$2
test_file=$3
q31_test_file=${4:-$source_dir/examples/tests/thesis-worst-case-5hz-q31.json}
if [ ! -x "$host_build/bin/rths" ]; then
  echo "build_target_image: $host_build/bin/rths is missing: build the host first (cmake --build $host_build)" >&2
  exit 1
fi
cmake -S "$source_dir" -B "$host_build/mps2-an386" -G Ninja \
      -DCMAKE_TOOLCHAIN_FILE="$source_dir/bsp/mps2-an386/arm-none-eabi.cmake" \
      -DCMAKE_BUILD_TYPE=Release -DRTHS_HOST_BIN_DIR="$host_build/bin" \
      -DRTHS_TARGET_TEST_FILE="$test_file" -DRTHS_TARGET_Q31_TEST_FILE="$q31_test_file" >/dev/null
cmake --build "$host_build/mps2-an386"
