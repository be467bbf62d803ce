#pragma once
// A rosbag2 bag directory in MCAP storage: DIR/DIR_0.mcap and DIR/metadata.yaml, laid out
// as rosbag2's MCAP plugin writes them, so that `ros2 bag info|play`, Foxglove and rviz2
// take it. Schemas are "ros2msg" definitions from our IDL; messages are CDR bytes as they
// travelled (with the 4-byte encapsulation header); channels carry the offered QoS as
// rosbag2's "offered_qos_profiles" YAML.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "follow_bag/mcap_writer.hpp"
#include "follow_bag/msg_definition.hpp"

namespace follow::bag {

/// What a topic's writers offer, as rosbag2 records it.
struct OfferedQos {
  bool reliable = true;
  bool transient_local = false;
};

/// rosbag2's YAML for one offered profile (history and depth are not discoverable: 3, 0).
std::string offered_qos_yaml(const OfferedQos& qos);

struct TopicRecord {
  std::string name;      ///< "/env0/camera/image_raw"
  std::string ros_type;  ///< "sensor_msgs/msg/Image"
  OfferedQos qos;
  std::uint64_t messages = 0;
};

class BagWriter {
 public:
  /// Creates `dir` (it must not exist, or be empty) and DIR_0.mcap in it; throws
  /// std::runtime_error naming what could not be made.
  BagWriter(const std::filesystem::path& dir, const MessageDefinitions& definitions = MessageDefinitions::interfaces(),
            McapOptions options = {});
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  /// A topic of `ros_type`; returns its id for write(). Throws std::out_of_range for a
  /// type with no definition, std::invalid_argument for a topic added twice.
  int add_topic(const std::string& name, const std::string& ros_type, const OfferedQos& qos = {});
  /// One message of topic `id`: its CDR bytes, received at `log_time` ns.
  void write(int id, std::uint64_t log_time, std::uint64_t publish_time, const std::uint8_t* data, std::size_t size);
  /// Finishes the MCAP file and writes metadata.yaml. Idempotent.
  void close();

  const std::vector<TopicRecord>& topics() const { return topics_; }
  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path file() const { return file_; }
  const McapWriter& mcap() const { return mcap_; }

 private:
  static std::filesystem::path prepare(const std::filesystem::path& dir);
  std::filesystem::path dir_, file_;
  const MessageDefinitions& definitions_;
  McapWriter mcap_;
  std::map<std::string, std::uint16_t> schemas_;
  std::vector<TopicRecord> topics_;
  std::vector<std::uint16_t> channels_;
  bool closed_ = false;
};

/// The metadata.yaml of a bag (rosbag2's version 5, which Humble and later read).
std::string metadata_yaml(const std::string& relative_file, const std::vector<TopicRecord>& topics,
                          const McapStatistics& stats);

}  // namespace follow::bag
