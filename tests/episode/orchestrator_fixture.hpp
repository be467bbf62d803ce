#pragma once
// What the orchestrator's process tests share: a fixture that runs the orchestrator in a
// fresh folder, and the helpers that read what a run left and reach its processes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "common/files.hpp"
#include "common/processes.hpp"
#include "follow_dds/participant.hpp"
#include "follow_dds/process.hpp"
#include "follow_dds/topics.hpp"
#include "follow_msgs/msg/StepRewardPubSubTypes.h"
#include "follow_node/convert.hpp"
#include "reward_monitor/metrics.hpp"

namespace follow::testing {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// The step rewards of /env0 in a DDS domain of the test's choosing, heard before the run
// starts: a test acts on a run's processes at a step it names.
class StepListener {
 public:
  explicit StepListener(int domain)
      : participant_(options(domain)),
        rewards_(participant_.make_reader<follow_msgs::msg::StepRewardPubSubType>(
            "/env0/" + std::string(follow::topics::kStepReward), follow::dds::QosPreset::kDefault, 64)) {}
  /// Once `step` of `episode` is judged, sends `sig` to the children of `parent` named
  /// `comm`; the ones it reached (none if that step did not come within 60 s).
  std::vector<pid_t> signal_at(std::uint32_t episode, std::uint32_t step, pid_t parent, const std::string& comm,
                               int sig) {
    const auto deadline = std::chrono::steady_clock::now() + 60s;
    std::vector<pid_t> hit;
    follow_msgs::msg::StepReward r;
    while (hit.empty() && std::chrono::steady_clock::now() < deadline) {
      while (hit.empty() && rewards_.take(r))
        if (r.episode() == episode && r.step() == step)
          for (pid_t p : children_named(parent, comm))
            if (::kill(p, sig) == 0) hit.push_back(p);
      rewards_.wait_for_data(20ms);
    }
    return hit;
  }
  /// The latest stamp among the step rewards heard since (ns; -1 when none).
  std::int64_t latest_stamp_ns() {
    std::int64_t latest = -1;
    follow_msgs::msg::StepReward r;
    while (rewards_.take(r)) latest = std::max(latest, follow::node::to_ns(r.header().stamp()));
    return latest;
  }

 private:
  static follow::dds::ParticipantOptions options(int domain) {
    follow::dds::ParticipantOptions po;
    po.name = "test_listener";
    po.domain_id = domain;
    po.localhost_only = true;
    return po;
  }
  follow::dds::Participant participant_;
  follow::dds::Reader<follow_msgs::msg::StepRewardPubSubType> rewards_;
};

// The attempts on record for each episode of a run's CSV lines.
inline std::map<std::uint32_t, std::set<std::uint32_t>> attempts_of(const std::vector<follow::reward::EpisodeMetrics>& episodes) {
  std::map<std::uint32_t, std::set<std::uint32_t>> attempts;
  for (const auto& e : episodes) attempts[e.id.episode].insert(e.id.attempt);
  return attempts;
}

// The number after "key": in a JSON file (0 when it is not there).
inline std::uint64_t counter(const fs::path& json, const std::string& key) {
  const std::string s = slurp(json), k = "\"" + key + "\":";
  const auto at = s.find(k);
  return at == std::string::npos ? 0 : std::stoull(s.substr(at + k.size()));
}

// The states of an exits.csv where the policy acted, and those where it took the teacher's action.
inline std::pair<int, int> teacher_agreement(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // world,episode,step,in_view,distance,bearing,action,teacher,...
  int acted = 0, agreed = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string v; std::getline(ss, v, ',');) f.push_back(v);
    if (f.size() < 8 || f[6] == "-1") continue;
    ++acted;
    agreed += f[6] == f[7] ? 1 : 0;
  }
  return {acted, agreed};
}

class Orchestrator : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("orchestrator_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  /// The orchestrator with `args`, in the DDS domain it claims, or in `domain` when given.
  follow::proc::Child start(std::vector<std::string> args, std::optional<int> domain = std::nullopt) {
    args.insert(args.begin(), ORCHESTRATOR);
    follow::proc::SpawnOptions o;
    o.env = {"ROS_LOCALHOST_ONLY=1"};
    if (domain) o.env.push_back("ROS_DOMAIN_ID=" + std::to_string(*domain));
    return follow::proc::Child(args, o);
  }
  fs::path dir_;
};

}  // namespace follow::testing
