#!/usr/bin/env bash
# Installs what thicken needs from Debian's packages. Idempotent: installs only what is missing.
# Works as root, or through sudo.
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config
  libsundials-dev libeigen3-dev libnanoflann-dev
  libtomlplusplus-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libbenchmark-dev
  clang libclang-rt-14-dev
  pybind11-dev python3-dev python3-numpy python3-pytest
)
# clang and its runtime (libFuzzer, clang's sanitizers) build the fuzz targets of scripts/fuzz.sh;
# g++ brings the sanitizer runtimes of scripts/sanitize.sh itself. pybind11 builds the Python
# module (python/), numpy is its arrays and pytest its tests.
# Plotting scripts in tools/ use Debian's matplotlib and scipy (run with /usr/bin/python3); the
# test suite runs them. THICKEN_WITHOUT_PLOTS=1 leaves them out (their test is then skipped).
if [[ "${THICKEN_WITHOUT_PLOTS:-0}" != 1 ]]; then packages+=(python3-matplotlib python3-scipy); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [[ ${#missing[@]} -eq 0 ]]; then
  echo "setup: all dependencies are installed"
  exit 0
fi

sudo=""
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "setup: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
echo "setup: installing ${missing[*]}"
# libsundials-dev pulls in PETSc, hypre and MPI development packages: a few hundred packages.
$sudo apt-get update -q
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
