#!/bin/bash
# Regenerates the runs behind docs/results.md and docs/experiments.md. Run from the repository root after
# `colcon build && . install/setup.bash`; each part can run alone:
#   scripts/reproduce_results.sh [baselines|paper|paper250k|curriculum|randomized|shipped|third|fourth|fifth|sixth|seventh|generalization|procedural|fast|fast-bf16|paper-vn|all] [SEEDS="1 2 3"]
# (each part trains the runs it starts from when they are not there: shipped is
# paper250k, then randomized, then two clipped runs on top).
# Runs go to runs/results/ (override with OUT=...); every run leaves its report.md,
# plots/ and episodes.csv. Wall times are printed per run and kept in PART.times.
# Every run here was made with the synchronous A2C (train's default); each says
# --synchronous, so that it stays so whatever the default becomes.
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
  for p in oracle vision tracker random; do suite "baseline-$p" "$p"; done
}

# The paper's setup: train_base_square, Table 3's hyperparameters, its budgets of 1000
# and 2000 episodes (8 environments side by side), three seeds.
paper() {
  for seed in $seeds; do
    for episodes in 1000 2000; do
      local run="paper-e$episodes-s$seed"
      [ -e "$out/$run/agent/policy.pt" ] ||
        timed "$run" orchestrator train --synchronous --allow-lookalikes train_base_square --episodes "$episodes" --seed "$seed" --out "$out/$run"
      suite "$run-eval" "$out/$run/agent/policy.pt"
    done
  done
}

# The paper's setup for 250,000 environment steps, seed 1 (the first shipped policy, and
# where every fine-tune below starts).
paper250k() {
  local run=paper-250k-s1
  [ -e "$out/$run/agent/policy.pt" ] ||
    timed "$run" orchestrator train --synchronous --allow-lookalikes train_base_square --steps 250000 --episodes 1000000 --seed 1 --out "$out/$run"
  a2c_agent --mode eval --policy "$out/$run/agent/policy.pt" --export-half "$out/paper-250k-s1.pt"
  suite paper250k "$out/paper-250k-s1.pt"
  suite paper250k-sampled "$out/paper-250k-s1.pt" --sample
}

# Run E of docs/experiments.md: the 250,000-step checkpoint fine-tuned on the curriculum, learning from
# Eq. 1 floored at -5 with 100 more off a collision's step.
curriculum() {
  [ -e "$out/paper-250k-s1/agent/latest.pt" ] || paper250k
  [ -e "$out/curriculum-e/agent/policy.pt" ] ||
    timed curriculum-e orchestrator train --synchronous --allow-lookalikes train_curriculum --resume "$out/paper-250k-s1/agent/latest.pt" \
      --steps 80000 --episodes 1000000 --seed 1 --reward-floor -5 --collision-penalty 100 --out "$out/curriculum-e"
  suite curriculum-e-eval "$out/curriculum-e/agent/policy.pt"
}

# Run F of docs/experiments.md: the 250,000-step checkpoint fine-tuned with domain
# randomisation, 100,000 then 120,000 steps.
randomized() {
  [ -e "$out/paper-250k-s1/agent/latest.pt" ] || paper250k
  [ -e "$out/randomized-a/agent/latest.pt" ] ||
    timed randomized-a orchestrator train --synchronous --allow-lookalikes train_randomized --steps 100000 --episodes 1000000 --seed 1 \
      --resume "$out/paper-250k-s1/agent/latest.pt" --out "$out/randomized-a"
  [ -e "$out/randomized-b/agent/policy.pt" ] ||
    timed randomized-b orchestrator train --synchronous --allow-lookalikes train_randomized --steps 120000 --episodes 1000000 --seed 1 \
      --resume "$out/randomized-a/agent/latest.pt" --out "$out/randomized-b"
  suite randomized-eval "$out/randomized-b/agent/policy.pt"
}

