// The writer's file read back record by record against the specification's layout: every
// offset, length and CRC it wrote must hold. (CI also reads our bags with the npm MCAP
// reader, which nobody here wrote: tests/bag.)
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "follow_bag/bag_writer.hpp"
#include "follow_bag/mcap_reader.hpp"
#include "follow_bag/mcap_writer.hpp"

namespace fs = std::filesystem;
using follow::bag::McapWriter;

namespace {

struct In {
  const std::vector<std::uint8_t>& b;
  std::size_t at = 0;
  std::uint64_t le(int n) {
    EXPECT_LE(at + static_cast<std::size_t>(n), b.size());
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(b[at + static_cast<std::size_t>(i)]) << (8 * i);
    at += static_cast<std::size_t>(n);
    return v;
  }
  std::string str() {
    const auto n = le(4);
    std::string s(b.begin() + static_cast<long>(at), b.begin() + static_cast<long>(at + n));
    at += n;
    return s;
  }
};

std::vector<std::uint8_t> slurp(const fs::path& p) {
  std::vector<std::uint8_t> b(fs::file_size(p));
  std::ifstream in(p, std::ios::binary);
  in.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(b.size()));
  return b;
}

std::uint32_t crc_of(const std::vector<std::uint8_t>& b, std::size_t from, std::size_t to) {
  return static_cast<std::uint32_t>(crc32(0, b.data() + from, static_cast<uInt>(to - from)));
}

class McapWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mcap_writer_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace

