#!/usr/bin/env bash
# Bad input to the command line: each case must exit non-zero with a message
# naming the key or file, and leave no result in --out. A failed run must not
# destroy the results of an earlier one.
set -u
heart=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0 passed=0

# expect_error NAME PATTERN ARGS...: exit code 2, PATTERN on stderr, no result files.
expect_error() {
  local name=$1 pattern=$2
  shift 2
  local out="$work/$name"
  "$heart" "$@" --out "$out" >"$work/$name.stdout" 2>"$work/$name.stderr"
  local code=$?
  local leftovers
  leftovers=$(find "$out" -mindepth 1 2>/dev/null | wc -l)
  if [[ $code -ne 2 ]] || ! grep -q -- "$pattern" "$work/$name.stderr" || [[ $leftovers -ne 0 ]]; then
    echo "FAIL $name: exit $code, files left $leftovers, stderr: $(cat "$work/$name.stderr")"
    failures=$((failures + 1))
  else
    passed=$((passed + 1))
  fi
}

printf '[geometry]\nendo_short_mm = -25.0\n' >"$work/negative.toml"
printf '[geometry]\nkind = "lv"\nendo_short_mm = 40.0\n' >"$work/inverted.toml"
printf '[geometry]\nendo_short_mm = 25.0\n[mesh]\nsiz_mm = 3.0\n' >"$work/unknown.toml"
printf '[geometry\nkind = "lv"\n' >"$work/corrupt.toml"
printf '[geometry]\nkind = "lv"\n' >"$work/unreadable.toml"
chmod 000 "$work/unreadable.toml"

expect_error negative_radius "geometry.endo_short_mm" mesh --config "$work/negative.toml"
expect_error negative_radius_set "geometry.epi_long_mm" mesh --set geometry.epi_long_mm=-1
expect_error endo_outside_epi "epi_short_mm" mesh --config "$work/inverted.toml"
expect_error unknown_key_file "mesh.siz_mm" mesh --config "$work/unknown.toml"
expect_error unknown_key_set "fibres.endo_dge" mesh --set fibres.endo_dge=60
expect_error missing_config "does not exist" mesh --config "$work/absent.toml"
expect_error corrupt_config "not valid TOML" mesh --config "$work/corrupt.toml"
expect_error malformed_set "malformed" mesh --set geometry.kind
expect_error wrong_type "must be a number" mesh --set mesh.size_mm=fine
expect_error wrong_choice "biv, lv" mesh --set geometry.kind=atrium
if [[ $(id -u) -ne 0 ]]; then # root reads any file
  expect_error unreadable_config "unreadable.toml" mesh --config "$work/unreadable.toml"
fi

# An earlier result survives a failed run.
mkdir -p "$work/kept"
echo '{"earlier": true}' >"$work/kept/summary.json"
"$heart" mesh --set geometry.base_z_mm=99 --out "$work/kept" >/dev/null 2>&1
if [[ $? -ne 2 || $(cat "$work/kept/summary.json") != '{"earlier": true}' || $(ls -A "$work/kept" | wc -l) -ne 1 ]]; then
  echo "FAIL earlier result was touched by a failed run"
  failures=$((failures + 1))
else
  passed=$((passed + 1))
fi

# config --check accepts the documented dump and rejects a bad file.
"$heart" config >"$work/all.toml" && "$heart" config --check "$work/all.toml" >/dev/null \
  && ! "$heart" config --check "$work/unknown.toml" >/dev/null 2>&1 \
  && passed=$((passed + 1)) || { echo "FAIL config --check"; failures=$((failures + 1)); }

echo "$passed passed, $failures failed"
[[ $failures -eq 0 ]]
