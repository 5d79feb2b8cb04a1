#!/usr/bin/env bash
# Checks that two pushgrasp binaries give the same results, bit for bit, for the same seed: evaluate,
# rank and sweep --json on every bundled scenario (configs/*.yaml), plan --json and tradeoff.json on the
# default one, compared with timing, thread and process counts left out. For refactorings that must not
# change a number: scripts/compare-results.sh OLD_BINARY NEW_BINARY (exit 0 if all agree).
set -euo pipefail
cd "$(dirname "$0")/.."
old="$1" new="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# The JSON without what differs between identical runs.
strip='import json, sys
def clean(v):
    if isinstance(v, dict):
        return {k: clean(x) for k, x in v.items() if k not in ("seconds", "samples_per_second", "threads", "processes")}
    return [clean(x) for x in v] if isinstance(v, list) else v
print(json.dumps(clean(json.load(sys.stdin)), indent=1, sort_keys=True))'
failures=0
compare() {  # name, then the arguments
  local name="$1"; shift
  "$old" "$@" --json | python3 -c "$strip" > "$work/old.json"
  "$new" "$@" --json | python3 -c "$strip" > "$work/new.json"
  if cmp -s "$work/old.json" "$work/new.json"; then echo "same: $name"; else
    echo "DIFFERENT: $name"; diff "$work/old.json" "$work/new.json" | head -20 || true; failures=$((failures + 1)); fi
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
"$old" "${tradeoff[@]}" --out "$work/old" > /dev/null && python3 -c "$strip" < "$work/old/tradeoff.json" > "$work/old.json"
"$new" "${tradeoff[@]}" --out "$work/new" > /dev/null && python3 -c "$strip" < "$work/new/tradeoff.json" > "$work/new.json"
if cmp -s "$work/old.json" "$work/new.json"; then echo "same: tradeoff default"; else
  echo "DIFFERENT: tradeoff default"; failures=$((failures + 1)); fi
echo "$failures difference(s)"
[ "$failures" = 0 ]
