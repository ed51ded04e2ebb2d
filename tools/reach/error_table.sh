#!/usr/bin/env bash
# The reach cue's 3-D error against camera-pose error and number of views: trains the
# grasp-point classifier with `preshape train-reach` for every combination and prints a
# Markdown table of the median (and 90th percentile) error on the held-out objects.
#
#   tools/reach/error_table.sh [SCENE] [SEED]
#
# The pose error is scaled from the scene's own reach.pose_sigma_mm / reach.pose_sigma_deg
# (defaults 1 mm, 0.1 deg): 0, 1x, 2x, 4x. Views are the overhead camera plus views - 1
# oblique cameras. Needs a release build (cargo build --release) and python3.
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
bin="$here/target/release/preshape"
scene="${1:-}"
seed="${2:-1}"
scene_arg=()
[[ -n "$scene" ]] && scene_arg=(--scene "$scene")
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
echo "| pose sigma | 2 views | 3 views | 4 views |"
echo "|---|---|---|---|"
for scale in 0 1 2 4; do
  row="| ${scale}x ($(python3 -c "print(f'{1.0*$scale:g} mm, {0.1*$scale:g} deg')")) |"
  for views in 2 3 4; do
    "$bin" train-reach --quiet --seed "$seed" "${scene_arg[@]}" --out "$work/$scale-$views" \
      --set reach.views="$views" \
      --set reach.pose_sigma_mm="$(python3 -c "print(1.0*$scale)")" \
      --set reach.pose_sigma_deg="$(python3 -c "print(0.1*$scale)")" > "$work/$scale-$views.json"
    cell="$(python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print(f\"{r['reach_error_mm_median']:.2f} / {r['reach_error_mm_p90']:.2f}\")" "$work/$scale-$views.json")"
    row="$row $cell |"
  done
  echo "$row"
done
