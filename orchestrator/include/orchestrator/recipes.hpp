#pragma once
// Training recipes: named command lines for `orchestrator train`. A recipe is the flags
// that made a policy; the user's own flags override its flags, and scenarios the user
// names join its own. A staged recipe is several such command lines, each stage resumed
// from the last checkpoint of the one before, each in its own run directory under the
// recipe's. `orchestrator train` with no scenario and no recipe trains the default recipe,
// the one that made the shipped policy; the paper's setup is `--recipe paper`.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace follow::orchestrator {

/// One stage of a staged recipe.
struct RecipeStage {
  std::string name;  ///< its run directory under the recipe's --out, and what the progress calls it
  /// Its flags, as Recipe::groups; --steps, --out and (after the first) --resume are the driver's.
  std::vector<std::vector<std::string>> groups;
  long steps = 0;  ///< its share of the recipe's budget
  /// After the first stage: the teacher's weight falls linearly to 0 between these fractions
  /// of the stage's own steps (--teacher-decay from the checkpoint it resumes). {0, 0}: none.
  double teacher_decay_from = 0, teacher_decay_to = 0;
  double steps_per_s = 0;  ///< measured on a 2-core machine
};

struct Recipe {
  std::string name;
  std::string method;   ///< what it is, in words: "imitation of the safe teacher (DAgger)", "A2C from Eq. 1"
  std::string summary;  ///< one line: what it trains on, how long
  /// What reports call the policy it makes, as they name a run's (training_method, a
  /// stage's after the one before): "imitation", "imitation then imitation+A2C", "A2C".
  std::string label;
  /// Its flags, one group a flag with its values; a group without a leading "-" is a
  /// scenario (kept whatever the user names).
  std::vector<std::vector<std::string>> groups;
  /// Training steps a second measured on a 2-core machine, and the steps it runs when not
  /// told otherwise (an episode budget: an estimate). 0 for a staged recipe: its stages
  /// carry their own steps and rates.
  double steps_per_s = 0;
  long typical_steps = 0;
  /// A staged recipe's stages, run one after the other (then `groups` is empty).
  std::vector<RecipeStage> stages;
  /// Where above 0: the learning rate is held for this fraction of the run's --steps (the
  /// user's or the recipe's), then falls linearly to 0 at its last step (--lr-decay, set from
  /// the budget, so that a longer or shorter run decays over its own end). 0: constant.
  double lr_decay_from = 0;
  /// Where its flags ask for the update in bfloat16 (--bf16-update): its rate on a CPU that
  /// cannot give it, where the learner updates in 32 bits (a2c::bf16_unavailable()). 0: the
  /// recipe asks for no bfloat16.
  double steps_per_s_32bit = 0;
  bool staged() const { return !stages.empty(); }
};

const std::vector<Recipe>& recipes();
/// The recipe `orchestrator train` uses when told neither a recipe nor a scenario: the one
/// that made the shipped policy, so reports label the shipped file with its `label`.
const Recipe& default_recipe();
/// The recipe of that name; throws std::runtime_error naming the known ones.
const Recipe& find_recipe(const std::string& name);
/// The recipes' names, ", " between them.
std::string recipe_names();

/// How many values follow flag `name` on the command line (0 for a switch); -1 for a
/// name the command does not know.
using FlagArity = std::function<int(const std::string& name)>;

/// `args` (the words after `train`) with the recipe's flags in front: each of its flag
/// groups the user does not give, and its scenarios. Takes "--recipe NAME" (or
/// "--recipe=NAME") out of `args`. Without it, the default recipe applies only when no
/// scenario, --train-worlds or --resume is named; `recipe` tells which applied ("" none).
/// Without --out, a recipe's run directory is runs/train-NAME-seedS (S the seed it trains).
std::vector<std::string> expand_recipe(const std::vector<std::string>& args, const FlagArity& arity,
                                       std::string& recipe);

/// The rate a single-stage recipe trains at here: its steps_per_s, or its 32-bit rate where it
/// asks for bfloat16 and this process cannot have it (`bf16_declined`: a2c::bf16_unavailable()
/// said why).
double recipe_rate(const Recipe& r, bool bf16_declined);

/// About how long one world of the train split takes to generate and check here (200 in 79.5 s,
/// 2026-12).
constexpr double kSecondsPerWorld = 0.5;

/// "about 25 min" for `steps` at the recipe's rate (recipe_rate), plus `worlds` generated at
/// kSecondsPerWorld each (by each stage of a staged recipe, its steps shared out as its stages' are).
std::string duration_estimate(const Recipe& r, long steps, int worlds, bool bf16_declined = false);

/// What `orchestrator train` says before a single-stage recipe starts, one line each: the
/// recipe and what it is, the command it expands to (`command`), and how long `steps` and
/// `worlds` take here (`steps_given`: the user set --steps; otherwise the budget is the
/// recipe's, in episodes as short as an untrained policy's). `bf16_why` is why this process
/// declines bfloat16 (a2c::bf16_unavailable()), "" where it does not: the estimate is then at
/// the recipe's 32-bit rate, and says why.
std::string recipe_start_message(const Recipe& r, const std::string& command, long steps, int worlds, bool steps_given,
                                 const std::string& bf16_why);

/// One stage of a staged recipe as it will run.
struct StagePlan {
  std::string name;
  std::string out;                ///< its run directory: the recipe's --out / the stage's name
  std::vector<std::string> args;  ///< the words after `train`, but --resume and --teacher-decay
  long steps = 0;
  double teacher_decay_from = 0, teacher_decay_to = 0;
};

/// The stages of staged recipe `r` for the user's words `user` (the words after `train`, with
/// --recipe taken out): each stage's flags with the user's in front of them winning, except
/// --out (the recipe's directory, default `runs/train-NAME-seedS`) and --steps (the
/// whole recipe's budget, shared out in the stages' proportions). Throws
/// std::runtime_error for a flag the driver sets itself (--resume, --teacher-decay).
std::vector<StagePlan> plan_stages(const Recipe& r, const std::vector<std::string>& user, const FlagArity& arity);

/// The words after `train` of stage `plan`, resuming from `checkpoint` (a later stage; ""
/// for the first) whose counters say `checkpoint_steps` environment steps.
std::vector<std::string> stage_command(const StagePlan& plan, const std::string& checkpoint,
                                       std::uint64_t checkpoint_steps);

}  // namespace follow::orchestrator
