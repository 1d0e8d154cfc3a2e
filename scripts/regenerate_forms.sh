#!/usr/bin/env bash
# Compiles every UFL file in forms/ with FFCx into the given folder (default
# build/forms), as the build does: a form with a displacement degree (a line
# "DEGREE = 1") once per degree as NAME_p1 and NAME_p2, and with a formulation
# (a line FORMULATION = "displacement") also as Taylor-Hood, NAME_th, and as
# stabilised P1/P1, NAME_ps; the others as NAME;
# material_points.py is a module the forms import, not a form. To inspect the
# generated kernels by hand.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-$root/build/forms}
mkdir -p "$out"
for form in "$root"/forms/*.py; do
  name=$(basename "${form%.py}")
  [ "$name" = material_points ] && continue
  if grep -q "^DEGREE = 1\b" "$form"; then
    for degree in 1 2; do
      sed "s/^DEGREE = 1\b/DEGREE = $degree/" "$form" > "$out/${name}_p$degree.py"
      PYTHONPATH="$root/forms" /usr/bin/python3 -m ffcx "$out/${name}_p$degree.py" -o "$out"
      echo "$form -> $out/${name}_p$degree.{c,h}"
    done
    if grep -q '^FORMULATION = "displacement"' "$form"; then
      for variant in "th 2 taylor-hood" "ps 1 p1p1-stabilised"; do
        read -r suffix degree formulation <<<"$variant"
        sed -e "s/^DEGREE = 1\b/DEGREE = $degree/" \
            -e "s/^FORMULATION = \"displacement\"/FORMULATION = \"$formulation\"/" \
            "$form" > "$out/${name}_$suffix.py"
        PYTHONPATH="$root/forms" /usr/bin/python3 -m ffcx "$out/${name}_$suffix.py" -o "$out"
        echo "$form -> $out/${name}_$suffix.{c,h}"
      done
    fi
  else
    PYTHONPATH="$root/forms" /usr/bin/python3 -m ffcx "$form" -o "$out"
    echo "$form -> $out/$name.{c,h}"
  fi
done