TEST_F(McapWriterTest, EveryOffsetLengthAndCrcHolds) {
  const fs::path file = dir_ / "x.mcap";
  follow::bag::McapOptions o;
  o.chunk_bytes = 256;  // several chunks
  {
    McapWriter w(file.string(), o);
    const auto s = w.add_schema("std_msgs/msg/Bool", "ros2msg", "bool data\n");
    const auto a = w.add_channel(s, "/a", "cdr", {{"offered_qos_profiles", "q"}});
    const auto b = w.add_channel(s, "/b", "cdr", {});
    for (std::uint8_t i = 0; i < 40; ++i) {
      const std::uint8_t payload[8] = {0, 1, 0, 0, static_cast<std::uint8_t>(i & 1), 0, 0, 0};
      w.write(i % 3 ? a : b, 1000u + i, 2000u + i, payload, 5);
    }
    w.close();
    EXPECT_EQ(w.statistics().messages, 40u);
    EXPECT_GT(w.statistics().chunks, 2u);
  }
  const auto f = slurp(file);
  ASSERT_GT(f.size(), 16u);
  const std::uint8_t magic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
  EXPECT_EQ(std::memcmp(f.data(), magic, 8), 0);
  EXPECT_EQ(std::memcmp(f.data() + f.size() - 8, magic, 8), 0);

  // Footer: the last record before the magic.
  In footer{f, f.size() - 8 - 20 - 9};
  EXPECT_EQ(footer.le(1), 0x02u);
  EXPECT_EQ(footer.le(8), 20u);
  const auto summary_start = footer.le(8), summary_offset_start = footer.le(8);
  const auto summary_crc = static_cast<std::uint32_t>(footer.le(4));
  EXPECT_EQ(summary_crc, crc_of(f, summary_start, f.size() - 8 - 4));

  // Data section: header, chunks each followed by its message indexes, data end.
  In d{f, 8};
  EXPECT_EQ(d.le(1), 0x01u);
  d.at += d.le(8);
  std::uint64_t messages = 0, chunks = 0;
  std::vector<std::uint64_t> chunk_offsets;
  for (;;) {
    const std::size_t record_start = d.at;
    const auto op = d.le(1);
    const auto len = d.le(8);
    const std::size_t content = d.at;
    if (op == 0x0F) {  // data end: CRC of everything before it
      EXPECT_EQ(static_cast<std::uint32_t>(d.le(4)), crc_of(f, 0, record_start));
      d.at = content + len;
      break;
    }
    if (op == 0x06) {
      ++chunks;
      chunk_offsets.push_back(record_start);
      d.le(8);
      d.le(8);
      const auto uncompressed = d.le(8);
      const auto crc = static_cast<std::uint32_t>(d.le(4));
      EXPECT_EQ(d.str(), "");
      const auto n = d.le(8);
      EXPECT_EQ(n, uncompressed);
      EXPECT_EQ(crc, crc_of(f, d.at, d.at + n));
      In r{f, d.at};
      while (r.at < d.at + n) {
        const auto rop = r.le(1);
        const auto rlen = r.le(8);
        messages += rop == 0x05;
        r.at += rlen;
      }
      EXPECT_EQ(r.at, d.at + n);
    } else {
      EXPECT_EQ(op, 0x07u) << "only chunks and message indexes in the data section";
      const auto channel = d.le(2);
      EXPECT_LE(channel, 1u);
      const auto bytes = d.le(4);
      const auto chunk = chunk_offsets.back();
      for (std::uint64_t k = 0; k < bytes / 16; ++k) {
        d.le(8);
        const auto offset = d.le(8);
        // the offset into the chunk's records lands on a message of this channel
        In c{f, chunk + 9 + 8 + 8 + 8 + 4 + 4 + 8};
        c.at += offset;
        EXPECT_EQ(c.le(1), 0x05u);
        c.le(8);
        EXPECT_EQ(c.le(2), channel);
      }
    }
    d.at = content + len;
  }
  EXPECT_EQ(messages, 40u);
  EXPECT_EQ(d.at, summary_start);

  // Summary: schema, channels, statistics, one chunk index per chunk; offsets to each group.
  In s{f, summary_start};
  std::map<std::uint64_t, int> ops;
  while (s.at < summary_offset_start) {
    const auto op = s.le(1);
    const auto len = s.le(8);
    ++ops[op];
    if (op == 0x0B) {
      In st{f, s.at};
      EXPECT_EQ(st.le(8), 40u);
      EXPECT_EQ(st.le(2), 1u);
      EXPECT_EQ(st.le(4), 2u);
      st.le(4);
      st.le(4);
      EXPECT_EQ(st.le(4), chunks);
      EXPECT_EQ(st.le(8), 1000u);
      EXPECT_EQ(st.le(8), 1039u);
    }
    if (op == 0x08) {
      In ci{f, s.at};
      ci.le(8);
      ci.le(8);
      const auto offset = ci.le(8);
      EXPECT_EQ(f[offset], 0x06) << "a chunk index points at a chunk";
    }
    s.at += len;
  }
  EXPECT_EQ(s.at, summary_offset_start);
  EXPECT_EQ(ops[0x03], 1);
  EXPECT_EQ(ops[0x04], 2);
  EXPECT_EQ(ops[0x0B], 1);
  EXPECT_EQ(static_cast<std::uint64_t>(ops[0x08]), chunks);
  int groups = 0;
  while (s.at < f.size() - 8 - 29) {
    EXPECT_EQ(s.le(1), 0x0Eu);
    EXPECT_EQ(s.le(8), 17u);
    const auto op = s.le(1), start = s.le(8), length = s.le(8);
    EXPECT_EQ(f[start], op);
    EXPECT_GT(length, 0u);
    ++groups;
  }
  EXPECT_EQ(groups, 4);
}

TEST_F(McapWriterTest, AnExistingFileIsNotOverwritten) {
  std::ofstream(dir_ / "x.mcap") << "keep";
  try {
    McapWriter w((dir_ / "x.mcap").string());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("x.mcap: cannot create"), std::string::npos) << e.what();
  }
  std::ifstream in(dir_ / "x.mcap");
  std::string s;
  in >> s;
  EXPECT_EQ(s, "keep");
}

