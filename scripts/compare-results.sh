#!/usr/bin/env bash
# Checks that two pushgrasp binaries give the same results, bit for bit, for the same seed: evaluate,
# rank and sweep --json on every bundled scenario (configs/*.yaml), plan --json and tradeoff.json on the
# default one, compared with timing, thread and process counts left out. For refactorings that must not
# change a number: scripts/compare-results.sh OLD_BINARY NEW_BINARY [ARGS...] (exit 0 if all agree);
# ARGS go to every command, e.g. --set simulation.engine=box2d to compare one engine.
set -euo pipefail
cd "$(dirname "$0")/.."
old="$1" new="$2"
shift 2
extra=("$@")
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# Compares two JSON files without what differs between identical runs. Keys only the new binary
# writes are added record fields, not changed results: they are listed, not counted. A record's argv
# is skipped: it holds each binary's own path and output folder.
same='import json, sys
skip = ("seconds", "samples_per_second", "threads", "processes", "argv")
added = []
def clean(old, new, path):
    if isinstance(old, dict) and isinstance(new, dict):
        added.extend(path + k for k in new if k not in old and k not in skip)
        return ({k: clean(v, new.get(k), path + k + ".")[0] for k, v in old.items() if k not in skip},
                {k: clean(old[k], v, path + k + ".")[1] for k, v in new.items() if k in old and k not in skip})
    if isinstance(old, list) and isinstance(new, list) and len(old) == len(new):
        pairs = [clean(a, b, path) for a, b in zip(old, new)]
        return [a for a, _ in pairs], [b for _, b in pairs]
    return old, new
a, b = clean(json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), "")
if added: print("  added keys: " + ", ".join(sorted(set(added))))
sys.exit(0 if a == b else 1)'
failures=0
compare() {  # name, then the arguments
  local name="$1"; shift
  "$old" "$@" "${extra[@]}" --json > "$work/old.json"
  "$new" "$@" "${extra[@]}" --json > "$work/new.json"
  if python3 -c "$same" "$work/old.json" "$work/new.json"; then echo "same: $name"; else
    echo "DIFFERENT: $name"; diff <(python3 -m json.tool "$work/old.json") <(python3 -m json.tool "$work/new.json") | head -20 || true
    failures=$((failures + 1)); fi
}
for config in configs/*.yaml; do
  base="$(basename "$config" .yaml)"
  compare "evaluate $base" evaluate "$config" --samples 1000 --threads 2
  compare "rank $base" rank "$config" --budget 1500 --threads 2
  compare "sweep $base" sweep "$config" --samples 64 --positions 1,5 --orientations-deg 5,20 --threads 2 --out "$work/sweep"
done
compare "plan default" plan configs/default.yaml --budget 1500 --threads 2 --set refine.max_evaluations=8 --set refine.samples=200
# tradeoff writes its JSON to --out.
tradeoff=(tradeoff configs/default.yaml --positions 5,20 --orientations-deg 5 --budget 400 --validation-samples 200 --threads 2)
"$old" "${tradeoff[@]}" "${extra[@]}" --out "$work/old" > /dev/null
"$new" "${tradeoff[@]}" "${extra[@]}" --out "$work/new" > /dev/null
if python3 -c "$same" "$work/old/tradeoff.json" "$work/new/tradeoff.json"; then echo "same: tradeoff default"; else
  echo "DIFFERENT: tradeoff default"; failures=$((failures + 1)); fi
echo "$failures difference(s)"
[ "$failures" = 0 ]
