#include "follow_bag/mcap_writer.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace follow::bag {
namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Little-endian serialisation of MCAP's primitive fields.
struct Out {
  std::vector<std::uint8_t> b;
  void u8(std::uint8_t v) { b.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const std::uint8_t*>(p);
    b.insert(b.end(), c, c + n);
  }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    bytes(s.data(), s.size());
  }
  void id_map(const std::map<std::uint16_t, std::uint64_t>& m) {  // Map<uint16, uint64>
    Out inner;
    for (const auto& [k, v] : m) {
      inner.u16(k);
      inner.u64(v);
    }
    u32(static_cast<std::uint32_t>(inner.b.size()));
    bytes(inner.b.data(), inner.b.size());
  }
  void string_map(const std::map<std::string, std::string>& m) {
    Out inner;
    for (const auto& [k, v] : m) {
      inner.str(k);
      inner.str(v);
    }
    u32(static_cast<std::uint32_t>(inner.b.size()));
    bytes(inner.b.data(), inner.b.size());
  }
};

// <opcode><uint64 length><content>
std::vector<std::uint8_t> record(std::uint8_t op, const Out& content) {
  Out r;
  r.u8(op);
  r.u64(content.b.size());
  r.bytes(content.b.data(), content.b.size());
  return std::move(r.b);
}

std::uint32_t crc(std::uint32_t running, const std::uint8_t* p, std::size_t n) {
  while (n > 0) {  // zlib takes uInt lengths
    const auto step = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    running = static_cast<std::uint32_t>(crc32(running, p, step));
    p += step;
    n -= step;
  }
  return running;
}

}  // namespace

McapWriter::McapWriter(std::string path, McapOptions options) : path_(std::move(path)), options_(std::move(options)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(path_ + ": cannot create: " + std::strerror(errno));
  emit(std::vector<std::uint8_t>(kMagic, kMagic + 8));
  Out h;
  h.str(options_.profile);
  h.str(options_.library);
  emit(record(kHeader, h));
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
  }
  if (fd_ >= 0) ::close(fd_);
}

void McapWriter::emit(const std::vector<std::uint8_t>& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(path_ + ": cannot write: " + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
  data_crc_ = crc(data_crc_, bytes.data(), bytes.size());
  offset_ += bytes.size();
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  if (schema_records_.size() >= 0xFFFE) throw std::length_error(path_ + ": too many schemas");
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  Out s;
  s.u16(id);
  s.str(name);
  s.str(encoding);
  s.str(data);  // uint32-prefixed bytes
  schema_records_.push_back(record(kSchema, s));
  const auto& r = schema_records_.back();
  chunk_.records.insert(chunk_.records.end(), r.begin(), r.end());
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic,
                                      const std::string& message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  if (schema_id == 0 || schema_id > schema_records_.size())
    throw std::invalid_argument(path_ + ": channel '" + topic + "' names no schema of this file");
  if (channel_records_.size() >= 0xFFFF) throw std::length_error(path_ + ": too many channels");
  const auto id = static_cast<std::uint16_t>(channel_records_.size());
  Out c;
  c.u16(id);
  c.u16(schema_id);
  c.str(topic);
  c.str(message_encoding);
  c.string_map(metadata);
  channel_records_.push_back(record(kChannel, c));
  sequences_.push_back(0);
  const auto& r = channel_records_.back();
  chunk_.records.insert(chunk_.records.end(), r.begin(), r.end());
  return id;
}

void McapWriter::write(std::uint16_t channel, std::uint64_t log_time, std::uint64_t publish_time,
                       const std::uint8_t* data, std::size_t size) {
  if (closed_) throw std::logic_error(path_ + ": write after close");
  if (channel >= channel_records_.size())
    throw std::invalid_argument(path_ + ": message on channel " + std::to_string(channel) + ", which it does not have");
  const std::uint64_t at = chunk_.records.size();
  Out m;
  m.u8(kMessage);
  m.u64(2 + 4 + 8 + 8 + size);
  m.u16(channel);
  m.u32(sequences_[channel]++);
  m.u64(log_time);
  m.u64(publish_time);
  chunk_.records.insert(chunk_.records.end(), m.b.begin(), m.b.end());
  chunk_.records.insert(chunk_.records.end(), data, data + size);
  chunk_.index[channel].emplace_back(log_time, at);
  if (!chunk_.has_messages || log_time < chunk_.start) chunk_.start = log_time;
  if (!chunk_.has_messages || log_time > chunk_.end) chunk_.end = log_time;
  chunk_.has_messages = true;
  if (stats_.messages == 0 || log_time < stats_.start_time) stats_.start_time = log_time;
  if (stats_.messages == 0 || log_time > stats_.end_time) stats_.end_time = log_time;
  ++stats_.messages;
  ++stats_.per_channel[channel];
  if (chunk_.records.size() >= options_.chunk_bytes) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.records.empty()) return;
  ChunkIndex ci;
  ci.start = chunk_.start;
  ci.end = chunk_.end;
  ci.offset = offset_;
  ci.size = chunk_.records.size();
  Out c;
  c.u64(chunk_.start);
  c.u64(chunk_.end);
  c.u64(chunk_.records.size());
  c.u32(crc(0, chunk_.records.data(), chunk_.records.size()));
  c.str("");  // no compression
  c.u64(chunk_.records.size());
  c.bytes(chunk_.records.data(), chunk_.records.size());
  const auto chunk_record = record(kChunk, c);
  ci.length = chunk_record.size();
  emit(chunk_record);
  const std::uint64_t index_start = offset_;
  for (const auto& [channel, entries] : chunk_.index) {
    Out mi;
    mi.u16(channel);
    mi.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time, at] : entries) {
      mi.u64(time);
      mi.u64(at);
    }
    ci.index_offsets[channel] = offset_;
    emit(record(kMessageIndex, mi));
  }
  ci.index_length = offset_ - index_start;
  chunk_indexes_.push_back(ci);
  ++stats_.chunks;
  chunk_ = Chunk{};
}

