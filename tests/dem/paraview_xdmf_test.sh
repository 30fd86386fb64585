#!/bin/bash
# ParaView reads the XDMF sidecar of a run poured in batches with the right number of points in
# every frame. Usage: paraview_xdmf_test.sh DEM PVPYTHON CHECK_SCRIPT
set -euo pipefail
dem=$1 pvpython=$2 check=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat > "$dir/poured.toml" <<'TOML'
[particles]
count = 120
[silo]
radius = 2.5
[pour]
volume_fraction = 0.2
batch_size = 40
[settle]
max_time = 2.0
[output]
frame_interval = 0.5
TOML
CI=true "$dem" run "$dir/poured.toml" --out "$dir/run.h5" --threads 1 > /dev/null
"$pvpython" --force-offscreen-rendering "$check" "$dir/run.xdmf" "$dir/run.dump"
