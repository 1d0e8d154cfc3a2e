#!/usr/bin/env bash
# The whole test suite: set-up, build, then CTest (serial and mpirun -np 2).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$root/scripts/setup.sh"
cd "$BUILD_DIR"
ctest --output-on-failure -j 2 "$@"
