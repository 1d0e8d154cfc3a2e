#!/usr/bin/env bash
# Bad input to the command line: each case must exit non-zero with a message
# naming the key or file, and leave no result in --out. A failed run must not
# destroy the results of an earlier one.
set -u
heart=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0 passed=0

# expect_error NAME CODE PATTERN ARGS...: exit code CODE (2 bad input, 1 a
# computation that failed), PATTERN on stderr, no result files.
expect_error() {
  local name=$1 expected=$2 pattern=$3
  shift 3
  local out="$work/$name"
  "$heart" "$@" --out "$out" >"$work/$name.stdout" 2>"$work/$name.stderr"
  local code=$?
  local leftovers
  leftovers=$(find "$out" -mindepth 1 2>/dev/null | wc -l)
  if [[ $code -ne $expected ]] || ! grep -q -- "$pattern" "$work/$name.stderr" || [[ $leftovers -ne 0 ]]; then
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

expect_error negative_radius 2 "geometry.endo_short_mm" mesh --config "$work/negative.toml"
expect_error negative_radius_set 2 "geometry.epi_long_mm" mesh --set geometry.epi_long_mm=-1
expect_error endo_outside_epi 2 "epi_short_mm" mesh --config "$work/inverted.toml"
expect_error unknown_key_file 2 "mesh.siz_mm" mesh --config "$work/unknown.toml"
expect_error unknown_key_set 2 "fibres.endo_dge" mesh --set fibres.endo_dge=60
expect_error missing_config 2 "does not exist" mesh --config "$work/absent.toml"
expect_error corrupt_config 2 "not valid TOML" mesh --config "$work/corrupt.toml"
expect_error malformed_set 2 "malformed" mesh --set geometry.kind
expect_error wrong_type 2 "must be a number" mesh --set mesh.size_mm=fine
expect_error wrong_choice 2 "biv, lv" mesh --set geometry.kind=atrium
expect_error negative_base_normal_spring 2 "boundary.base_normal_spring_kpa_per_mm" simulate \
  --set boundary.base=robin --set boundary.base_normal_spring_kpa_per_mm=-1
expect_error negative_base_normal_damping 2 "boundary.base_normal_damping_kpa_s_per_mm" simulate \
  --set boundary.base_normal_damping_kpa_s_per_mm=-0.1
expect_error unknown_base_condition 2 "fixed, sliding, robin" simulate --set boundary.base=clamped
expect_error negative_constant 2 "material.c1_kpa" inflate --set material.c1_kpa=-1
expect_error unknown_formulation 2 "displacement, taylor-hood" inflate --set mechanics.formulation=mini
expect_error unknown_time_scheme 2 "backward-euler, two-step" simulate --set time.scheme=generalized-alpha
expect_error rho_inf_above_one 2 "time.rho_inf" simulate --set time.rho_inf=1.5
expect_error negative_rho_inf 2 "time.rho_inf" simulate --set time.rho_inf=-0.1
expect_error taylor_hood_of_degree_1 2 "needs mechanics.degree = 2" inflate \
  --set mechanics.formulation=taylor-hood
expect_error incompressible_without_pressure 2 "needs a pressure unknown" inflate \
  --set mechanics.formulation=displacement --set material.incompressible=true
expect_error mooney_rivlin_without_shear 2 "material.c1_kpa + material.c2_kpa > 0" inflate \
  --set material.c1_kpa=0 --set material.c2_kpa=0
expect_error guccione_without_shear 2 "material.guccione_bt > 0" inflate \
  --set material.law=guccione --set material.guccione_bt=0
# An iterative solver that does not converge (held to 3 iterations) names
# its reason.
PETSC_OPTIONS="-beat_ksp_max_it 3" expect_error beat_gmres_diverges 1 "DIVERGED_ITS" simulate \
  --set geometry.kind=lv --set mesh.size_mm=9 --set mechanics.formulation=p1p1-stabilised \
  --set solver.linear=gamg --set time.max_halvings=0
expect_error stabilised_beat_of_degree_2 2 "needs mechanics.degree = 1" simulate \
  --set geometry.kind=lv --set mesh.size_mm=9 --set mechanics.formulation=p1p1-stabilised \
  --set mechanics.degree=2
expect_error non_finite_pressure 2 "'load.lv_pressure_kpa' is nan; it must be a finite number" \
  inflate --set load.lv_pressure_kpa=nan
expect_error non_finite_constant 2 "'material.c1_kpa' is inf; it must be a finite number" \
  inflate --set material.c1_kpa=inf
expect_error non_finite_list_entry 2 "'estimation.initial_kpa' has the entry -inf" \
  estimate --set "estimation.initial_kpa=[51, -inf]"
printf '[load]\nrv_pressure_kpa = nan\n' >"$work/nan.toml"
expect_error non_finite_in_file 2 "load.rv_pressure_kpa' is nan" inflate --config "$work/nan.toml"
expect_error unknown_subcommand 2 \
  "unknown subcommand 'frobnicate'; the subcommands are: config, mesh, inflate, simulate, observe, estimate, fit, image" \
  frobnicate
expect_error missing_mesh 2 "mesh file '$work/absent.xdmf' does not exist" inflate --mesh "$work/absent.xdmf"
expect_error mesh_is_dev_null 2 "'/dev/null' is not a regular file; expected the mesh.xdmf" \
  inflate --mesh /dev/null
expect_error mesh_is_a_directory 2 "'$work' is a directory" inflate --mesh "$work"
: >"$work/empty.xdmf"
expect_error mesh_is_empty 2 "empty.xdmf' is empty" inflate --mesh "$work/empty.xdmf"
expect_error mesh_is_not_xml 2 "corrupt.toml' is not XML" inflate --mesh "$work/corrupt.toml"
printf '<?xml version="1.0"?>\n<Xdmf Version="3.0">\n<Domain>\n' >"$work/truncated.xdmf"
expect_error mesh_is_truncated_xml 2 "truncated.xdmf' is not XML" inflate --mesh "$work/truncated.xdmf"
printf '<?xml version="1.0"?>\n<svg/>\n' >"$work/picture.xdmf"
expect_error mesh_is_not_xdmf 2 "picture.xdmf' is not an XDMF file" inflate --mesh "$work/picture.xdmf"
printf '<Xdmf Version="3.0"><Domain><Grid Name="mesh"/><Grid Name="boundary"/></Domain></Xdmf>\n' \
  >"$work/foreign.xdmf"
expect_error mesh_is_not_of_heart_mesh 2 "foreign.xdmf' is an XDMF file without the grid 'segment'" \
  inflate --mesh "$work/foreign.xdmf"
"$heart" mesh --set geometry.kind=lv --set mesh.size_mm=12 --out "$work/mesh12" >/dev/null 2>&1
cp "$work/mesh12/mesh.xdmf" "$work/without_h5.xdmf"
expect_error mesh_without_its_h5 2 "without_h5.h5 does not exist" inflate --mesh "$work/without_h5.xdmf"
coarse=(--set geometry.kind=lv --set mesh.size_mm=9)
printf 'x_mm,y_mm,z_mm,t_ms\n1,2,abc,4\n' >"$work/times.csv"
printf 't,u\n0,1\n0.8,1\n' >"$work/input.csv"
printf 't_s,p_lv_kpa\n0,1\n0.5,1\n' >"$work/short.csv"
expect_error missing_pressure_file 2 "circulation.pressure_file" simulate "${coarse[@]}" \
  --set circulation.mode=prescribed --set circulation.pressure_file="$work/absent.csv"
expect_error pressures_short_of_the_beat 2 "cover the beat" simulate "${coarse[@]}" \
  --set circulation.mode=prescribed --set circulation.pressure_file="$work/short.csv"
expect_error missing_activation_file 2 "activation.times_file: cannot read the CSV file" simulate \
  "${coarse[@]}" --set activation.kind=times_file --set activation.times_file="$work/absent.csv"
expect_error activation_time_not_a_number 2 "'abc' in column 'z_mm' is not a number" simulate \
  "${coarse[@]}" --set activation.kind=times_file --set activation.times_file="$work/times.csv"
expect_error input_without_its_columns 2 "no column 't_s'" simulate "${coarse[@]}" \
  --set activation.kind=input_file --set activation.input_file="$work/input.csv"
expect_error period_not_whole_steps 2 "time.period_ms = 800 ms is not a whole number of steps of time.dt_ms = 3 ms" \
  simulate "${coarse[@]}" --set time.dt_ms=3
# A mesh whose segment labels are not AHA's 1-17 and the RV's 18.
"$heart" mesh "${coarse[@]}" --out "$work/labels" >/dev/null 2>&1
/usr/bin/python3 -c "import h5py, sys
with h5py.File(sys.argv[1], 'r+') as f: f['MeshTags/segment/Values'][0] = 19" "$work/labels/mesh.h5"
expect_error segment_label_19 2 "a cell's 'segment' is 19, not one of 1 to 18" inflate \
  --mesh "$work/labels/mesh.xdmf"
# Far past what this LV's wall holds (its load steps stop near 4.2 kPa): no
# load step converges.
expect_error unreachable_pressure 1 "did not converge at load factor" inflate "${coarse[@]}" \
  --set load.lv_pressure_kpa=50
expect_error beat_newton_fails 1 "did not converge" simulate "${coarse[@]}" \
  --set solver.max_iterations=1 --set time.max_halvings=0
# The estimation: observations and groups.
lv=(--set geometry.kind=lv --set mesh.size_mm=9 --set time.period_ms=100
  --set "estimation.groups=[[1, 2, 3, 4, 5, 6], [7]]")
"$heart" observe "${lv[@]}" --set observation.nodes=3 --set observation.every_ms=50 \
  --out "$work/obs" >/dev/null 2>&1 || { echo "FAIL observe on a coarse LV"; failures=$((failures + 1)); }
good="$work/obs/observations.csv"
head -1 "$good" >"$work/outside.csv"; echo "50,0,0,500,0,0,0" >>"$work/outside.csv"
head -1 "$good" >"$work/late.csv"; sed -n 2p "$good" | sed 's/^50,/1234,/' >>"$work/late.csv"
head -1 "$good" >"$work/bad_number.csv"; echo "50,0,0,x,0,0,0" >>"$work/bad_number.csv"
expect_error observations_missing 2 "absent.csv" estimate "${lv[@]}" --observations "$work/absent.csv"
expect_error observations_malformed 2 "'x' in column 'z_mm' is not a number" estimate "${lv[@]}" \
  --observations "$work/bad_number.csv"
expect_error observations_without_columns 2 "no column 't_ms'" estimate "${lv[@]}" \
  --observations "$work/input.csv"
{ head -1 "$good" | sed 's/$/,t_ms/'; sed -n 2p "$good" | sed 's/$/,0/'; } >"$work/twice.csv"
expect_error observations_with_a_column_twice 2 "has the column 't_ms' twice" estimate "${lv[@]}" \
  --observations "$work/twice.csv"
expect_error observed_point_outside 2 "outside the heart" estimate "${lv[@]}" \
  --observations "$work/outside.csv"
expect_error observation_time_outside_the_beat 2 "1234 ms is not a time step" estimate "${lv[@]}" \
  --observations "$work/late.csv"
expect_error no_observations 2 "give the observations" estimate "${lv[@]}"
for group in 0 19; do
  expect_error "group_with_segment_$group" 2 "estimation.groups" estimate "${lv[@]}" \
    --set "estimation.groups=[[1, $group]]" --observations "$good"
done
expect_error segment_in_two_groups 2 "segment 7 is in group 1 and in group 2" estimate "${lv[@]}" \
  --set "estimation.groups=[[1, 7], [7]]" --observations "$good"
expect_error group_outside_the_mesh 2 "group 2 (AHA 18) has no cell in this mesh" estimate \
  "${lv[@]}" --set "estimation.groups=[[1, 7], [18]]" --observations "$good"
expect_error empty_group_list 2 "estimation.groups is empty" estimate "${lv[@]}" \
  --set "estimation.groups=[]" --observations "$good"
expect_error lower_above_upper 2 "above estimation.upper_kpa" estimate "${lv[@]}" \
  --set estimation.lower_kpa=200 --set estimation.upper_kpa=100 --observations "$good"
expect_error initial_outside_bounds 2 "outside the bounds" estimate "${lv[@]}" \
  --set "estimation.initial_kpa=[600]" --observations "$good"
expect_error resume_without_checkpoint 2 "--resume" estimate "${lv[@]}" --observations "$good" --resume
expect_error truth_newton_fails 1 "did not converge" observe "${lv[@]}" \
  --set solver.max_iterations=1 --set time.max_halvings=0
expect_error estimate_newton_fails 1 "did not converge" estimate "${lv[@]}" --observations "$good" \
  --set solver.max_iterations=1 --set time.max_halvings=0
expect_error observation_interval 2 "observation.every_ms" observe "${lv[@]}" \
  --set observation.every_ms=7
expect_error observation_interval_beyond_the_beat 2 "longer than the beat" observe "${lv[@]}" \
  --set observation.every_ms=200
expect_error no_observed_points 2 "no point to observe" observe "${lv[@]}" \
  --set observation.nodes=0 --set observation.per_group=0
expect_error smoothing_without_a_scale 2 "active.sigma0_kpa, which is 0" estimate "${lv[@]}" \
  --observations "$good" --set estimation.smoothing=1 --set active.sigma0_kpa=0

if [[ $(id -u) -ne 0 ]]; then # root reads any file
  expect_error unreadable_config 2 "unreadable.toml" mesh --config "$work/unreadable.toml"
else
  echo "SKIP unreadable_config: root reads any file"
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

# A rerun writing fewer files removes those of the earlier run it does not
# write again: no observations.csv of another truth beside its truth.json.
"$heart" observe "${lv[@]}" --set observation.nodes=3 --set observation.every_ms=50 \
  --out "$work/rerun" >/dev/null 2>&1
"$heart" observe "${lv[@]}" --set observation.every_ms=50 --set observation.volumes=true \
  --set observation.displacements=false --out "$work/rerun" >/dev/null 2>&1
if [[ $? -ne 0 || -e "$work/rerun/observations.csv" || ! -e "$work/rerun/volumes.csv" ]]; then
  echo "FAIL a rerun left the earlier run's files: $(ls -A "$work/rerun")"
  failures=$((failures + 1))
else
  passed=$((passed + 1))
fi

# A result replaces whatever has its name, also a folder that is not empty.
mkdir -p "$work/collide/mesh.xdmf/inside"
"$heart" mesh "${coarse[@]}" --out "$work/collide" >/dev/null 2>"$work/collide.stderr"
if [[ $? -ne 0 || ! -f "$work/collide/mesh.xdmf" || ! -f "$work/collide/summary.json" ]]; then
  echo "FAIL a result over a folder of its name: $(cat "$work/collide.stderr")"
  failures=$((failures + 1))
else
  passed=$((passed + 1))
fi

# The checkpoint of an unfinished estimation is not overwritten by a new one.
mkdir -p "$work/unfinished"
echo '{"iterations": []}' >"$work/unfinished/checkpoint.json"
"$heart" estimate "${lv[@]}" --observations "$good" --out "$work/unfinished" \
  >/dev/null 2>"$work/unfinished.stderr"
if [[ $? -ne 2 ]] || ! grep -q "holds an unfinished estimation: continue it with --resume" \
  "$work/unfinished.stderr" || [[ $(cat "$work/unfinished/checkpoint.json") != '{"iterations": []}' \
  || $(ls -A "$work/unfinished" | wc -l) -ne 1 ]]; then
  echo "FAIL an unfinished estimation's checkpoint: $(cat "$work/unfinished.stderr")"
  failures=$((failures + 1))
else
  passed=$((passed + 1))
fi
echo '{"iterations": [' >"$work/unfinished/checkpoint.json"
"$heart" estimate "${lv[@]}" --observations "$good" --out "$work/unfinished" --resume \
  >/dev/null 2>"$work/unfinished.stderr"
if [[ $? -ne 2 ]] || ! grep -q "checkpoint.json' is missing or not a checkpoint" \
  "$work/unfinished.stderr" || [[ $(ls -A "$work/unfinished" | wc -l) -ne 1 ]]; then
  echo "FAIL resumed from a truncated checkpoint: $(cat "$work/unfinished.stderr")"
  failures=$((failures + 1))
else
  passed=$((passed + 1))
fi

# config --check accepts the documented dump and rejects a bad file.
"$heart" config >"$work/all.toml" && "$heart" config --check "$work/all.toml" >/dev/null \
  && ! "$heart" config --check "$work/unknown.toml" >/dev/null 2>&1 \
  && passed=$((passed + 1)) || { echo "FAIL config --check"; failures=$((failures + 1)); }
# --check reads its own file: a --config beside it is refused, not ignored.
"$heart" config --config "$work/unknown.toml" --check "$work/all.toml" >/dev/null 2>"$work/both.stderr"
if [[ $? -ne 2 ]] || ! grep -q "excludes" "$work/both.stderr"; then
  echo "FAIL config --config with --check: $(cat "$work/both.stderr")"
  failures=$((failures + 1))
else
  passed=$((passed + 1))
fi

echo "$passed passed, $failures failed"
[[ $failures -eq 0 ]]
