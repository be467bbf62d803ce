#pragma once
// An MCAP file writer, from the public specification (mcap.dev/spec, major version 0):
// chunked (uncompressed chunks, with their CRC), a message index after every chunk, and a
// summary (schemas, channels, statistics, chunk indexes) with summary offsets, so that
// indexed readers seek and stream readers read through. Schemas and channels are written
// into the data section before their first message, and again in the summary.
//
// Finished chunks go to disk as they fill: a process killed mid-recording leaves every
// chunk before the last on disk (a reader can recover them); close() writes the rest.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace follow::bag {

struct McapOptions {
  std::string profile = "ros2";
  std::string library = "follow_bag";
  /// A chunk is written once its records reach this size (rosbag2's default, 768 KiB).
  std::size_t chunk_bytes = 768 * 1024;
};

struct McapStatistics {
  std::uint64_t messages = 0;
  std::uint32_t chunks = 0;
  std::uint64_t start_time = 0, end_time = 0;  ///< log times, ns
  std::map<std::uint16_t, std::uint64_t> per_channel;
};

class McapWriter {
 public:
  /// Creates `path` (it must not exist); throws std::runtime_error naming it.
  McapWriter(std::string path, McapOptions options = {});
  /// Closes the file if close() was not called (errors are then only printed).
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// A schema record: `name` (e.g. "sensor_msgs/msg/Image"), `encoding` ("ros2msg"), its
  /// text. Returns its id (1, 2, ...).
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  /// A channel on `topic` with messages in `message_encoding` ("cdr"); returns its id (0, 1, ...).
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata);
  /// One message; its sequence number is the channel's count so far. Throws std::runtime_error
  /// naming the file when a chunk cannot be written, std::invalid_argument for an unknown channel.
  void write(std::uint16_t channel, std::uint64_t log_time, std::uint64_t publish_time, const std::uint8_t* data,
             std::size_t size);
  /// Writes the last chunk, the summary and the footer, and syncs the file. Idempotent.
  void close();

  const McapStatistics& statistics() const { return stats_; }
  const std::string& path() const { return path_; }
  /// Bytes in the file so far.
  std::uint64_t bytes() const { return offset_; }

 private:
  struct Chunk {
    std::vector<std::uint8_t> records;
    std::uint64_t start = 0, end = 0;
    bool has_messages = false;
    std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> index;  // (log time, offset)
  };
  struct ChunkIndex {
    std::uint64_t start = 0, end = 0, offset = 0, length = 0, index_length = 0, size = 0;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  void emit(const std::vector<std::uint8_t>& bytes);
  void flush_chunk();

  std::string path_;
  McapOptions options_;
  int fd_ = -1;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  bool closed_ = false;
  std::vector<std::vector<std::uint8_t>> schema_records_, channel_records_;
  std::vector<std::uint32_t> sequences_;
  Chunk chunk_;
  std::vector<ChunkIndex> chunk_indexes_;
  McapStatistics stats_;
};

}  // namespace follow::bag
