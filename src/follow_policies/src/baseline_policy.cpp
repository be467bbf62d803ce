// baseline_policy: the non-learned policies, over the same topics as the learned one,
// for one environment or several (--namespace /env0,/env1,...).
// For every step whose observation (camera frame, odometry, person pose, and the reward
// monitor's answer, step 0 included) is complete and still running, it publishes one of
// the paper's three actions on cmd_vel. Parts pair by exact time stamp; the simulation
// clock runs on across episodes, so a late part of the last episode pairs with nothing.
//   oracle: turns toward the ground-truth person, walks when farther than 2 m (the upper
//           bound, and the check that a scenario is feasible at all);
//   safe-oracle: the same, keeping clear of the walls and obstacles of each environment's
//           world (--world FILE[,FILE...]): the teacher of `orchestrator train --safe-teacher`;
//           either with --lead S, where it would turn either way (the person close and
//           nearly straight ahead), turns toward where they will be S seconds on, at the
//           velocity they kept over the last step (`--teacher-lead` of training);
//   vision: OpenCV's HOG person detector on the camera frame and the oracle's rule on its
//           estimate of bearing and distance;
//   tracker: a colour tracker of the person, learnt from the first frame of each episode
//           (where the protocol puts them), re-detecting with HOG when lost, and the
//           oracle's rule on its estimate (what a user without learning would run);
//   random: a uniformly random action each step, seeded per episode (the floor);
//   replay: the actions another run logged (--actions RUN/actions.jsonl), episode by
//           episode, to check that the same seed and actions give the same observations.
// With --episode-log FILE every finished episode's record (hash of frames and rewards,
// actions) is appended there.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <random>

#include "follow_dds/participant.hpp"
#include "follow_dds/waiter.hpp"
#include "follow_node/env_link.hpp"
#include "follow_node/node_main.hpp"
#include "follow_node/shutdown.hpp"
#include "follow_episode/actions.hpp"
#include "follow_episode/random.hpp"
#include "follow_policies/clearance.hpp"
#include "follow_policies/oracle.hpp"
#include "follow_policies/tracker.hpp"
#include "follow_policies/vision.hpp"

namespace {

namespace dds = follow::dds;
using namespace std::chrono_literals;

struct Env {
  std::unique_ptr<follow::node::EnvLink> link;
  std::unique_ptr<follow::policies::VisionFollower> vision;
  std::unique_ptr<follow::policies::ColourTracker> tracker;
  std::optional<follow::policies::ClearanceMap> map;  // safe-oracle: its world's walls and obstacles
  follow::policies::PersonLead lead;                  // oracle, safe-oracle: where they aim
  std::mt19937_64 rng;
};

class BaselinePolicy {
 public:
  BaselinePolicy(dds::Participant& p, std::string kind, const std::vector<std::string>& namespaces,
                 const follow::policies::TrackerOptions& camera, const std::string& episode_log, const std::string& actions,
                 const std::vector<std::string>& worlds, double lead)
      : kind_(std::move(kind)) {
    if (!episode_log.empty()) log_ = std::make_unique<follow::node::EpisodeLog>(episode_log);
    if (kind_ == "replay") replay_ = follow::node::read_episode_log(actions);
    std::vector<follow::policies::ClearanceMap> maps;
    if (kind_ == "safe-oracle") maps = follow::policies::load_clearance_maps(worlds, namespaces.size(), "--world");
    for (const auto& ns : namespaces) {
      Env e;
      e.lead = follow::policies::PersonLead(lead);
      // The vision follower sees the camera alone; the oracle reads the ground truth.
      const bool truth = kind_ == "oracle" || kind_ == "safe-oracle";
      e.link = std::make_unique<follow::node::EnvLink>(p, ns, follow::node::EnvLinkOptions{"policy", truth});
      if (!maps.empty()) e.map.emplace(std::move(maps[envs_.size()]));
      if (kind_ == "vision")
        e.vision = std::make_unique<follow::policies::VisionFollower>(follow::policies::VisionOptions{camera.horizontal_fov});
      if (kind_ == "tracker") e.tracker = std::make_unique<follow::policies::ColourTracker>(camera);
      e.link->add_to(waiter_);
      envs_.push_back(std::move(e));
    }
  }

  int spin() {
    while (!follow::node::shutdown_requested()) {
      waiter_.wait(100ms);
      for (auto& e : envs_) {
        for (const auto& step : e.link->poll()) act(e, step);
        e.link->report();
      }
    }
    for (auto& e : envs_) e.link->report_stopping();
    return 0;
  }

