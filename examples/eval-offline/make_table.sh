#!/usr/bin/env bash
# The table in this folder: the offline backend over generated suites of the
# three robot domains in the paper's four variants, 20 seeds each (240 items).
#   bash examples/eval-offline/make_table.sh [OWL2PDDL] [SEEDS]     (SELECT=1: also with step 1)
# The suite (images, depth, ground truth) is regenerated in a temporary
# folder: the same seeds give the same scenes, so the table is reproducible.
set -euo pipefail
cd "$(dirname "$0")"
OWL2PDDL="${1:-../../.venv/bin/owl2pddl}"
SEEDS="${2:-20}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$OWL2PDDL" scene --domain all --variant all --seed 0 --count "$SEEDS" --suite "$work/suite"
# The pipeline given each item's domain, as the paper's Table 2 is; with
# SELECT=1 also selecting it from the instruction (step 1; an instruction it
# finds no domain for scores 0).  eval exits 1 when some items could not be
# asked (a remote model not reached): the table is still written.
runs="given"
"$OWL2PDDL" eval "$work/suite" --vlm offline --jobs 2 -o "$work/given" || [ $? -eq 1 ]
if [ "${SELECT:-0}" = 1 ]; then
    runs="given selected"
    "$OWL2PDDL" eval "$work/suite" --vlm offline --select --jobs 2 -o "$work/selected" || [ $? -eq 1 ]
fi
for run in $runs; do
    mkdir -p "$run"
    cp "$work/$run"/table.md "$work/$run"/table.csv "$work/$run"/table.json "$work/$run"/table.png "$run"/
done
