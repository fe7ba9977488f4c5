#!/usr/bin/env bash
# Regenerate the raw files behind docs/results.md, which are not committed (.gitignore), and the
# committed reports and figures that come with them.
#
#   scripts/regenerate_docs.sh [ensembles|pose|policy|camera|compare|sweeps|figures|all ...]
#
# Parts (default: all, in this order; each logs its duration). Each writes under $OUT (default docs):
#   ensembles  $OUT/ensembles/<scenario>.<engine>.<set>.members.json: the members every [expect]
#              bound was fitted on (omnitwin suggest-expect without --append/--replace: the scenario
#              files are not touched). Ideal engine: paper, faults and crowding files, both sets,
#              32 members. Twin: paper files with both sets and fault files with the physical set,
#              8 members. Table: python scripts/ensemble_table.py $OUT/ensembles
#   pose       $OUT/pose/{ideal,twin}/<scenario>.<engine>.<controller>.physical.json
#              (scripts/controller_ensembles.py): ideal engine, pose/fstc/pid, 16 members (the soak's
#              first minute: 8); twin, pose, 8 members (paper, crowding, extra, the soak's first
#              minute); twin, fstc and pid, 4 members (paper). Prints the tables of docs/results.md,
#              then the side-by-side table (scripts/controller_tables.py).
#   policy     $OUT/policy/runs/<task>.<engine>.<set>.<controller>.json (scripts/policy_table.py): the
#              committed Track-v0 policy beside fstc/pid/pose, 4 members, on the paper cases 1-2 and
#              held-out tasks 0-2; ideal engine, both sets; twin, physical.
#              Prints the tables of issue 24's entry. (Training is not rerun: examples/train_track.py.)
#   camera     $OUT/camera/{twin,gauss}/<scenario>.mujoco.<controller>.physical[.camera].json
#              (scripts/controller_ensembles.py): the twin, physical set, the camera model's default
#              rig against the file's sensing: pose and fstc, 8 members, on four_packages and
#              two_packages_noise; pose, 8 members, on the other distinct paper tasks (pid_case1/2
#              are fstc_case1/2's tasks). Prints the tables of docs/results.md (scripts/camera_table.py)
#              and validate --camera's JSON ($OUT/camera/validate_camera.json).
#   compare    $OUT/compare/: omnitwin compare --all --no-record --members $COMPARE_MEMBERS (default 4;
#              reports, figures, JSON, summary.md)
#   sweeps     $OUT/sweeps/<name>/: omnitwin sweep of sweeps/noise_claim_ideal.toml (noise_ideal),
#              noise_claim_twin.toml (noise_twin) and pose_noise_twin.toml (pose_noise_twin):
#              summary.md, plots/, sweep.toml, results.parquet
#   figures    every PNG under $OUT re-encoded as a 64-colour palette PNG (Pillow), which keeps
#              docs/ under 3 MB; run it after compare and sweeps (all does)
#
# Committed: the reports (*.md), the figures (*.png, after `figures`), sweep.toml. Not committed
# (ignored): *.members.json, docs/pose/**/*.json, docs/policy/runs/, *.compare.json, results.parquet, parts/.
# Files that exist are reused where the tool allows it (controller_ensembles.py reuses a file
# holding enough members); delete a folder to rerun it from scratch. Cost on this project's 2-core
# machine: hours for the twin parts (a twin member takes 10-200 s, crowd_12 about 4 min).
# DRY=1 prints the commands instead of running them. WORKERS (default 2) processes run members.
set -euo pipefail
cd "$(dirname "$0")/.."
export PYTHONPATH="$PWD${PYTHONPATH:+:$PYTHONPATH}"
WORKERS="${WORKERS:-2}"
OUT="${OUT:-docs}"
parts=("$@")
[ ${#parts[@]} -eq 0 ] && parts=(all)

run() {  # print, then run unless DRY=1
  echo "+ $*" >&2
  [ "${DRY:-0}" = 1 ] || "$@"
}

part() {  # name, then the commands
  local label=$1 t0=$SECONDS
  shift
  echo "$(date -u +%H:%M:%S) == $label"
  "$@"
  echo "$(date -u +%H:%M:%S) == $label done in $((SECONDS - t0)) s"
}

members() {  # file engine set n: one fitted ensemble, members only (stdout: the block, dropped)
  run python -m omnitwin suggest-expect "$1" --engine "$2" --params "$3" --members "$4" \
    --workers "$WORKERS" --out "$OUT/ensembles" --quiet > /dev/null
}

ensembles() {
  local f
  for f in scenarios/paper/*.toml scenarios/faults/*.toml scenarios/crowding/*.toml; do
    members "$f" ideal paper 32
    members "$f" ideal physical 32
  done
  for f in scenarios/paper/*.toml; do
    members "$f" mujoco physical 8
    members "$f" mujoco paper 8
  done
  for f in scenarios/faults/*.toml; do members "$f" mujoco physical 8; done
  [ "${DRY:-0}" = 1 ] || python scripts/ensemble_table.py "$OUT/ensembles"
}

pose() {
  local ens=(python scripts/controller_ensembles.py --params physical --workers "$WORKERS")
  local files=(scenarios/paper/*.toml scenarios/crowding/crowd_12.toml scenarios/extra/*.toml)
  local soak=scenarios/soak/continuous_feed.toml
  run "${ens[@]}" --engine ideal --controllers pose,fstc,pid --members 16 --out "$OUT/pose/ideal" "${files[@]}"
  run "${ens[@]}" --engine ideal --controllers pose,fstc,pid --members 8 --duration 60 --out "$OUT/pose/ideal" "$soak"
  run "${ens[@]}" --engine mujoco --controllers pose --members 8 --out "$OUT/pose/twin" "${files[@]}"
  run "${ens[@]}" --engine mujoco --controllers pose --members 8 --duration 60 --out "$OUT/pose/twin" "$soak"
  run "${ens[@]}" --engine mujoco --controllers fstc,pid --members 4 --out "$OUT/pose/twin" scenarios/paper/*.toml
  run python scripts/controller_tables.py --ideal "$OUT/pose/ideal" --twin "$OUT/pose/twin" --members 4 \
    scenarios/paper/*.toml
}

policy() {
  local tab=(python scripts/policy_table.py --members 4 --out "$OUT/policy/runs")
  run "${tab[@]}" --engine ideal --params physical --controllers policy,fstc,pid,pose
  run "${tab[@]}" --engine ideal --params paper --controllers policy,fstc,pid,pose
  run "${tab[@]}" --engine mujoco --params physical --controllers policy,fstc,pid,pose
  run "${tab[@]}" --combined --params physical --controllers policy,fstc,pid,pose
}

camera() {
  local ens=(python scripts/controller_ensembles.py --engine mujoco --params physical --workers "$WORKERS")
  local noise=(scenarios/paper/four_packages.toml scenarios/paper/two_packages_noise.toml)
  local rest=(scenarios/paper/fstc_case1.toml scenarios/paper/fstc_case2.toml scenarios/paper/two_packages.toml scenarios/paper/static_obstacle.toml)
  run "${ens[@]}" --controllers pose,fstc --members 8 --out "$OUT/camera/gauss" "${noise[@]}"
  run "${ens[@]}" --controllers pose,fstc --members 8 --sensing camera --out "$OUT/camera/twin" "${noise[@]}"
  run "${ens[@]}" --controllers pose --members 8 --sensing camera --out "$OUT/camera/twin" "${rest[@]}"
  run python scripts/camera_table.py "$OUT/camera/twin" --gaussian "$OUT/camera/gauss" \
    four_packages.pose four_packages.fstc two_packages_noise.pose two_packages_noise.fstc
  run python -m omnitwin validate --camera --json "$OUT/camera/validate_camera.json"
}

compare() {
  run python -m omnitwin compare --all --no-record --members "${COMPARE_MEMBERS:-4}" --out "$OUT/compare"
}

sweeps() {
  local pair name file
  for pair in noise_ideal:noise_claim_ideal noise_twin:noise_claim_twin pose_noise_twin:pose_noise_twin; do
    name=${pair%%:*}
    file=sweeps/${pair#*:}.toml
    # a sweep refuses a folder that holds rows already: drop the old rows (never committed)
    run rm -rf "$OUT/sweeps/$name/parts" "$OUT/sweeps/$name/results.parquet"
    run python -m omnitwin sweep "$file" --out "$OUT/sweeps/$name" --workers "$WORKERS"
  done
}

figures() {
  run python - "$OUT" <<'EOF'
import sys
from pathlib import Path

from PIL import Image

for png in sorted(Path(sys.argv[1]).rglob("*.png")):
    with Image.open(png) as im:
        if im.mode == "P":
            continue  # already a palette image
        small = im.convert("RGB").quantize(colors=64, method=Image.Quantize.MEDIANCUT)
    small.save(png, optimize=True)
    print(f"{png}: {png.stat().st_size} bytes")
EOF
}

for p in "${parts[@]}"; do
  case $p in
    ensembles) part ensembles ensembles ;;
    pose) part pose pose ;;
    policy) part policy policy ;;
    camera) part camera camera ;;
    compare) part compare compare ;;
    sweeps) part sweeps sweeps ;;
    figures) part figures figures ;;
    all) part ensembles ensembles; part pose pose; part policy policy; part camera camera; part compare compare; part sweeps sweeps; part figures figures ;;
    *) echo "unknown part $p" >&2; exit 2 ;;
  esac
done
