#!/usr/bin/env bash
# Installs what sedonset needs to build, test and plot on Debian 12, using only
# Debian's packages. Packages that are already installed are not touched, so this
# is fast on a prepared machine. Needs root (or sudo) only when something is missing.
set -euo pipefail

packages=(
  g++ cmake make                  # toolchain
  libcli11-dev                    # command line
  libtomlplusplus-dev             # TOML config
  nlohmann-json3-dev              # summary.json
  libfmt-dev                      # formatting
  libhwy-dev                      # Highway: portable vector kernels (runtime dispatch)
  libgtest-dev                    # tests
  libbenchmark-dev                # benchmarks
  libopenmpi-dev openmpi-bin      # studies on a cluster (mpirun)
  clang-14 libclang-rt-14-dev libomp-14-dev   # the libFuzzer target (make test-fuzz)
  python3-numpy python3-matplotlib python3-ase   # plots, and the extended-XYZ reader test
  pybind11-dev python3-dev python3-pytest        # the Python module and its tests
  python3-setuptools python3-venv                # pip install . (offline, --no-build-isolation)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}" >&2
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