 private:
  void act(Env& e, const follow::node::PolicyStep& s) {
    if (!s.running) {
      if (log_ && s.finished) log_->append(*s.finished);
      return;
    }
    if (s.episode != e.link->episode() || s.attempt != e.link->attempt()) return;  // not this episode's
    if (s.step == 0) {  // a new episode: its own random stream
      e.rng = follow::episode::component_rng(s.seed, s.episode * 1000u + s.attempt, "policy.random");
      if (e.vision) e.vision->reset();
      if (e.tracker) e.tracker->reset();
    }
    int a = 0;
    auto aim = [&] {  // the oracles' point to follow, fed once a step
      return e.lead(static_cast<double>(s.time_ns) * 1e-9, *s.robot, Eigen::Vector3d(s.person->x, s.person->y, 0.0),
                    s.step == 0);
    };
    if (kind_ == "oracle") {
      a = follow::policies::oracle_action(*s.robot, aim());
    } else if (e.map) {
      a = follow::policies::safe_oracle_action(*s.robot, aim(), *e.map);
    } else if (e.vision) {
      const auto d = e.vision->detect(s.image.rgb.data(), static_cast<int>(s.image.width),
                                      static_cast<int>(s.image.height));
      a = e.vision->action(d);
      if (std::getenv("FOLLOW_POLICY_TRACE"))
        std::fprintf(stderr, "%s t=%lld step=%u person %s bearing=%.2f distance=%.2f score=%.2f action=%d\n",
                     e.link->ros_namespace().c_str(), static_cast<long long>(s.time_ns), s.step,
                     d ? "seen" : "not seen", d ? d->bearing : 0.0, d ? d->distance : 0.0, d ? d->score : 0.0, a);
    } else if (e.tracker) {
      const auto t = e.tracker->observe(s.image.rgb.data(), static_cast<int>(s.image.width),
                                        static_cast<int>(s.image.height));
      a = e.tracker->action(t);
      if (std::getenv("FOLLOW_POLICY_TRACE"))
        std::fprintf(stderr, "%s t=%lld step=%u person %s bearing=%.2f distance=%.2f%s area=%d action=%d\n",
                     e.link->ros_namespace().c_str(), static_cast<long long>(s.time_ns), s.step,
                     t ? (t->reacquired ? "found again" : "tracked") : "lost", t ? t->bearing : 0.0,
                     t ? t->distance : 0.0, t && t->feet_visible ? " (feet)" : "", t ? t->area : 0, a);
    } else if (kind_ == "replay") {
      const auto it = replay_.find(s.episode);
      const std::size_t i = s.step;  // the action taken at step k is the episode's k-th
      if (it == replay_.end() || i >= it->second.actions.size()) {
        // The episode went on longer than the logged one: it has diverged already (the
        // check will say so); walk on.
        std::fprintf(stderr, "baseline_policy: the action log has no action %zu for episode %u: diverged\n", i,
                     s.episode);
        a = 0;
      } else {
        a = it->second.actions[i] - '0';
      }
    } else {
      a = static_cast<int>(e.rng() % 3);
    }
    e.link->act(follow::episode::kPaperActions[a].linear, follow::episode::kPaperActions[a].angular, a);
    if (std::getenv("FOLLOW_POLICY_TRACE") && s.robot)
      std::fprintf(stderr, "%s t=%lld robot=(%.3f,%.3f,%.3f) person=(%.3f,%.3f) action=%d\n",
                   e.link->ros_namespace().c_str(), static_cast<long long>(s.time_ns), s.robot->x, s.robot->y,
                   s.robot->yaw, s.person->x, s.person->y, a);
  }

  std::string kind_;
  std::unique_ptr<follow::node::EpisodeLog> log_;
  std::map<std::uint32_t, follow::node::EpisodeRecord> replay_;
  dds::Waiter waiter_;
  std::vector<Env> envs_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"baseline_policy: the oracle, vision, tracker and random followers over DDS"};
  std::string kind = "oracle";
  follow::node::NodeFlags flags{"baseline_policy", {}, {}, "default", {}};
  double hfov_deg = 58.0;
  follow::policies::TrackerOptions tracker;
  std::string episode_log, actions;
  std::vector<std::string> worlds;
  double lead = 0.0;
  app.add_option("--lead", lead,
                 "oracle, safe-oracle: with the person close and nearly straight ahead, turn toward where they will be "
                 "this many seconds on, at the velocity they kept over the last step (0: the plain oracle)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 5.0));
  app.add_option("--world", worlds, "safe-oracle: the world file of each environment (one for all, or one per namespace)")
      ->delimiter(',')
      ->check(CLI::ExistingFile);
  app.add_option("--kind", kind, "oracle | safe-oracle | vision | tracker | random | replay")
      ->capture_default_str()
      ->check(CLI::IsMember({"oracle", "safe-oracle", "vision", "tracker", "random", "replay"}));
  app.add_option("--episode-log", episode_log, "append each finished episode's record (hash, actions) here");
  app.add_option("--actions", actions, "replay: the episode log whose actions to play")->check(CLI::ExistingFile);
  app.add_option("--hfov-deg", hfov_deg, "vision: the camera's horizontal field of view")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 179.0));
  app.add_option("--camera-height", tracker.camera_height, "tracker: the camera's optical centre above the floor, m")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 5.0));
  app.add_option("--start-distance", tracker.start_distance, "tracker: how far ahead the person stands in an episode's first frame, m")
      ->capture_default_str()
      ->check(CLI::Range(0.5, 10.0));
  app.add_flag("!--no-hog", tracker.hog_redetect, "tracker: do not propose boxes with HOG while the person is lost");
  follow::node::add_node_flags(app, flags, true);
  CLI11_PARSE(app, argc, argv);
  if (flags.namespaces.empty()) flags.namespaces.push_back("/");
  return follow::node::run_node(flags, true, [&](follow::dds::Participant& p) {
    if (kind == "replay" && actions.empty()) throw std::runtime_error("--kind replay needs --actions FILE");
    if (kind == "safe-oracle" && worlds.empty()) throw std::runtime_error("--kind safe-oracle needs --world FILE");
    tracker.horizontal_fov = hfov_deg * M_PI / 180.0;
    if (lead > 0.0 && kind != "oracle" && kind != "safe-oracle")
      throw std::runtime_error("--lead is the oracle's and the safe oracle's, not --kind " + kind + "'s");
    BaselinePolicy node(p, kind, flags.namespaces, tracker, episode_log, actions, worlds, lead);
    return node.spin();
  });
}
