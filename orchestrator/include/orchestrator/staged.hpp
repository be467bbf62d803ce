#pragma once
// A staged recipe run: each stage an `orchestrator train` of its own, in its own run
// directory under the recipe's, resumed from the last checkpoint of the stage before.
#include <string>
#include <vector>

#include "orchestrator/recipes.hpp"

namespace follow::orchestrator {

/// Runs staged recipe `r` for the user's words (the words after `train`, --recipe taken
/// out), skipping the stages RECIPE_DIR/stages.json records as finished; returns the exit
/// code (130 when interrupted). Throws std::runtime_error, before starting anything, for a
/// bad flag of the recipe's own or a stage left unfinished by an earlier run.
int run_staged_recipe(const Recipe& r, const std::vector<std::string>& user, const FlagArity& arity);

}  // namespace follow::orchestrator
