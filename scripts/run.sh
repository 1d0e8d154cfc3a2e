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
echo "results in $out"
