// bag_recorder: records the topics of one or more environments into a ROS 2 bag in MCAP
// storage, as `ros2 bag record` would: each message as the CDR bytes its writer sent,
// stamped with the environment's simulation time (the message's own header stamp where it
// has one, else the latest stamp seen in that environment), so that a bag plays back at
// simulated speed. It heartbeats on each environment's status topic with its readers and
// their matches, so that the orchestrator starts episodes only once it hears everything.
// SIGINT or SIGTERM: it drains what is still arriving, finishes the file and
// metadata.yaml, and exits 0.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "follow_bag/bag_writer.hpp"
#include "follow_dds/names.hpp"
#include "follow_dds/participant.hpp"
#include "follow_dds/raw.hpp"
#include "follow_dds/topics.hpp"
#include "follow_dds/waiter.hpp"
#include "follow_msgs/msg/ContactsPubSubTypes.h"
#include "follow_msgs/msg/EpisodeControlPubSubTypes.h"
#include "follow_msgs/msg/EpisodeMetricsPubSubTypes.h"
#include "follow_msgs/msg/PersonGaitPubSubTypes.h"
#include "follow_msgs/msg/StepRewardPubSubTypes.h"
#include "follow_node/node_main.hpp"
#include "follow_node/shutdown.hpp"
#include "follow_node/status.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "geometry_msgs/msg/TwistPubSubTypes.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "rosgraph_msgs/msg/ClockPubSubTypes.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"
#include "tf2_msgs/msg/TFMessagePubSubTypes.h"

namespace {

namespace dds = follow::dds;
namespace bag = follow::bag;
namespace node = follow::node;
namespace topics = follow::topics;
using namespace std::chrono_literals;

// One recorded topic of one environment, its reader type-erased.
struct Source {
  int topic = 0;
  std::size_t env = 0;
  bool stamped = false;
  std::function<bool(dds::RawSample&)> take;
  std::shared_ptr<void> reader;
};

class Recorder {
 public:
  Recorder(dds::Participant& participant, const std::vector<std::string>& namespaces, const std::string& out)
      : participant_(participant), bag_(out), last_stamp_(namespaces.size(), 0) {
    for (std::size_t k = 0; k < namespaces.size(); ++k) {
      const std::string& ns = namespaces[k];
      reporters_.push_back(std::make_unique<node::StatusReporter>(participant, "bag_recorder", ns));
      add<sensor_msgs::msg::ImagePubSubType>(k, ns, topics::kCameraImage, 1024);  // 50 MB of frames at most
      add<nav_msgs::msg::OdometryPubSubType>(k, ns, topics::kOdom);
      add<tf2_msgs::msg::TFMessagePubSubType>(k, ns, topics::kTf);
      add<geometry_msgs::msg::PoseStampedPubSubType>(k, ns, topics::kPersonPose);
      add<follow_msgs::msg::PersonGaitPubSubType>(k, ns, topics::kPersonGait);
      add<geometry_msgs::msg::TwistPubSubType>(k, ns, topics::kCmdVel);
      add<follow_msgs::msg::StepRewardPubSubType>(k, ns, topics::kStepReward);
      add<follow_msgs::msg::ContactsPubSubType>(k, ns, topics::kContacts);
      add<rosgraph_msgs::msg::ClockPubSubType>(k, ns, topics::kClock);
      add<follow_msgs::msg::EpisodeControlPubSubType>(k, ns, topics::kEpisodeControl);
      add<follow_msgs::msg::EpisodeMetricsPubSubType>(k, ns, topics::kEpisodeMetrics);
    }
  }

