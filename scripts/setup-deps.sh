#!/usr/bin/env bash
# Installs the Debian packages rocket6 needs, when any is missing (apt-get; needs root or sudo).
# Prints what it installs; does nothing when everything is there.
set -euo pipefail

packages=(
  cmake make g++            # build
  libeigen3-dev             # linear algebra (fixed-size types in the hot path)
  libyaml-cpp-dev           # scenario files
  libcli11-dev              # command line
  libfmt-dev                # formatting
  nlohmann-json3-dev        # summary.json
  libgtest-dev              # unit tests
  libbenchmark-dev          # benchmarks
  libpugixml-dev            # DAVE-ML (AIAA S-119) model files: XML
  libnlopt-dev              # the optimised ascent (NLopt, sim/ascent_design.hpp)
  libopenmpi-dev openmpi-bin  # rocket6-mpi: campaigns on MPI ranks (docs/cluster.md)
  python3-matplotlib        # plots (run with /usr/bin/python3)
  python3-pil               # the plot tests read the PNG files' text entries
  pybind11-dev python3-pybind11  # the Python module rocket6 (python/)
  python3-dev python3-numpy python3-pandas python3-pytest  # its arrays, tables and tests
  python3-venv python3-pip python3-setuptools python3-wheel  # pip install . (offline)
  clang libclang-rt-14-dev  # fuzzing: libFuzzer with ASan and UBSan (scripts/fuzz.sh)
)

missing=()
for p in "${packages[@]}"; do
  [[ "$p" == \#* ]] && continue
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} Debian packages present"
  exit 0
fi

echo "setup: installing missing Debian packages: ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
