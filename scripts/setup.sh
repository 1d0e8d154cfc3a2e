#!/usr/bin/env bash
# Installs what a fresh Debian 12 machine lacks (as root, idempotent: a few
# seconds when everything is there), then configures and builds in build/.
# Sourced by run.sh and test.sh; BUILD_DIR overrides the build folder.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
packages=(build-essential cmake ninja-build pkg-config git
  libdolfinx-dev python3-dolfinx python3-ffcx python3-ufl python3-basix
  libbasix-dev petsc-dev libopenmpi-dev openmpi-bin gmsh libgmsh-dev
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libspdlog-dev libfmt-dev
  libpugixml-dev libgtest-dev python3-matplotlib python3-h5py python3-numpy time
  libopenblas0-pthread
  libinsighttoolkit5-dev # the images: DICOM, NIfTI, segmentation
  paraview python3-paraview xvfb xauth) # pvbatch under a virtual X server: tests, pictures
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" \
    || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
# OpenBLAS (one thread per MPI rank) instead of the reference BLAS, with
# the kernels for this CPU.
export OPENBLAS_NUM_THREADS=1
core=$(bash "$root/scripts/openblas_core.sh")
[[ -z $core ]] || export OPENBLAS_CORETYPE=$core
# mpirun as root (CI and these machines run as root).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1

BUILD_DIR=${BUILD_DIR:-$root/build}
# Ninja for a new build folder (it compiles a library's files while the one
# it links to is still building); an existing folder keeps its generator.
generator=()
[[ -f $BUILD_DIR/CMakeCache.txt ]] || generator=(-G Ninja)
cmake -S "$root" -B "$BUILD_DIR" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release --log-level=WARNING
cmake --build "$BUILD_DIR" -j "$(nproc)"