void McapWriter::close() {
  if (closed_ || fd_ < 0) return;
  closed_ = true;
  flush_chunk();
  Out de;
  de.u32(data_crc_);
  emit(record(kDataEnd, de));

  // Summary: each kind of record as one group, then an offset to each group.
  const std::uint64_t summary_start = offset_;
  std::uint32_t summary_crc = 0;
  std::vector<std::uint8_t> summary;
  struct Group {
    std::uint8_t op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](std::uint8_t op, const std::vector<std::vector<std::uint8_t>>& records) {
    if (records.empty()) return;
    const std::uint64_t start = summary_start + summary.size();
    for (const auto& r : records) summary.insert(summary.end(), r.begin(), r.end());
    groups.push_back({op, start, summary_start + summary.size() - start});
  };
  group(kSchema, schema_records_);
  group(kChannel, channel_records_);
  {
    Out s;
    s.u64(stats_.messages);
    s.u16(static_cast<std::uint16_t>(schema_records_.size()));
    s.u32(static_cast<std::uint32_t>(channel_records_.size()));
    s.u32(0);  // attachments
    s.u32(0);  // metadata
    s.u32(stats_.chunks);
    s.u64(stats_.start_time);
    s.u64(stats_.end_time);
    s.id_map(stats_.per_channel);
    group(kStatistics, {record(kStatistics, s)});
  }
  std::vector<std::vector<std::uint8_t>> indexes;
  for (const auto& ci : chunk_indexes_) {
    Out r;
    r.u64(ci.start);
    r.u64(ci.end);
    r.u64(ci.offset);
    r.u64(ci.length);
    r.id_map(ci.index_offsets);
    r.u64(ci.index_length);
    r.str("");
    r.u64(ci.size);  // compressed size: stored as is
    r.u64(ci.size);
    indexes.push_back(record(kChunkIndex, r));
  }
  group(kChunkIndex, indexes);
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& g : groups) {
    Out so;
    so.u8(g.op);
    so.u64(g.start);
    so.u64(g.length);
    const auto r = record(kSummaryOffset, so);
    summary.insert(summary.end(), r.begin(), r.end());
  }
  // Footer: its CRC covers the summary sections and the footer up to the CRC itself.
  Out f;
  f.u8(kFooter);
  f.u64(8 + 8 + 4);
  f.u64(summary_start);
  f.u64(summary_offset_start);
  summary.insert(summary.end(), f.b.begin(), f.b.end());
  summary_crc = crc(0, summary.data(), summary.size());
  Out tail;
  tail.u32(summary_crc);
  tail.bytes(kMagic, 8);
  summary.insert(summary.end(), tail.b.begin(), tail.b.end());
  emit(summary);
  if (::fsync(fd_) != 0) throw std::runtime_error(path_ + ": cannot sync: " + std::strerror(errno));
}

}  // namespace follow::bag