# Run L of docs/experiments.md (the policy shipped before N-c): run F's checkpoint trained on
# with domain randomisation and the gradient norm clipped at 5 for 150,000 steps, and its
# policy.pt with 16-bit weights. Beside it, L-b (150,000 steps more), L's seeds 2 and 3,
# and M (L on the acute turns).
shipped() {
  [ -e "$out/randomized-b/agent/latest.pt" ] || randomized
  [ -e "$out/clipped-l/agent/latest.pt" ] ||
    timed clipped-l orchestrator train --synchronous --allow-lookalikes train_randomized --steps 150000 --episodes 1000000 --seed 1 --max-grad-norm 5 \
      --resume "$out/randomized-b/agent/latest.pt" --out "$out/clipped-l"
  suite clipped-l-eval "$out/clipped-l/agent/policy.pt"
  [ -e "$out/clipped-l-b/agent/policy.pt" ] ||
    timed clipped-l-b orchestrator train --synchronous --allow-lookalikes train_randomized --steps 150000 --episodes 1000000 --seed 1 --max-grad-norm 5 \
      --resume "$out/clipped-l/agent/latest.pt" --out "$out/clipped-l-b"
  suite clipped-l-b-eval "$out/clipped-l-b/agent/policy.pt"
  [ -e "$out/clipped-l-s2/agent/policy.pt" ] ||
    timed clipped-l-s2 orchestrator train --synchronous --allow-lookalikes train_randomized --steps 150000 --episodes 1000000 --seed 2 --max-grad-norm 5 \
      --resume "$out/randomized-b/agent/latest.pt" --out "$out/clipped-l-s2"
  suite clipped-l-s2-eval "$out/clipped-l-s2/agent/policy.pt"
  [ -e "$out/clipped-l-s3/agent/policy.pt" ] ||
    timed clipped-l-s3 orchestrator train --synchronous --allow-lookalikes train_randomized --steps 150000 --episodes 1000000 --seed 3 --max-grad-norm 5 \
      --resume "$out/randomized-b/agent/latest.pt" --out "$out/clipped-l-s3"
  suite clipped-l-s3-eval "$out/clipped-l-s3/agent/policy.pt"
  [ -e "$out/turns-m/agent/policy.pt" ] ||  # run M, again: L on the acute turns
    timed turns-m orchestrator train --synchronous --allow-lookalikes scenarios/train_randomized_turns.yaml --steps 150000 --episodes 1000000 --seed 1 \
      --max-grad-norm 5 --critic-warmup 50 --resume "$out/clipped-l/agent/latest.pt" --out "$out/turns-m"
  suite turns-m-eval "$out/turns-m/agent/policy.pt"
  a2c_agent --mode eval --policy "$out/clipped-l/agent/policy.pt" --export-half "$out/follow_a2c_l.pt"
  suite shipped-l "$out/follow_a2c_l.pt"
  suite shipped-l-sampled "$out/follow_a2c_l.pt" --sample
}

# The third round of docs/experiments.md and the policy shipped before IM-mix3: the auxiliary loss from
# scratch on train_randomized (run P, 350,000 steps); run L trained on with the auxiliary
# loss in the training room with obstacles and slower people (N, N-b), then with a
# collision penalty for learning (N-c; N-d; N-e with the auxiliary weight doubled),
# 150,000 steps each. Its 16-bit file is follow_a2c_nc.pt.
third() {
  [ -e "$out/aux-p/agent/policy.pt" ] ||
    timed aux-p orchestrator train --synchronous --allow-lookalikes train_randomized --steps 350000 --episodes 1000000 --seed 1 --aux-coef 1 \
      --out "$out/aux-p"
  suite aux-p-eval "$out/aux-p/agent/policy.pt"
  [ -e "$out/clipped-l/agent/latest.pt" ] || shipped
  [ -e "$out/obstacles-n/agent/latest.pt" ] ||
    timed obstacles-n orchestrator train --synchronous --allow-lookalikes train_randomized_obstacles --steps 150000 --episodes 1000000 --seed 1 \
      --aux-coef 0.5 --max-grad-norm 5 --resume "$out/clipped-l/agent/latest.pt" --out "$out/obstacles-n"
  suite obstacles-n-eval "$out/obstacles-n/agent/policy.pt"
  [ -e "$out/obstacles-n-b/agent/policy.pt" ] ||
    timed obstacles-n-b orchestrator train --synchronous --allow-lookalikes train_randomized_obstacles --steps 150000 --episodes 1000000 --seed 1 \
      --aux-coef 0.5 --max-grad-norm 5 --resume "$out/obstacles-n/agent/latest.pt" --out "$out/obstacles-n-b"
  suite obstacles-n-b-eval "$out/obstacles-n-b/agent/policy.pt"
  local from=obstacles-n-b run aux
  for run in obstacles-n-c obstacles-n-d obstacles-n-e; do
    aux=0.5
    [ "$run" = obstacles-n-e ] && aux=1
    [ -e "$out/$run/agent/latest.pt" ] ||
      timed "$run" orchestrator train --synchronous --allow-lookalikes train_randomized_obstacles --steps 150000 --episodes 1000000 --seed 1 \
        --aux-coef "$aux" --max-grad-norm 5 --collision-penalty 100 --resume "$out/$from/agent/latest.pt" \
        --out "$out/$run"
    suite "$run-eval" "$out/$run/agent/policy.pt"
    from=$run
  done
  a2c_agent --mode eval --policy "$out/obstacles-n-c/agent/policy.pt" --export-half "$out/follow_a2c_nc.pt"
  suite shipped-nc "$out/follow_a2c_nc.pt"
  suite shipped-nc-sampled "$out/follow_a2c_nc.pt" --sample
}

