#!/usr/bin/env bash
# Compiles every UFL file in forms/ with FFCx into the given folder (default
# build/forms), as the build does: to inspect the generated kernels by hand.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-$root/build/forms}
mkdir -p "$out"
for form in "$root"/forms/*.py; do
  /usr/bin/python3 -m ffcx "$form" -o "$out"
  echo "$form -> $out/$(basename "${form%.py}").{c,h}"
done
