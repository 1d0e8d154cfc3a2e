#!/usr/bin/env bash
# The main job on the built-in default heart: set-up, build, then the pipeline
# stages that exist so far. Results go to results/ (or the folder given).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$root/scripts/setup.sh"
out=${1:-$root/results}
"$BUILD_DIR/heart" mesh --out "$out/mesh"
/usr/bin/python3 "$root/scripts/render_mesh.py" "$out/mesh/mesh.h5" "$out/mesh"
"$BUILD_DIR/heart" inflate --mesh "$out/mesh/mesh.xdmf" --out "$out/inflate"
for case in healthy pathological; do
  "$BUILD_DIR/heart" simulate --mesh "$out/mesh/mesh.xdmf" --config "$root/meshes/$case.toml" \
    --out "$out/$case"
done
/usr/bin/python3 "$root/scripts/plot_beat.py" "$out/beat.png" healthy="$out/healthy" \
  ischaemic="$out/pathological"
# The healthy beat at end-diastole and end-systole, as in the README.
xvfb-run -a pvbatch "$root/scripts/render_beat.py" "$out/healthy" "$out/healthy/beat"
# The paper's estimation experiment with 15 % noise (meshes/paper_estimation.toml).
estimation=(--mesh "$out/mesh/mesh.xdmf" --config "$root/meshes/paper_estimation.toml")
"$BUILD_DIR/heart" observe "${estimation[@]}" --set observation.noise=0.15 --out "$out/observations"
"$BUILD_DIR/heart" estimate "${estimation[@]}" --observations "$out/observations/observations.csv" \
  --out "$out/estimate"
/usr/bin/python3 "$root/scripts/plot_estimation.py" "$out/estimate"
echo "results in $out"
