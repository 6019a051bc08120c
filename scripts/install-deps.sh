#!/usr/bin/env bash
# Installs the Debian 12 packages roughvib needs, in two sets:
#   scripts/install-deps.sh run    building `roughvib` and running it (scripts/roughvib)
#   scripts/install-deps.sh test   everything: the run set plus what the tests, benchmarks,
#                                  fuzzing, the report's browser test and MPI sweeps need
#                                  (scripts/test.sh; the default)
# Idempotent: re-running it installs nothing new. Run as root (or with sudo). README
# "Dependencies" says why each package is here; "Quick start" gives each set's size and time.
set -euo pipefail
set_name="${1:-test}"

run_packages=(
  # toolchain
  cmake g++ make ninja-build pkg-config  # ninja: the faster build (scripts/build.sh)
  # libraries found by find_package / pkg-config (see README "Dependencies")
  libeigen3-dev      # dense linear algebra: LCP matrices, covariance
  libfftw3-dev       # spectra
  libceres-dev       # nonlinear least squares for fits
  libhdf5-dev        # native record / results storage
  libcli11-dev       # command line parsing
  nlohmann-json3-dev # JSON input/output
  libmatio-dev       # MATLAB .mat v4/v5/v7.3 import (io/formats/mat.cpp)
  libsndfile1-dev    # WAV/RIFX/RF64 and other audio containers (io/formats/wav.cpp)
  zlib1g-dev         # MDF4 ##DZ deflate blocks, record chunk deflate, analyze cache keys
)
test_packages=(
  git                # provenance (git describe) in the test build's outputs
  libgtest-dev libgmock-dev  # unit tests
  clang-format       # the repository's .clang-format, checked by ctest (repo.format)
  libbenchmark-dev   # benchmarks under bench/
  # test oracles
  python3 python3-numpy python3-scipy python3-jsonschema
  python3-h5py hdf5-tools  # record files read without roughvib (tests/io/cli_io_test.py)
  # libFuzzer targets of the readers (tests/io/fuzz/, scripts/fuzz.sh)
  clang libclang-rt-14-dev
  python3-lmfit      # peer of `roughvib fit` in bench/fit_vs_lmfit.py
  # peer for the LCP benchmark (bench/lcp_bench.cpp, bench/lcp_compare.py)
  libsiconos-numerics-dev python3-siconos
  # `roughvib sweep` under mpirun: grid points spread over ranks (src/cli/sweep.cpp)
  libopenmpi-dev openmpi-bin
  chromium           # headless rendering test of report.html (tests/campaign/campaign_test.py)
)

case "$set_name" in
  run) packages=("${run_packages[@]}") ;;
  test) packages=("${run_packages[@]}" "${test_packages[@]}") ;;
  *) echo "usage: $0 [run|test]" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps ($set_name): all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps ($set_name): installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps ($set_name): done"
