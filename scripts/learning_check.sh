#!/bin/bash
# The learning check of the A2C agent: train on the training scenario with the paper's
# settings for a budget counted in environment steps, then evaluate the learnt policy and
# the random one on the base test, and print both tables. Run from the repository root
# after `colcon build && . install/setup.bash`:
#   scripts/learning_check.sh [STEPS=250000] [SEED=1] [ENVS=8] [TRAIN FLAGS...]
# (e.g. --overlap-update for the update on its own thread beside the acting)
# Leaves runs/learning-check-seedS/{train,eval,random}; the curve is
# runs/learning-check-seedS/train/plots/training.png.
set -euo pipefail
steps=${1:-250000}
seed=${2:-1}
envs=${3:-8}
shift $(( $# < 3 ? $# : 3 ))
out=runs/learning-check-seed$seed
rm -rf "$out"
mkdir -p runs
start=$(date +%s)
orchestrator train train_base_square --steps "$steps" --episodes 1000000 --envs "$envs" --seed "$seed" "$@" \
  --out "$out/train" > "$out.train.txt" 2>&1 || { tail -5 "$out.train.txt"; exit 1; }
took=$(( $(date +%s) - start ))
policy=$out/train/agent/policy.pt
orchestrator eval test_base_square --policy "$policy" --envs 2 --out "$out/eval" > /dev/null 2>&1
orchestrator eval test_base_square --policy random --envs 2 --out "$out/random" > /dev/null 2>&1
echo "training: $(cat "$out/train/throughput.json") in ${took} s wall"
echo "last training update: $(tail -1 "$out/train/agent/train_log.csv")"
echo
echo "training episodes, first and last 100 (accumulated reward, failure rate):"
awk -F, 'NR > 1 { r[NR] = $5; f[NR] = $7; n = NR }
  END { for (i = 2; i <= 101 && i <= n; ++i) { a += r[i]; b += f[i]; c++ }
        for (i = (n > 100 ? n - 99 : 2); i <= n; ++i) { d += r[i]; e += f[i]; g++ }
        printf "  first %d: %.1f, %.2f\n  last %d: %.1f, %.2f\n", c, a / c, b / c, g, d / g, e / g }' \
  "$out/train/episodes.csv"
echo
echo "test_base_square, the learnt policy (greedy):"
grep -A2 "^| test |" "$out/eval/report.md" | tail -1
grep "Failure causes" "$out/eval/report.md"
echo "test_base_square, random:"
grep -A2 "^| test |" "$out/random/report.md" | tail -1
grep "Failure causes" "$out/random/report.md"
