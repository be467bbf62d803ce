#pragma once
// The episodes a recorded bag holds, as the episode log (actions.jsonl) of the run would
// have them: for `orchestrator replay BAG`. Each finished episode's steps and observation
// hash come from its camera frames and rewards paired by stamp (the hash the policy
// computes from what it receives), its actions from the cmd_vel messages of its time span
// in order (forward when the command does not turn, left when it turns left, right when
// right: the paper's three actions), its seed and scenario from the episode control.
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <string>

#include "follow_episode/episode_log.hpp"

namespace follow::orchestrator {

struct BagEpisodes {
  std::map<std::uint32_t, episode::EpisodeRecord> episodes;  ///< finished ones, latest attempt
  std::set<std::string> scenarios;                           ///< named by the episode control
  std::set<std::uint64_t> seeds;
  std::uint64_t messages = 0;
  bool complete = true;  ///< false: the file stops inside a record (its recorder was killed)
};

/// True when `path` is a bag directory (what replay takes in place of a run directory).
bool is_bag(const std::filesystem::path& path);

/// Reads the bag directory (or MCAP file) `bag`; throws std::runtime_error naming the
/// file and what is wrong.
BagEpisodes bag_episodes(const std::filesystem::path& bag);

}  // namespace follow::orchestrator
