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
  libtbb-dev nlohmann-json3-dev libcli11-dev
  librosbag-storage-dev libsensor-msgs-dev libnav-msgs-dev libtf2-msgs-dev
  libclass-loader-dev libament-index-cpp-dev
  libsqlite3-dev libfastcdr-dev
  python3-numpy
)
# Optional extras: the MRPT baseline for benchmarks (--with-baseline), clang
# for the fuzz targets (--with-fuzz), and Foxglove's MCAP reader for
# tools/mcap2db3 (--with-mcap; PyPI, as no C++ MCAP reader is packaged for Debian 12).
with_mcap=0
for arg in "$@"; do
  case "$arg" in
    --with-baseline) packages+=(mrpt-apps mrpt-common time bc) ;;
    --with-fuzz) packages+=(clang libclang-rt-14-dev) ;;
    --with-mcap) with_mcap=1 ;;
    *) echo "setup.sh: unknown option '$arg'" >&2; exit 2 ;;
  esac
done
! python3 -m pip --version >/dev/null 2>&1 && packages+=(python3-pip)

# The python3 on PATH may not be Debian's (pyenv, a venv): it gets the modules from PyPI
# when it cannot import them. numpy: the simulator's test and bench_slam's map check.
# mcap (not fatal: without it only tools/mcap2db3 and its test, which then skips, are missing).
pip_install() {  # module, pinned requirement, what fails without it
  python3 -c "import $1" 2>/dev/null && return 0
  echo "setup.sh: installing the Python package $2 (PyPI) for $(command -v python3)"
  python3 -m pip install --quiet "$2" 2>/dev/null ||
    python3 -m pip install --quiet --break-system-packages "$2" ||
    echo "setup.sh: warning: could not install the Python package $2; $3" >&2
}
install_python_modules() {
  pip_install numpy "numpy==1.24.2" "the simulator test and tools/bench_slam will fail"
  [ "$with_mcap" = 1 ] && pip_install mcap "mcap==1.6.0" "tools/mcap2db3 will not run"
  return 0
}

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup.sh: all ${#packages[@]} packages already installed"
  install_python_modules
  exit 0
fi
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
echo "setup.sh: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
install_python_modules
