#!/usr/bin/env bash
# Stands in for `aom run` in the runner's tests, so that every way a cell can
# end is quick and certain:  run CONFIG --seed S [--set fake.mode=MODE]... --out DIR
seed=0 out="" mode=ok
while (($#)); do
  case $1 in
    --seed) seed=$2; shift ;;
    --out) out=$2; shift ;;
    --set) [[ $2 == fake.mode=* ]] && mode=${2#fake.mode=}; shift ;;
  esac
  shift
done
echo "fake aom: seed $seed, mode $mode"
case $mode in
  ok) mkdir -p "$out" && printf '{"value": %d, "wall_s": 0.01}\n' $((seed * 2)) >"$out/metrics.json" ;;
  slow) sleep 3 && mkdir -p "$out" && printf '{"value": %d}\n' "$seed" >"$out/metrics.json" ;;
  fail) echo "fake aom: the run failed on purpose" >&2; exit 3 ;;
  segv) echo "fake aom: about to crash" >&2; kill -SEGV $$ ;;
  hang) sleep 60 ;;
  no_metrics) mkdir -p "$out" ;;
esac