TEST_F(McapWriterTest, ABagDirectoryHoldsItsFileAndRosbag2Metadata) {
  const fs::path bag = dir_ / "episode";
  {
    follow::bag::BagWriter w(bag);
    const int t = w.add_topic("/env0/cmd_vel", "geometry_msgs/msg/Twist", {true, false});
    const std::uint8_t twist[52] = {0, 1, 0, 0};
    w.write(t, 5000, 5000, twist, sizeof twist);
    w.write(t, 7000, 7000, twist, sizeof twist);
    EXPECT_THROW(w.add_topic("/env0/cmd_vel", "geometry_msgs/msg/Twist"), std::invalid_argument);
    EXPECT_THROW(w.add_topic("/env0/points", "sensor_msgs/msg/PointCloud2"), std::out_of_range);
  }
  EXPECT_TRUE(fs::exists(bag / "episode_0.mcap"));
  const auto bytes = slurp(bag / "metadata.yaml");
  const std::string y(bytes.begin(), bytes.end());
  for (const char* want : {"rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: mcap\n",
                           "  duration:\n    nanoseconds: 2000\n", "nanoseconds_since_epoch: 5000\n",
                           "  message_count: 2\n", "        name: /env0/cmd_vel\n        type: geometry_msgs/msg/Twist\n",
                           "        offered_qos_profiles: \"- history: 3\\n  depth: 0\\n  reliability: 1\\n  durability: 2\\n",
                           "  relative_file_paths:\n    - episode_0.mcap\n"})
    EXPECT_NE(y.find(want), std::string::npos) << want << "\n" << y;
  EXPECT_THROW(follow::bag::BagWriter{bag}, std::runtime_error) << "a bag directory in use is refused";
}

TEST_F(McapWriterTest, TheReaderGetsBackEveryMessageAndWhatAKilledWriterLeft) {
  const fs::path file = dir_ / "x.mcap";
  follow::bag::McapOptions o;
  o.chunk_bytes = 200;
  {
    McapWriter w(file.string(), o);
    const auto s = w.add_schema("std_msgs/msg/Bool", "ros2msg", "bool data\n");
    const auto a = w.add_channel(s, "/env0/a", "cdr", {});
    for (std::uint8_t i = 0; i < 30; ++i) {
      const std::uint8_t payload[5] = {0, 1, 0, 0, i};
      w.write(a, 100u + i, 100u + i, payload, sizeof payload);
    }
  }
  std::vector<std::uint8_t> seen;
  EXPECT_TRUE(follow::bag::read_mcap(file, [&](const follow::bag::McapMessage& m) {
    EXPECT_EQ(m.channel->topic, "/env0/a");
    EXPECT_EQ(m.channel->schema, "std_msgs/msg/Bool");
    EXPECT_EQ(m.log_time, 100u + m.sequence);
    ASSERT_EQ(m.size, 5u);
    seen.push_back(m.data[4]);
  }));
  ASSERT_EQ(seen.size(), 30u);
  for (std::uint8_t i = 0; i < 30; ++i) EXPECT_EQ(seen[i], i);
  // Cut in the middle of the file, as a killed recorder leaves it: the whole chunks before
  // the cut are read, nothing after.
  auto bytes = slurp(file);
  bytes.resize(bytes.size() / 2);
  std::ofstream(dir_ / "cut.mcap", std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                                            static_cast<std::streamsize>(bytes.size()));
  std::size_t n = 0;
  EXPECT_FALSE(follow::bag::read_mcap(dir_ / "cut.mcap", [&](const follow::bag::McapMessage&) { ++n; }));
  EXPECT_GT(n, 0u);
  EXPECT_LT(n, 30u);
  std::ofstream(dir_ / "not.mcap") << "hello";
  EXPECT_THROW(follow::bag::read_mcap(dir_ / "not.mcap", [](const follow::bag::McapMessage&) {}), std::runtime_error);
}
