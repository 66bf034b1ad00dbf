#!/usr/bin/env bash
# Installs every Debian 12 package that the build, the main job and the tests need.
# Idempotent: packages already installed are left as they are; run as root (or with sudo).
set -euo pipefail

# One list, one place: add a package here, with the reason in docs/packages.md.
PACKAGES="cmake ninja-build g++ make git libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev nlohmann-json3-dev gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib binutils-arm-none-eabi qemu-system-arm gdb-multiarch user-mode-linux can-utils kmod iproute2 gnuplot-nox clang libclang-rt-14-dev python3 libcli11-dev libslicot-dev"

missing=""
for package in $PACKAGES; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $package"
  fi
done

if [ -z "$missing" ]; then
  echo "setup-debian: all packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
echo "setup-debian: installing:$missing"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q $missing
