#!/bin/bash
# Regenerates the runs behind docs/results.md. Run from the repository root after
# `colcon build && . install/setup.bash`; each part can run alone:
#   scripts/reproduce_results.sh [baselines|paper|ours|shipped|all] [SEEDS="1 2 3"]
# Runs go to runs/results/ (override with OUT=...); every run leaves its report.md,
# plots/ and episodes.csv. Wall times are printed per run and kept in PART.times.
set -euo pipefail
part=${1:-all}
seeds=${2:-1 2 3}
out=${OUT:-runs/results}
mkdir -p "$out"

timed() {  # timed NAME COMMAND...: runs it, appends "NAME SECONDS" to $out/times.txt
  local name=$1 start
  shift
  start=$(date +%s)
  "$@" > "$out/$name.log" 2>&1 || { tail -5 "$out/$name.log"; exit 1; }
  echo "$name $(( $(date +%s) - start ))" | tee -a "$out/times.txt"
}

suite() {  # suite NAME POLICY [--sample]: the paper's five tests, paper's episode counts
  local name=$1 policy=$2
  shift 2
  [ -e "$out/$name/report.md" ] || timed "$name" orchestrator eval paper --policy "$policy" --envs 2 "$@" --out "$out/$name"
}

baselines() {
  for p in oracle vision random; do suite "baseline-$p" "$p"; done
}

# The paper's setup: train_base_square, Table 3's hyperparameters, its budgets of 1000
# and 2000 episodes (8 environments side by side), three seeds.
paper() {
  for seed in $seeds; do
    for episodes in 1000 2000; do
      local run="paper-e$episodes-s$seed"
      [ -e "$out/$run/agent/policy.pt" ] ||
        timed "$run" orchestrator train train_base_square --episodes "$episodes" --seed "$seed" --out "$out/$run"
      suite "$run-eval" "$out/$run/agent/policy.pt"
    done
  done
}

# Ours, in two stages: the paper's setup for 250,000 environment steps, then the
# curriculum over trajectories with the test randomisations, from that checkpoint, for
# 120,000 more, learning from Eq. 1 floored at -5 with 100 more off a collision's step.
ours() {
  for seed in $seeds; do
    local base="ours-s$seed-stage1" run="ours-s$seed"
    [ -e "$out/$base/agent/latest.pt" ] ||
      timed "$base" orchestrator train train_base_square --steps 250000 --episodes 1000000 --seed "$seed" --out "$out/$base"
    [ -e "$out/$run/agent/policy.pt" ] ||
      timed "$run" orchestrator train train_curriculum --resume "$out/$base/agent/latest.pt" --steps 120000 \
        --episodes 1000000 --seed "$seed" --reward-floor -5 --collision-penalty 100 --out "$out/$run"
    suite "$run-eval" "$out/$run/agent/policy.pt"
    suite "$run-eval-sampled" "$out/$run/agent/policy.pt" --sample
  done
}

# The shipped policy is ours-s1's policy.pt with 16-bit weights.
shipped() {
  a2c_agent --mode eval --policy "$out/ours-s1/agent/policy.pt" --export-half "$out/follow_a2c.pt"
  suite shipped "$out/follow_a2c.pt"
}

case "$part" in
  baselines) baselines ;;
  paper) paper ;;
  ours) ours ;;
  shipped) shipped ;;
  all) baselines; paper; ours; shipped ;;
  *) echo "reproduce_results.sh: unknown part '$part' (baselines, paper, ours, shipped or all)" >&2; exit 2 ;;
esac
