#!/usr/bin/env bash
# Regenerate the generated bounds of every scenario (the soak and extra/ carry none) from ensembles.
# They go to a sidecar beside each scenario (scenarios/paper/fstc_case1.expect.toml), which the
# scenario loader merges in (omnitwin/scenario/sidecar.py).
#
#   scripts/regenerate_expectations.sh [clear|ideal|twin-paper|twin-faults|twin-crowd|all ...]
#
# Parts (default: all = ideal twin-paper twin-faults twin-crowd, in this order; each logs its duration;
# each block replaces the same engine and set's block, so parts may run in any order or alone):
#   ideal        every file, both parameter sets, 32 members
#   clear        remove every sidecar and every [expect] block of every scenario file
#   twin-paper   scenarios/paper/*, twin, physical set then paper set, TWIN_MEMBERS members
#                (twin-paper-physical, twin-paper-paper: either half alone)
#   twin-faults  scenarios/faults/*, twin, physical set, TWIN_MEMBERS members
#   twin-crowd   scenarios/crowding/*, twin, physical set, TWIN_MEMBERS members (~4 min per member)
# Bounds are for the CI ensemble sizes (omnitwin/analysis/bounds.py: CI_MEMBERS; 4 on both engines).
# A twin member costs 10-220 s: scripts/fit_members.py runs a long twin fit resumably, member by member.
# The fitted members' metrics go to runs/ensembles/*.members.json; REUSE=1 re-derives the bounds
# from those files without running anything (after a change of the bound rule only: a change of
# the model needs new runs). WORKERS (default 2) processes run the members.
set -euo pipefail
cd "$(dirname "$0")/.."
export PYTHONPATH="$PWD${PYTHONPATH:+:$PYTHONPATH}"
WORKERS="${WORKERS:-2}"
OUT="${OUT:-runs/ensembles}"  # OUT=docs/ensembles REUSE=1: refit from the members scripts/regenerate_docs.sh wrote, without running
IDEAL_MEMBERS="${IDEAL_MEMBERS:-32}"
TWIN_MEMBERS="${TWIN_MEMBERS:-32}"
parts=("$@")
[ ${#parts[@]} -eq 0 ] && parts=(all)

suggest() {  # file engine set members mode
  local file=$1 engine=$2 pset=$3 n=$4 mode=$5 name
  name=$(basename "$file" .toml)
  local from=()
  if [ "${REUSE:-0}" = 1 ] && [ -f "$OUT/$name.$engine.$pset.members.json" ]; then
    from=(--members-from "$OUT/$name.$engine.$pset.members.json")
  fi
  local t0=$SECONDS
  python -m omnitwin.cli.main suggest-expect "$file" --engine "$engine" --params "$pset" --members "$n" \
    --workers "$WORKERS" --out "$OUT" --quiet "$mode" "${from[@]}" > /dev/null
  echo "$(date -u +%H:%M:%S) $name $engine $pset: $n members, $((SECONDS - t0)) s"
}

part() {  # name, then the commands
  local label=$1 t0=$SECONDS
  shift
  echo "$(date -u +%H:%M:%S) == $label"
  "$@"
  echo "$(date -u +%H:%M:%S) == $label done in $((SECONDS - t0)) s"
}

scenarios() { ls scenarios/paper/*.toml scenarios/faults/*.toml scenarios/crowding/*.toml scenarios/allocation/*.toml | grep -v '\.expect\.toml$'; }
ideal() {
  for f in $(scenarios); do
    suggest "$f" ideal paper "$IDEAL_MEMBERS" --replace
    suggest "$f" ideal physical "$IDEAL_MEMBERS" --replace
  done
}
clear_all() {
  for f in $(scenarios); do
    python -c "import sys; from pathlib import Path; from omnitwin.analysis.check import strip_expect_blocks; p = Path(sys.argv[1]); p.write_text(strip_expect_blocks(p.read_text()))" "$f"
    rm -f "${f%.toml}.expect.toml"
  done
}
twin_paper_physical() { for f in $(scenarios | grep ^scenarios/paper/); do suggest "$f" mujoco physical "$TWIN_MEMBERS" --replace; done; }
twin_paper_paper() { for f in $(scenarios | grep ^scenarios/paper/); do suggest "$f" mujoco paper "$TWIN_MEMBERS" --replace; done; }
twin_paper() { twin_paper_physical; twin_paper_paper; }
twin_faults() { for f in $(scenarios | grep ^scenarios/faults/); do suggest "$f" mujoco physical "$TWIN_MEMBERS" --replace; done; }
twin_crowd() { for f in $(scenarios | grep ^scenarios/crowding/); do suggest "$f" mujoco physical "$TWIN_MEMBERS" --replace; done; }

for p in "${parts[@]}"; do
  case $p in
    clear) part clear clear_all ;;
    ideal) part ideal ideal ;;
    twin-paper) part twin-paper twin_paper ;;
    twin-paper-physical) part twin-paper-physical twin_paper_physical ;;
    twin-paper-paper) part twin-paper-paper twin_paper_paper ;;
    twin-faults) part twin-faults twin_faults ;;
    twin-crowd) part twin-crowd twin_crowd ;;
    all) part ideal ideal; part twin-paper twin_paper; part twin-faults twin_faults; part twin-crowd twin_crowd ;;
    *) echo "unknown part $p" >&2; exit 2 ;;
  esac
done
