#!/usr/bin/env bash
# `heart --version` names the project's version (CMakeLists.txt), the git
# commit of the sources and the installed DOLFINx, PETSc and gmsh (as their
# packages report them), and a summary.json carries the same provenance.
set -u
heart=$1 source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0 passed=0
check() { # check NAME CONDITION...
  local name=$1
  shift
  if "$@"; then passed=$((passed + 1)); else echo "FAIL $name"; failures=$((failures + 1)); fi
}

version=$(sed -n 's/^project(heart VERSION \([0-9.]*\).*/\1/p' "$source_dir/CMakeLists.txt")
commit=$(git -C "$source_dir" rev-parse HEAD 2>/dev/null || echo unknown)
dolfinx=$(pkg-config --modversion dolfinx_real)
petsc=$(pkg-config --modversion PETSc)
gmsh=$(gmsh --version 2>&1)

"$heart" --version >"$work/version.txt" 2>"$work/stderr.txt"
check "exit code 0" test $? -eq 0
echo "--- heart --version"; cat "$work/version.txt"
has_line() { grep -qx -- "$1" "$work/version.txt"; }
check "version $version" has_line "heart $version"
# (A build older than the last commit fails here: rebuild before testing.)
check "commit $commit of the sources" grep -qE -- "^commit $commit(-dirty)?$" "$work/version.txt"
check "DOLFINx $dolfinx" has_line "DOLFINx $dolfinx"
check "PETSc $petsc" has_line "PETSc $petsc"
check "gmsh $gmsh" has_line "gmsh $gmsh"
check "nothing on stderr" test ! -s "$work/stderr.txt"

# The same fields in a summary.json (the coarsest LV mesh is enough).
"$heart" mesh --set geometry.kind=lv --set mesh.size_mm=12 --out "$work/mesh" >/dev/null 2>&1
check "heart mesh ran" test -f "$work/mesh/summary.json"
/usr/bin/python3 - "$work/mesh/summary.json" "$work/version.txt" >"$work/compare.txt" <<'PY'
import json, sys
p = json.load(open(sys.argv[1])).get("provenance", {})
lines = open(sys.argv[2]).read().splitlines()
expected = dict(zip(["heart", "commit", "dolfinx", "petsc", "gmsh"],
                    [line.split(" ", 1)[1] for line in lines]))
for key, value in expected.items():
    print("ok" if p.get(key) == value else f"FAIL summary provenance {key}: {p.get(key)} != {value}")
PY
while read -r line; do
  if [[ $line == ok ]]; then passed=$((passed + 1)); else echo "$line"; failures=$((failures + 1)); fi
done <"$work/compare.txt"

echo "$passed passed, $failures failed"
[[ $failures -eq 0 ]]
