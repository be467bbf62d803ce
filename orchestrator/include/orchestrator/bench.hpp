#pragma once
// orchestrator bench: the figures of every layer on this machine, in one table and JSON.
#include <filesystem>
#include <string>

namespace follow::orchestrator {

/// Runs each layer's benchmark tool, then oracle episodes through the graph at each count
/// of `env_list` ("1,2,4"), the shipped policy at 4 environments and `train_steps` of
/// training at 8; prints the table, writes OUT/bench.json. Throws naming what failed.
int run_bench(int episodes, const std::string& env_list, long train_steps, const std::filesystem::path& out);

}  // namespace follow::orchestrator
