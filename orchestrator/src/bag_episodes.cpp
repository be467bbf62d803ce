#include "orchestrator/bag_episodes.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "follow_bag/mcap_reader.hpp"
#include "follow_msgs/msg/EpisodeControlPubSubTypes.h"
#include "follow_node/convert.hpp"
#include "follow_msgs/msg/StepRewardPubSubTypes.h"
#include "geometry_msgs/msg/TwistPubSubTypes.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"

namespace follow::orchestrator {
namespace fs = std::filesystem;

namespace {

template <class PubSubType>
typename PubSubType::type decode(const bag::McapMessage& m, const fs::path& file) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(m.size));
  std::memcpy(payload.data, m.data, m.size);
  payload.length = static_cast<std::uint32_t>(m.size);
  typename PubSubType::type out;
  if (!type.deserialize(&payload, &out))
    throw std::runtime_error(file.string() + ": message " + std::to_string(m.sequence) + " on " + m.channel->topic +
                             " does not decode as " + m.channel->schema);
  return out;
}

using Key = std::tuple<std::string, std::uint32_t, std::uint32_t>;  // namespace, episode, attempt

struct Episode {
  episode::EpisodeRecord record;
  std::int64_t first = -1, last = -1;  // stamps of its first and last step
  bool finished = false;
  std::uint32_t next_step = 0;
};

}  // namespace

bool is_bag(const fs::path& path) { return bag::is_bag_dir(path); }

BagEpisodes bag_episodes(const fs::path& bag) {
  const fs::path file = fs::is_directory(bag) ? bag::bag_file(bag) : bag;
  BagEpisodes out;
  std::map<Key, Episode> episodes;
  std::map<std::string, std::map<std::int64_t, std::vector<std::uint8_t>>> frames;  // waiting for their reward
  std::map<std::string, std::map<std::int64_t, follow_msgs::msg::StepReward>> rewards;  // waiting for their frame
  std::map<std::string, std::vector<std::pair<std::uint64_t, char>>> commands;
  std::map<std::string, std::uint64_t> seed_of;  // "ns episode attempt" -> seed from the control
  auto fold = [&](const std::string& ns, const follow_msgs::msg::StepReward& r, const std::vector<std::uint8_t>& frame) {
    Episode& e = episodes[{ns, r.episode(), r.attempt()}];
    if (r.step() != e.next_step)
      throw std::runtime_error(file.string() + ": " + ns + " episode " + std::to_string(r.episode()) + " attempt " +
                               std::to_string(r.attempt()) + ": step " + std::to_string(r.step()) + " after " +
                               std::to_string(e.next_step) + " steps (the bag lost messages)");
    ++e.next_step;
    e.record.episode = r.episode();
    e.record.attempt = r.attempt();
    ++e.record.steps;
    if (e.record.steps == 1) e.record.observation_hash = episode::kFnvOffset;
    episode::fnv1a(e.record.observation_hash, frame.data(), frame.size());
    const double reward = r.reward();
    episode::fnv1a(e.record.observation_hash, &reward, sizeof reward);
    const std::int64_t t = node::to_ns(r.header().stamp());
    if (e.first < 0) e.first = t;
    e.last = t;
    e.finished = r.status() != follow_msgs::msg::StepReward_Constants::RUNNING;
  };
  out.complete = bag::read_mcap(file, [&](const bag::McapMessage& m) {
    ++out.messages;
    const std::string& topic = m.channel->topic;
    const auto slash = topic.find('/', 1);
    if (topic.empty() || slash == std::string::npos) return;
    const std::string ns = topic.substr(0, slash), name = topic.substr(slash + 1);
    if (name == "camera/image_raw") {
      auto img = decode<sensor_msgs::msg::ImagePubSubType>(m, file);
      const std::int64_t t = node::to_ns(img.header().stamp());
      auto& waiting = rewards[ns];
      if (auto it = waiting.find(t); it != waiting.end()) {
        fold(ns, it->second, img.data());
        waiting.erase(it);
      } else {
        frames[ns][t] = std::move(img.data());
      }
    } else if (name == "reward") {
      const auto r = decode<follow_msgs::msg::StepRewardPubSubType>(m, file);
      const std::int64_t t = node::to_ns(r.header().stamp());
      auto& waiting = frames[ns];
      if (auto it = waiting.find(t); it != waiting.end()) {
        fold(ns, r, it->second);
        waiting.erase(it);
      } else {
        rewards[ns][t] = r;
      }
    } else if (name == "cmd_vel") {
      const auto tw = decode<geometry_msgs::msg::TwistPubSubType>(m, file);
      const double turn = tw.angular().z();
      commands[ns].push_back({m.log_time, turn == 0.0 ? '0' : turn > 0.0 ? '1' : '2'});
    } else if (name == "episode/control") {
      const auto c = decode<follow_msgs::msg::EpisodeControlPubSubType>(m, file);
      if (c.command() == follow_msgs::msg::EpisodeControl_Constants::RESET) {
        out.scenarios.insert(c.scenario());
        out.seeds.insert(c.seed());
        seed_of[ns + " " + std::to_string(c.episode()) + " " + std::to_string(c.attempt())] = c.seed();
      }
    }
  });
  // Each command to the episode whose span holds its time (a command of step k is stamped
  // with k's time, or k+1's when the next step's messages came first), in order.
  for (const auto& [ns, list] : commands)
    for (const auto& [t, action] : list)
      for (auto& [key, e] : episodes)
        if (std::get<0>(key) == ns && e.first >= 0 && static_cast<std::int64_t>(t) >= e.first &&
            static_cast<std::int64_t>(t) <= e.last) {
          e.record.actions += action;
          break;
        }
  for (auto& [key, e] : episodes) {
    if (!e.finished) continue;
    const auto seed = seed_of.find(std::get<0>(key) + " " + std::to_string(std::get<1>(key)) + " " +
                                   std::to_string(std::get<2>(key)));
    e.record.seed = seed == seed_of.end() ? 0 : seed->second;
    auto& slot = out.episodes[e.record.episode];
    if (slot.steps == 0 || e.record.attempt >= slot.attempt) slot = e.record;
  }
  return out;
}

}  // namespace follow::orchestrator
