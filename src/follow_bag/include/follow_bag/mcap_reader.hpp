#pragma once
// Reads the MCAP files a bag holds, front to back (what `orchestrator replay BAG` needs):
// channels and schemas as they come, every message handed over with its channel. Chunks
// may be uncompressed only (what McapWriter writes); a compressed one is an error naming
// the file and offset. Chunk CRCs are checked when present.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>

namespace follow::bag {

struct McapChannel {
  std::uint16_t id = 0;
  std::string topic;
  std::string schema;  ///< its schema's name, e.g. "sensor_msgs/msg/Image"
};

struct McapMessage {
  const McapChannel* channel = nullptr;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;
  const std::uint8_t* data = nullptr;  ///< valid during the callback only
  std::size_t size = 0;
};

/// Hands every message of `file` to `on_message`, in file order; true when the file ends
/// as a finished one does, false when it stops inside a record (a killed writer's: the
/// whole records before it are read). Throws std::runtime_error "FILE: offset N: what" on
/// a file that is not MCAP or holds what this reader does not read.
bool read_mcap(const std::filesystem::path& file, const std::function<void(const McapMessage&)>& on_message);

/// True when `dir` is a bag directory: it has a metadata.yaml or an .mcap file.
bool is_bag_dir(const std::filesystem::path& dir);

/// The MCAP file of a bag directory (from its metadata.yaml, else its only .mcap file);
/// throws std::runtime_error naming the directory when there is none.
std::filesystem::path bag_file(const std::filesystem::path& bag_dir);

}  // namespace follow::bag
