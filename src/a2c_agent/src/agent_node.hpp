#pragma once
// a2c_agent's node: the learned policy over DDS for one environment or several. The
// learner and the policy are in a2c.hpp and model.hpp; this is what talks to the graph.
#include <memory>
#include <string>
#include <vector>

#include "a2c_agent/config.hpp"
#include "follow_dds/participant.hpp"

namespace follow::a2c {

struct Options {
  std::string mode = "train";
  std::string out;       // train: checkpoints and train_log.csv
  std::string policy;    // eval: the policy file
  std::string resume;    // train: a checkpoint to go on from
  std::string episode_log;  // append each finished episode's record here
  bool sample = false;   // eval: sample instead of greedy
  int act_groups = 0;    // eval: groups of environments inferred in turn (0: 2 from 4 environments, else 1)
  TrainingOptions training;
};

/// Serves every namespace until shutdown is requested; 0 when it stopped cleanly. Throws
/// std::runtime_error with one line on a policy file, world or frame it cannot use.
int run_agent(dds::Participant& participant, const std::vector<std::string>& namespaces, const Options& options);

}  // namespace follow::a2c
