#!/usr/bin/env bash
# Installs every Debian 12 package that the build, the main job and the tests need.
# Idempotent: packages already installed are left as they are; run as root (or with sudo).
set -euo pipefail

# One list, one place: add a package here, with the reason in docs/packages.md.
PACKAGES="cmake ninja-build g++ make git libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev nlohmann-json3-dev gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib binutils-arm-none-eabi qemu-system-arm gdb-multiarch user-mode-linux can-utils kmod iproute2 gnuplot-nox clang libclang-rt-14-dev python3 libcpp-httplib-dev chromium libcli11-dev libslicot-dev g++-aarch64-linux-gnu graphviz"

# The dashboard's page and browser tests need Node.js and npm; a machine that has them (from
# Debian or elsewhere) keeps its own, one without gets Debian's.
if ! command -v node >/dev/null 2>&1; then PACKAGES="$PACKAGES nodejs"; fi
if ! command -v npm >/dev/null 2>&1; then PACKAGES="$PACKAGES npm"; fi

# The dashboard's npm packages (uplot for the page, puppeteer-core for its browser tests), exactly
# as host-tools/dashboard/package-lock.json says; again only when they are not there yet.
install_npm_packages() {
  local folder
  folder="$(cd "$(dirname "$0")" && pwd)/dashboard"
  if [ -f "$folder/node_modules/.package-lock.json" ] &&
     [ "$folder/node_modules/.package-lock.json" -nt "$folder/package-lock.json" ]; then
    echo "setup-debian: npm packages present"
    return
  fi
  echo "setup-debian: npm ci in $folder"
  (cd "$folder" && npm ci --no-audit --no-fund)
}

missing=""
for package in $PACKAGES; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $package"
  fi
done

if [ -z "$missing" ]; then
  echo "setup-debian: all packages present"
  install_npm_packages
  exit 0
fi

SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
echo "setup-debian: installing:$missing"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q $missing
install_npm_packages