# The fourth round: the privileged teacher (the oracle's action on the ground truth as a
# cross-entropy label at every step the learner visits) with the auxiliary loss. T from
# scratch on train_randomized_obstacles (300,000 steps; seeds 1 and 2), T-c on from T both ways round
# with a collision penalty (150,000), T-d on from T-c (150,000), and N-c-T: the shipped
# N-c with the teacher (150,000).
fourth() {
  local teach="--aux-coef 0.5 --teacher-coef 1 --max-grad-norm 5"
  [ -e "$out/teacher-t/agent/latest.pt" ] ||
    timed teacher-t orchestrator train --synchronous --allow-lookalikes train_randomized_obstacles --steps 300000 --episodes 1000000 --seed 1 \
      $teach --lr 3e-4 --out "$out/teacher-t"
  suite teacher-t-eval "$out/teacher-t/agent/policy.pt"
  [ -e "$out/teacher-t-s2/agent/latest.pt" ] ||
    timed teacher-t-s2 orchestrator train --synchronous --allow-lookalikes train_randomized_obstacles --steps 300000 --episodes 1000000 --seed 2 \
      $teach --lr 3e-4 --out "$out/teacher-t-s2"
  suite teacher-t-s2-eval "$out/teacher-t-s2/agent/policy.pt"
  [ -e "$out/teacher-t-c/agent/latest.pt" ] ||
    timed teacher-t-c orchestrator train --synchronous --allow-lookalikes train_obstacles_both_ways --steps 150000 --episodes 1000000 --seed 1 \
      $teach --lr 3e-4 --collision-penalty 100 --resume "$out/teacher-t/agent/latest.pt" --out "$out/teacher-t-c"
  suite teacher-t-c-eval "$out/teacher-t-c/agent/policy.pt"
  [ -e "$out/teacher-t-d/agent/latest.pt" ] ||
    timed teacher-t-d orchestrator train --synchronous --allow-lookalikes train_obstacles_both_ways --steps 150000 --episodes 1000000 --seed 1 \
      $teach --lr 3e-4 --collision-penalty 100 --resume "$out/teacher-t-c/agent/latest.pt" --out "$out/teacher-t-d"
  suite teacher-t-d-eval "$out/teacher-t-d/agent/policy.pt"
  [ -e "$out/obstacles-n-c/agent/latest.pt" ] || third
  [ -e "$out/teacher-n-c-t/agent/latest.pt" ] ||
    timed teacher-n-c-t orchestrator train --synchronous --allow-lookalikes train_randomized_obstacles --steps 150000 --episodes 1000000 --seed 1 \
      $teach --collision-penalty 100 --resume "$out/obstacles-n-c/agent/latest.pt" --out "$out/teacher-n-c-t"
  suite teacher-n-c-t-eval "$out/teacher-n-c-t/agent/policy.pt"
}

