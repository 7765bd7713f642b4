#!/usr/bin/env bash
# Installs every build and test dependency from Debian 12 packages.
# Idempotent and non-interactive: packages already present are skipped.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libmrpt-poses-dev libmrpt-maps-dev libmrpt-obs-dev libmrpt-bayes-dev
  libmrpt-config-dev libmrpt-slam-dev libmrpt-io-dev libmrpt-system-dev
  libmrpt-graphslam-dev
  libeigen3-dev libpcl-dev libopencv-dev liboctomap-dev
  libgtest-dev libzip-dev zlib1g-dev libdeflate-dev
  libtbb-dev
)
# Optional extras: the MRPT baseline for benchmarks (--with-baseline) and
# clang for the fuzz targets (--with-fuzz).
for arg in "$@"; do
  case "$arg" in
    --with-baseline) packages+=(mrpt-apps mrpt-common time bc) ;;
    --with-fuzz) packages+=(clang libclang-rt-14-dev) ;;
    *) echo "setup.sh: unknown option '$arg'" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup.sh: all ${#packages[@]} packages already installed"
  exit 0
fi
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
echo "setup.sh: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