  int spin() {
    const auto t0 = std::chrono::steady_clock::now();
    while (!node::shutdown_requested()) {
      waiter_.wait(100ms);
      drain();
      report(node::NodeState::kRunning);
    }
    // What is still in flight: drain until 200 ms pass without a message (at most 2 s).
    const auto until = std::chrono::steady_clock::now() + 2s;
    auto quiet_since = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() < until && std::chrono::steady_clock::now() - quiet_since < 200ms) {
      waiter_.wait(20ms);
      if (drain() > 0) quiet_since = std::chrono::steady_clock::now();
    }
    report(node::NodeState::kStopping, "shutdown");
    bag_.close();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "bag_recorder: %llu messages on %zu topics, %.1f MB, in %s (%.0f s)\n",
                 static_cast<unsigned long long>(bag_.mcap().statistics().messages), bag_.topics().size(),
                 static_cast<double>(bag_.mcap().bytes()) / 1e6, bag_.dir().string().c_str(), s);
    return 0;
  }

 private:
  template <class PubSubType>
  void add(std::size_t env, const std::string& ns, const char* relative, int max_samples = 4096) {
    using Raw = dds::RawPubSubType<PubSubType>;
    const std::string name = dds::qualify_ros_name(ns, relative);
    // Every sample held until taken (KEEP_ALL): when this thread falls behind the receiving
    // one (a loaded machine), nothing is dropped from the reader's history. With keep last
    // 64 frames, a recorder starved of CPU for 3 s lost over half of a run's frames.
    auto qos = dds::reader_qos(dds::QosPreset::kDefault);
    dds::keep_all(qos, max_samples);
    auto reader = std::make_shared<dds::Reader<Raw>>(participant_.make_reader<Raw>(name, qos, "default"));
    waiter_.add(*reader);
    const std::string ros_type = dds::dds_to_ros_type(reader->type_name()).value_or(reader->type_name());
    Source s;
    s.topic = bag_.add_topic(name, ros_type, {true, false});
    s.env = env;
    s.stamped = bag::MessageDefinitions::interfaces().starts_with_stamp(ros_type);
    s.take = [r = reader.get()](dds::RawSample& out) { return r->take(out); };
    s.reader = reader;
    sources_.push_back(std::move(s));
  }

  std::size_t drain() {
    std::size_t n = 0;
    for (auto& s : sources_) {
      while (s.take(sample_)) {
        std::uint64_t t = last_stamp_[s.env];
        if (s.stamped && sample_.bytes.size() >= 12) {
          std::uint32_t sec = 0, nanosec = 0;
          for (int i = 0; i < 4; ++i) {
            sec |= static_cast<std::uint32_t>(sample_.bytes[4 + i]) << (8 * i);
            nanosec |= static_cast<std::uint32_t>(sample_.bytes[8 + i]) << (8 * i);
          }
          if (sample_.bytes[1] == 0) {  // big-endian encapsulation
            sec = __builtin_bswap32(sec);
            nanosec = __builtin_bswap32(nanosec);
          }
          t = static_cast<std::uint64_t>(sec) * 1000000000ull + nanosec;
          if (t > last_stamp_[s.env]) last_stamp_[s.env] = t;
        }
        bag_.write(s.topic, t, t, sample_.bytes.data(), sample_.bytes.size());
        ++n;
      }
    }
    return n;
  }

  void report(node::NodeState state, const std::string& message = {}) {
    node::Progress p;
    p.connected = true;
    for (auto& r : reporters_) r->report(state, p, message);
  }

  dds::Participant& participant_;
  bag::BagWriter bag_;
  std::vector<std::uint64_t> last_stamp_;
  std::vector<std::unique_ptr<node::StatusReporter>> reporters_;
  std::vector<Source> sources_;
  dds::RawSample sample_;
  // Last: it lets go of the readers' conditions before they go.
  dds::Waiter waiter_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bag_recorder: an environment's topics into a ROS 2 bag (MCAP storage), as ros2 bag record would"};
  node::NodeFlags flags{"bag_recorder", {}, {}, "default", {}};
  std::string out;
  node::add_node_flags(app, flags, true);
  app.add_option("--out", out, "the bag directory to create (it must not exist, or be empty)")->required();
  CLI11_PARSE(app, argc, argv);
  if (flags.namespaces.empty()) flags.namespaces = {"/"};
  // Every message of every environment comes through one port: room for a few seconds of
  // them while the recorder is behind, not Fast DDS's 512 (about 20 steps of 2 environments).
  flags.shm_port_queue = 16384;
  return node::run_node(flags, true, [&](follow::dds::Participant& participant) {
    Recorder recorder(participant, flags.namespaces, out);
    return recorder.spin();
  });
}