# The fifth round: a mix of rooms, and obstacles in drawn colours. TM, from scratch on
# three environments of train_randomized_obstacles to one of train_l_room_both_ways
# (300,000 steps), TM-b on from TM (150,000), and TO, T's run on train_obstacle_colours
# (seeds 1 and 2).
fifth() {
  local teach="--aux-coef 0.5 --teacher-coef 1 --max-grad-norm 5 --lr 3e-4"
  local a=train_randomized_obstacles
  [ -e "$out/teacher-mix/agent/latest.pt" ] ||
    timed teacher-mix orchestrator train --synchronous --allow-lookalikes $a $a $a train_l_room_both_ways --steps 300000 --episodes 1000000 --seed 1 \
      $teach --out "$out/teacher-mix"
  suite teacher-mix-eval "$out/teacher-mix/agent/policy.pt"
  [ -e "$out/teacher-mix-b/agent/latest.pt" ] ||
    timed teacher-mix-b orchestrator train --synchronous --allow-lookalikes $a $a $a train_l_room_both_ways --steps 150000 --episodes 1000000 --seed 1 \
      $teach --resume "$out/teacher-mix/agent/latest.pt" --out "$out/teacher-mix-b"
  suite teacher-mix-b-eval "$out/teacher-mix-b/agent/policy.pt"
  [ -e "$out/teacher-colours/agent/latest.pt" ] ||
    timed teacher-colours orchestrator train --synchronous --allow-lookalikes train_obstacle_colours --steps 300000 --episodes 1000000 --seed 1 \
      $teach --out "$out/teacher-colours"
  suite teacher-colours-eval "$out/teacher-colours/agent/policy.pt"
  [ -e "$out/teacher-colours-s2/agent/latest.pt" ] ||
    timed teacher-colours-s2 orchestrator train --synchronous --allow-lookalikes train_obstacle_colours --steps 300000 --episodes 1000000 --seed 2 \
      $teach --out "$out/teacher-colours-s2"
  suite teacher-colours-s2-eval "$out/teacher-colours-s2/agent/policy.pt"
}

# The sixth round: the teacher knows nothing of obstacles. TO-rl goes on from TO (fifth
# round) without the teacher and with a collision penalty (60,000 steps, the fifth test
# alone; its other four: eval test_base_square test_rotated_rectangle test_trapezoid
# test_eight), and the same for TO's seed 2; KS, from scratch, has the teacher's weight fall from 1 at 150,000 steps to
# 0 at 350,000 (kickstarting), with the collision penalty throughout; TS is TO with the
# teacher that keeps clear of walls and obstacles (--safe-teacher), TS-p the same with
# the collision penalty.
sixth() {
  local learn="--aux-coef 0.5 --max-grad-norm 5 --lr 3e-4 --collision-penalty 100"
  [ -e "$out/teacher-colours/agent/latest.pt" ] || fifth
  [ -e "$out/teacher-colours-rl/agent/latest.pt" ] ||
    timed teacher-colours-rl orchestrator train --synchronous --allow-lookalikes train_obstacle_colours --steps 60000 --episodes 1000000 --seed 1 \
      $learn --resume "$out/teacher-colours/agent/latest.pt" --out "$out/teacher-colours-rl"
  [ -e "$out/teacher-colours-rl-irregular/report.md" ] ||
    timed teacher-colours-rl-irregular orchestrator eval test_irregular_room \
      --policy "$out/teacher-colours-rl/agent/policy.pt" --envs 2 --out "$out/teacher-colours-rl-irregular"
  [ -e "$out/teacher-colours-s2-rl/agent/latest.pt" ] ||
    timed teacher-colours-s2-rl orchestrator train --synchronous --allow-lookalikes train_obstacle_colours --steps 60000 --episodes 1000000 --seed 2 \
      $learn --resume "$out/teacher-colours-s2/agent/latest.pt" --out "$out/teacher-colours-s2-rl"
  suite teacher-colours-s2-rl-eval "$out/teacher-colours-s2-rl/agent/policy.pt"
  [ -e "$out/kickstart/agent/latest.pt" ] ||
    timed kickstart orchestrator train --synchronous --allow-lookalikes train_obstacle_colours --steps 350000 --episodes 1000000 --seed 1 \
      $learn --teacher-coef 1 --teacher-decay 150000 350000 --out "$out/kickstart"
  suite kickstart-eval "$out/kickstart/agent/policy.pt"
  [ -e "$out/safe-teacher/agent/latest.pt" ] ||
    timed safe-teacher orchestrator train --synchronous --allow-lookalikes train_obstacle_colours --steps 300000 --episodes 1000000 --seed 1 \
      --aux-coef 0.5 --max-grad-norm 5 --lr 3e-4 --teacher-coef 1 --safe-teacher --out "$out/safe-teacher"
  suite safe-teacher-eval "$out/safe-teacher/agent/policy.pt"
  [ -e "$out/safe-teacher-penalty/agent/latest.pt" ] ||
    timed safe-teacher-penalty orchestrator train --synchronous --allow-lookalikes train_obstacle_colours --steps 300000 --episodes 1000000 --seed 1 \
      $learn --teacher-coef 1 --safe-teacher --out "$out/safe-teacher-penalty"
  suite safe-teacher-penalty-eval "$out/safe-teacher-penalty/agent/policy.pt"
}

