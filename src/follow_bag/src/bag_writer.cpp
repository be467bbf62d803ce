#include "follow_bag/bag_writer.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace follow::bag {
namespace fs = std::filesystem;

std::string offered_qos_yaml(const OfferedQos& qos) {
  const std::string forever = "\n    sec: 2147483647\n    nsec: 4294967295";
  return "- history: 3\n  depth: 0\n  reliability: " + std::string(qos.reliable ? "1" : "2") +
         "\n  durability: " + std::string(qos.transient_local ? "1" : "2") + "\n  deadline:" + forever +
         "\n  lifespan:" + forever + "\n  liveliness: 1\n  liveliness_lease_duration:" + forever +
         "\n  avoid_ros_namespace_conventions: false";
}

fs::path BagWriter::prepare(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_empty(dir, ec))
    throw std::runtime_error(dir.string() + ": a bag directory must be new (it exists and is not empty)");
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create the bag directory: " + ec.message());
  const std::string name = fs::absolute(dir).lexically_normal().filename().string();
  return dir / ((name.empty() ? std::string("bag") : name) + "_0.mcap");
}

BagWriter::BagWriter(const fs::path& dir, const MessageDefinitions& definitions, McapOptions options)
    : dir_(dir), file_(prepare(dir)), definitions_(definitions), mcap_(file_.string(), std::move(options)) {}

BagWriter::~BagWriter() {
  try {
    close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
  }
}

int BagWriter::add_topic(const std::string& name, const std::string& ros_type, const OfferedQos& qos) {
  for (const auto& t : topics_)
    if (t.name == name) throw std::invalid_argument(file_.string() + ": topic " + name + " added twice");
  auto it = schemas_.find(ros_type);
  if (it == schemas_.end())
    it = schemas_.emplace(ros_type, mcap_.add_schema(ros_type, "ros2msg", definitions_.schema(ros_type))).first;
  channels_.push_back(mcap_.add_channel(it->second, name, "cdr", {{"offered_qos_profiles", offered_qos_yaml(qos)}}));
  topics_.push_back({name, ros_type, qos, 0});
  return static_cast<int>(topics_.size()) - 1;
}

void BagWriter::write(int id, std::uint64_t log_time, std::uint64_t publish_time, const std::uint8_t* data,
                      std::size_t size) {
  if (id < 0 || static_cast<std::size_t>(id) >= topics_.size())
    throw std::invalid_argument(file_.string() + ": no topic " + std::to_string(id));
  mcap_.write(channels_[static_cast<std::size_t>(id)], log_time, publish_time, data, size);
  ++topics_[static_cast<std::size_t>(id)].messages;
}

void BagWriter::close() {
  if (closed_) return;
  closed_ = true;
  mcap_.close();
  const fs::path meta = dir_ / "metadata.yaml", tmp = dir_ / "metadata.yaml.tmp";
  {
    std::ofstream out(tmp);
    out << metadata_yaml(file_.filename().string(), topics_, mcap_.statistics());
    out.flush();
    if (!out) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  std::error_code ec;
  fs::rename(tmp, meta, ec);
  if (ec) throw std::runtime_error(meta.string() + ": cannot write: " + ec.message());
}

namespace {
// A YAML double-quoted scalar.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}
}  // namespace

std::string metadata_yaml(const std::string& relative_file, const std::vector<TopicRecord>& topics,
                          const McapStatistics& stats) {
  const std::uint64_t duration = stats.messages ? stats.end_time - stats.start_time : 0;
  const std::uint64_t start = stats.messages ? stats.start_time : 0;
  std::string y = "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: mcap\n";
  y += "  duration:\n    nanoseconds: " + std::to_string(duration) + "\n";
  y += "  starting_time:\n    nanoseconds_since_epoch: " + std::to_string(start) + "\n";
  y += "  message_count: " + std::to_string(stats.messages) + "\n";
  y += topics.empty() ? "  topics_with_message_count: []\n" : "  topics_with_message_count:\n";
  for (const auto& t : topics) {
    y += "    - topic_metadata:\n        name: " + t.name + "\n        type: " + t.ros_type +
         "\n        serialization_format: cdr\n        offered_qos_profiles: " + quoted(offered_qos_yaml(t.qos)) +
         "\n      message_count: " + std::to_string(t.messages) + "\n";
  }
  y += "  compression_format: \"\"\n  compression_mode: \"\"\n";
  y += "  relative_file_paths:\n    - " + relative_file + "\n";
  y += "  files:\n    - path: " + relative_file + "\n      starting_time:\n        nanoseconds_since_epoch: " +
       std::to_string(start) + "\n      duration:\n        nanoseconds: " + std::to_string(duration) +
       "\n      message_count: " + std::to_string(stats.messages) + "\n";
  return y;
}

}  // namespace follow::bag
