#include "follow_node/env_link.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "follow_dds/names.hpp"
#include "follow_dds/topics.hpp"
#include "follow_node/convert.hpp"

namespace follow::node {

namespace {
using dds::QosPreset;
namespace control = follow_msgs::msg::EpisodeControl_Constants;
namespace reward = follow_msgs::msg::StepReward_Constants;

std::string in(const std::string& ns, const char* topic) { return dds::qualify_ros_name(ns, topic); }

bool is_of(const EpisodeRecord& r, std::uint32_t episode, std::uint32_t attempt) {
  return r.episode == episode && r.attempt == attempt;
}

constexpr std::uint64_t kFnvOffset = 14695981039346656037ull;
void fnv1a(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
}

std::string hex(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

// The value of "key": in a line EpisodeLog wrote (numbers and plain strings only).
std::string field(const std::string& line, const std::string& key, const std::string& where) {
  const std::string k = "\"" + key + "\":";
  const auto at = line.find(k);
  if (at == std::string::npos) throw std::runtime_error(where + ": no \"" + key + "\"");
  std::size_t b = at + k.size(), e;
  if (line[b] == '"') {
    e = line.find('"', ++b);
  } else {
    e = line.find_first_of(",}", b);
  }
  if (e == std::string::npos) throw std::runtime_error(where + ": unfinished \"" + key + "\"");
  return line.substr(b, e - b);
}
}  // namespace

EpisodeLog::EpisodeLog(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(path + ": cannot open for appending: " + std::strerror(errno));
}

EpisodeLog::~EpisodeLog() {
  if (fd_ >= 0) ::close(fd_);
}

void EpisodeLog::append(const EpisodeRecord& r) {
  const std::string line = "{\"episode\":" + std::to_string(r.episode) + ",\"attempt\":" + std::to_string(r.attempt) +
                           ",\"seed\":" + std::to_string(r.seed) + ",\"steps\":" + std::to_string(r.steps) +
                           ",\"observation_hash\":\"" + hex(r.observation_hash) + "\",\"actions\":\"" + r.actions +
                           "\"}\n";
  if (::write(fd_, line.data(), line.size()) != static_cast<ssize_t>(line.size()) || ::fdatasync(fd_) != 0)
    throw std::runtime_error(path_ + ": cannot append episode " + std::to_string(r.episode) + ": " +
                             std::strerror(errno));
}

std::map<std::uint32_t, EpisodeRecord> read_episode_log(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::map<std::uint32_t, EpisodeRecord> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(n);
    if (line.back() != '}') throw std::runtime_error(where + ": unfinished line");
    EpisodeRecord r;
    try {
      r.episode = static_cast<std::uint32_t>(std::stoul(field(line, "episode", where)));
      r.attempt = static_cast<std::uint32_t>(std::stoul(field(line, "attempt", where)));
      r.seed = std::stoull(field(line, "seed", where));
      r.steps = static_cast<std::uint32_t>(std::stoul(field(line, "steps", where)));
      r.observation_hash = std::stoull(field(line, "observation_hash", where), nullptr, 16);
    } catch (const std::logic_error&) {
      throw std::runtime_error(where + ": a field is not a number");
    }
    r.actions = field(line, "actions", where);
    if (r.actions.find_first_not_of("0123456789") != std::string::npos)
      throw std::runtime_error(where + ": actions are not digits");
    auto it = out.find(r.episode);
    if (it == out.end() || r.attempt >= it->second.attempt) out[r.episode] = r;
  }
  return out;
}

EnvLink::EnvLink(dds::Participant& p, std::string ros_namespace, EnvLinkOptions options)
    : namespace_(ros_namespace.empty() ? p.ros_namespace() : std::move(ros_namespace)),
      options_(std::move(options)),
      image_(p.make_reader<sensor_msgs::msg::ImagePubSubType>(in(namespace_, topics::kCameraImage),
                                                              QosPreset::kDefault, 4)),
      reward_(p.make_reader<follow_msgs::msg::StepRewardPubSubType>(in(namespace_, topics::kStepReward),
                                                                    QosPreset::kDefault, 16)),
      control_(p.make_reader<follow_msgs::msg::EpisodeControlPubSubType>(in(namespace_, topics::kEpisodeControl),
                                                                         QosPreset::kDefault)),
      cmd_(p.make_writer<geometry_msgs::msg::TwistPubSubType>(in(namespace_, topics::kCmdVel), QosPreset::kDefault)),
      status_(p, options_.node_name, namespace_) {
  if (options_.ground_truth) {
    odom_.emplace(p.make_reader<nav_msgs::msg::OdometryPubSubType>(in(namespace_, topics::kOdom),
                                                                   QosPreset::kDefault, 16));
    person_.emplace(p.make_reader<geometry_msgs::msg::PoseStampedPubSubType>(in(namespace_, topics::kPersonPose),
                                                                            QosPreset::kDefault, 16));
  }
}

void EnvLink::add_to(dds::Waiter& waiter) {
  waiter.add(image_);
  waiter.add(reward_);
  waiter.add(control_);
  if (odom_) waiter.add(*odom_);
  if (person_) waiter.add(*person_);
}

bool EnvLink::connected() const {
  bool ok = image_.matched() > 0 && reward_.matched() > 0 && control_.matched() > 0 && cmd_.matched() > 0;
  if (odom_) ok = ok && odom_->matched() > 0 && person_->matched() > 0;
  return ok;
}

bool EnvLink::complete(const Slot& s) const {
  return s.image && s.reward && (!options_.ground_truth || (s.robot && s.person));
}

std::vector<PolicyStep> EnvLink::poll() {
  follow_msgs::msg::EpisodeControl c;
  while (control_.take(c)) {
    if (c.command() != control::RESET) continue;
    if (resets_ > 0 && is_of(record_, c.episode(), c.attempt())) continue;  // a repeat
    // The episode so far may not have ended here yet: its last step can still come.
    if (resets_ > 0 && record_.steps > 0) ending_ = record_;
    ++resets_;
    record_ = EpisodeRecord{c.episode(), c.attempt(), c.seed(), 0, kFnvOffset, {}};
  }
  sensor_msgs::msg::Image img;
  while (image_.take(img)) {
    const std::size_t want = static_cast<std::size_t>(img.step()) * img.height();
    if (img.encoding() != "rgb8" || img.step() != img.width() * 3 || img.data().size() != want) {
      ++rejected_;
      continue;
    }
    const std::int64_t t = to_ns(img.header().stamp());
    pending_[t].image = std::move(img);
  }
  follow_msgs::msg::StepReward r;
  while (reward_.take(r)) {
    const bool current = resets_ > 0 && is_of(record_, r.episode(), r.attempt());
    const bool last_of_previous = ending_ && is_of(*ending_, r.episode(), r.attempt()) && r.status() != reward::RUNNING;
    if (!current && !last_of_previous) continue;  // another episode's
    pending_[to_ns(r.header().stamp())].reward = r;
  }
  if (odom_) {
    nav_msgs::msg::Odometry o;
    while (odom_->take(o))
      pending_[to_ns(o.header().stamp())].robot = PlanarPose{
          o.pose().pose().position().x(), o.pose().pose().position().y(), yaw_of(o.pose().pose().orientation())};
    geometry_msgs::msg::PoseStamped p;
    while (person_->take(p))
      pending_[to_ns(p.header().stamp())].person =
          PlanarPose{p.pose().position().x(), p.pose().position().y(), yaw_of(p.pose().orientation())};
  }
  std::vector<PolicyStep> out;
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (!complete(it->second)) {
      ++it;
      continue;
    }
    Slot& s = it->second;
    const bool previous = !is_of(record_, s.reward->episode(), s.reward->attempt());
    if (previous && !(ending_ && is_of(*ending_, s.reward->episode(), s.reward->attempt()))) {
      it = pending_.erase(it);  // an episode older than the one before: nobody waits for it
      continue;
    }
    EpisodeRecord& rec = previous ? *ending_ : record_;
    PolicyStep step;
    step.time_ns = it->first;
    step.episode = rec.episode;
    step.attempt = rec.attempt;
    step.seed = rec.seed;
    step.step = s.reward->step();
    step.reward = s.reward->reward();
    step.status = s.reward->status();
    step.cause = s.reward->cause();
    step.running = s.reward->status() == reward::RUNNING;
    step.image = std::move(*s.image);
    step.robot = s.robot;
    step.person = s.person;
    ++rec.steps;
    fnv1a(rec.observation_hash, step.image.data().data(), step.image.data().size());
    fnv1a(rec.observation_hash, &step.reward, sizeof step.reward);
    if (!step.running) step.finished = rec;
    if (previous) ending_.reset();
    out.push_back(std::move(step));
    it = pending_.erase(pending_.begin(), std::next(it));  // older partial steps are stale
  }
  return out;
}

void EnvLink::act(double linear, double angular, int action) {
  record_.actions += static_cast<char>('0' + (action >= 0 && action <= 9 ? action : 9));
  geometry_msgs::msg::Twist tw;
  tw.linear().x(linear);
  tw.angular().z(angular);
  cmd_.write(tw);
}

Progress EnvLink::progress() const {
  return {record_.episode, record_.attempt, static_cast<std::uint32_t>(record_.actions.size()), resets_, rejected_,
          connected()};
}

void EnvLink::report(const std::string& message) { status_.report(NodeState::kRunning, progress(), message); }

void EnvLink::report_stopping() { status_.report(NodeState::kStopping, progress(), "shutdown", true); }

}  // namespace follow::node