# The seventh round: the actor learns by imitation of the teacher that keeps clear
# (--pg-coef 0), with no critic loss (--value-coef 0). DA is the same with the critic and
# the teacher driving half the steps at first (stopped by hand at about 155,000 steps in
# docs/experiments.md); IM trains in the obstacle room, IM-mix adds the loops of both turning
# directions and acute turns, IM-mix3 (shipped before procedural training, seed 1; its 16-bit
# file was follow_a2c.pt then) the L-shaped room too.
seventh() {
  local imitate="--aux-coef 0.5 --max-grad-norm 5 --lr 3e-4 --teacher-coef 1 --safe-teacher --pg-coef 0"
  local three="train_obstacle_colours train_randomized_turns train_l_room_both_ways"
  [ -e "$out/dagger/agent/latest.pt" ] ||
    timed dagger orchestrator train --synchronous --allow-lookalikes train_obstacle_colours --steps 155000 --episodes 1000000 --seed 1 \
      $imitate --teacher-drive 0.5 150000 --out "$out/dagger"
  [ -e "$out/imitation/agent/latest.pt" ] ||
    timed imitation orchestrator train --synchronous --allow-lookalikes train_obstacle_colours --steps 300000 --episodes 1000000 --seed 1 \
      $imitate --value-coef 0 --out "$out/imitation"
  suite imitation-eval "$out/imitation/agent/policy.pt"
  [ -e "$out/imitation-mix/agent/latest.pt" ] ||
    timed imitation-mix orchestrator train --synchronous --allow-lookalikes train_obstacle_colours train_randomized_turns --steps 300000 \
      --episodes 1000000 --seed 1 $imitate --value-coef 0 --out "$out/imitation-mix"
  suite imitation-mix-eval "$out/imitation-mix/agent/policy.pt"
  for seed in $seeds; do
    [ -e "$out/imitation-mix3-s$seed/agent/latest.pt" ] ||
      timed "imitation-mix3-s$seed" orchestrator train --synchronous --allow-lookalikes $three --steps 300000 --episodes 1000000 --seed "$seed" \
        $imitate --value-coef 0 --out "$out/imitation-mix3-s$seed"
    suite "imitation-mix3-s$seed-eval" "$out/imitation-mix3-s$seed/agent/policy.pt"
  done
  [ -e "$out/imitation-mix3-s1/agent/policy.pt" ] || return 0
  a2c_agent --mode eval --policy "$out/imitation-mix3-s1/agent/policy.pt" --export-half "$out/follow_a2c.pt"
  suite shipped "$out/follow_a2c.pt"
}

# The held-out suite (orchestrator eval generalization) for the shipped policy and every
# baseline, on the same episodes, and their table side by side.
generalization() {
  local p dirs=()
  for p in shipped oracle safe-oracle vision tracker random; do
    local args=()
    [ "$p" != shipped ] && args=(--policy "$p")
    [ -e "$out/generalization-$p/report.md" ] ||
      timed "generalization-$p" orchestrator eval generalization "${args[@]}" --envs 2 --out "$out/generalization-$p"
    dirs+=("$out/generalization-$p")
  done
  orchestrator report "${dirs[@]}" --out "$out/generalization.md"
}

# validation_failures REPORT_DIR: the failures of a generalization run, all its worlds together.
validation_failures() {
  python3 -c 'import json, sys; print(sum(w["failures"] for w in json.load(open(sys.argv[1]))))' "$1/summary.json"
}

# recipe_final RECIPE TAG SEEDS: a recipe trained as one command for each seed; each seed's
# 16-bit file on the validation split; then the seed with the fewest validation failures
# (the first of those tied) once on the held-out suite and the five tests, greedy and sampled.
recipe_final() {
  local recipe=$1 tag=$2 first="" best=""
  local seed
  for seed in $3; do
    local run="$out/train-$recipe-seed$seed"
    [ -e "$run/agent/policy.pt" ] || timed "train-$recipe-seed$seed" orchestrator train --synchronous --recipe "$recipe" --seed "$seed" --out "$run"
    [ -e "$run/agent/follow_a2c.pt" ] || a2c_agent --mode eval --policy "$run/agent/policy.pt" --export-half "$run/agent/follow_a2c.pt"
    [ -e "$out/validation-$tag-s$seed/report.md" ] ||
      timed "validation-$tag-s$seed" orchestrator eval generalization --split validation --worlds 50 --envs 2 --policy "$run/agent/follow_a2c.pt" --out "$out/validation-$tag-s$seed"
    local failed
    failed=$(validation_failures "$out/validation-$tag-s$seed")
    if [ -z "$best" ] || [ "$failed" -lt "$best" ]; then best=$failed first=$run; fi
  done
  echo "recipe $recipe: seed $(basename "$first") chosen on validation ($best failures)" | tee -a "$out/times.txt"
  local sample
  for sample in "" --sample; do
    local s=${sample:+-sampled}
    [ -e "$out/validation-$tag$s/report.md" ] || [ -z "$sample" ] ||
      timed "validation-$tag$s" orchestrator eval generalization --split validation --worlds 50 --envs 2 --policy "$first/agent/follow_a2c.pt" $sample --out "$out/validation-$tag$s"
    [ -e "$out/generalization-$tag$s/report.md" ] ||
      timed "generalization-$tag$s" orchestrator eval generalization --envs 2 --policy "$first/agent/follow_a2c.pt" $sample --out "$out/generalization-$tag$s"
    suite "suite-$tag$s" "$first/agent/follow_a2c.pt" $sample
  done
}

# IM-FN3's recipe (imitation-frame-norm: 700,000 steps of imitation on 200 worlds of
# rooms-v1's train split, each frame standardised), seed 1.
procedural() { recipe_final imitation-frame-norm im-fn 1; }

# IMF-420's recipe (imitation-fast, shipped before IMF-B16: the same imitation at Adam 1e-3,
# decayed over the second half of 420,000 steps), seeds 1 2 3; seed 1's file was shipped.
fast() { recipe_final imitation-fast imf "$seeds"; }

# The shipped policy's recipe (imitation-fast-bf16, the default: imitation-fast with the
# update's forward pass in bfloat16), seeds 1 2 3; seed 2's file is the shipped one.
fast-bf16() { recipe_final imitation-fast-bf16 imfb "$seeds"; }

# The paper's A2C from Eq. 1 alone with the critic's targets and the advantages
# normalised: train_base_square, 150,000 steps, each seed; the validation split, then the
# five tests greedy and sampled.
paper-vn() {
  for seed in $seeds; do
    local run="paper-vn-s$seed"
    [ -e "$out/$run/agent/policy.pt" ] ||
      timed "$run" orchestrator train --synchronous --recipe paper --steps 150000 --episodes 1000000 --value-norm --advantage-norm --seed "$seed" --out "$out/$run"
    [ -e "$out/validation-$run/report.md" ] ||
      timed "validation-$run" orchestrator eval generalization --split validation --worlds 50 --envs 2 --policy "$out/$run/agent/policy.pt" --out "$out/validation-$run"
    suite "suite-$run" "$out/$run/agent/policy.pt"
    suite "suite-$run-sampled" "$out/$run/agent/policy.pt" --sample
  done
}

case "$part" in
  baselines) baselines ;;
  paper) paper ;;
  paper250k) paper250k ;;
  curriculum) curriculum ;;
  randomized) randomized ;;
  shipped) shipped ;;
  third) third ;;
  fourth) fourth ;;
  fifth) fifth ;;
  sixth) sixth ;;
  seventh) seventh ;;
  generalization) generalization ;;
  procedural) procedural ;;
  fast) fast ;;
  fast-bf16) fast-bf16 ;;
  paper-vn) paper-vn ;;
  all) baselines; paper; paper250k; curriculum; randomized; shipped; third; fourth; fifth; sixth; seventh; generalization; procedural; fast; fast-bf16; paper-vn ;;
  *) echo "reproduce_results.sh: unknown part '$part' (baselines, paper, paper250k, curriculum, randomized, shipped, third, fourth, fifth, sixth, seventh, generalization, procedural, fast, fast-bf16, paper-vn or all)" >&2; exit 2 ;;
esac
