#include "follow_bag/mcap_reader.hpp"

#include <zlib.h>

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace follow::bag {
namespace fs = std::filesystem;

namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

struct Cursor {
  const std::uint8_t* p;
  std::size_t n, at = 0;
  const std::string& file;
  std::uint64_t base;  // file offset of p[0], for errors
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(file + ": offset " + std::to_string(base + at) + ": " + what);
  }
  std::uint64_t le(int bytes) {
    if (at + static_cast<std::size_t>(bytes) > n) fail("a record ends early");
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(p[at + static_cast<std::size_t>(i)]) << (8 * i);
    at += static_cast<std::size_t>(bytes);
    return v;
  }
  std::string str() {
    const auto len = le(4);
    if (at + len > n) fail("a string runs past its record");
    std::string s(reinterpret_cast<const char*>(p + at), len);
    at += len;
    return s;
  }
};

struct State {
  std::map<std::uint16_t, std::string> schemas;
  std::map<std::uint16_t, McapChannel> channels;
};

// One record's content; messages go to the callback.
void record(std::uint8_t op, Cursor c, State& st, const std::function<void(const McapMessage&)>& on_message);

void records(Cursor c, State& st, const std::function<void(const McapMessage&)>& on_message) {
  while (c.at < c.n) {
    const auto op = static_cast<std::uint8_t>(c.le(1));
    const auto len = c.le(8);
    if (c.at + len > c.n) c.fail("a record runs past its chunk");
    record(op, Cursor{c.p + c.at, len, 0, c.file, c.base + c.at}, st, on_message);
    c.at += len;
  }
}

void record(std::uint8_t op, Cursor c, State& st, const std::function<void(const McapMessage&)>& on_message) {
  if (op == 0x03) {  // schema
    const auto id = static_cast<std::uint16_t>(c.le(2));
    st.schemas[id] = c.str();
  } else if (op == 0x04) {  // channel
    McapChannel ch;
    ch.id = static_cast<std::uint16_t>(c.le(2));
    const auto schema = static_cast<std::uint16_t>(c.le(2));
    ch.topic = c.str();
    ch.schema = st.schemas.count(schema) ? st.schemas[schema] : "";
    st.channels[ch.id] = ch;
  } else if (op == 0x05) {  // message
    McapMessage m;
    const auto id = static_cast<std::uint16_t>(c.le(2));
    const auto it = st.channels.find(id);
    if (it == st.channels.end()) c.fail("a message on channel " + std::to_string(id) + ", which has not been defined");
    m.channel = &it->second;
    m.sequence = static_cast<std::uint32_t>(c.le(4));
    m.log_time = c.le(8);
    m.publish_time = c.le(8);
    m.data = c.p + c.at;
    m.size = c.n - c.at;
    on_message(m);
  } else if (op == 0x06) {  // chunk
    c.le(8);
    c.le(8);
    const auto size = c.le(8);
    const auto crc = static_cast<std::uint32_t>(c.le(4));
    const std::string compression = c.str();
    if (!compression.empty()) c.fail("a chunk compressed with " + compression + ", which this reader does not read");
    const auto len = c.le(8);
    if (len != size || c.at + len > c.n) c.fail("a chunk whose sizes disagree");
    if (crc != 0 && static_cast<std::uint32_t>(crc32(0, c.p + c.at, static_cast<uInt>(len))) != crc)
      c.fail("a chunk whose CRC does not match (the file is damaged)");
    records(Cursor{c.p + c.at, len, 0, c.file, c.base + c.at}, st, on_message);
  }
  // Anything else (indexes, statistics, summary, attachments, metadata) is not needed here.
}

}  // namespace

bool read_mcap(const fs::path& file, const std::function<void(const McapMessage&)>& on_message) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot be read");
  const std::string name = file.string();
  std::uint8_t magic[8];
  if (!in.read(reinterpret_cast<char*>(magic), 8) || std::memcmp(magic, kMagic, 8) != 0)
    throw std::runtime_error(name + ": not an MCAP file (its first bytes are not MCAP's magic)");
  State st;
  std::vector<std::uint8_t> content;
  std::uint64_t offset = 8;
  for (;;) {
    std::uint8_t head[9];
    // A file that ends inside a record is what a killed writer leaves: the whole records
    // before it stand, and the caller hears that the file is incomplete.
    if (!in.read(reinterpret_cast<char*>(head), 9)) return false;
    std::uint64_t len = 0;
    for (int i = 0; i < 8; ++i) len |= static_cast<std::uint64_t>(head[1 + i]) << (8 * i);
    if (head[0] == 0x0F || head[0] == 0x02) return true;  // data end, or the footer: no more messages
    content.resize(len);
    if (!in.read(reinterpret_cast<char*>(content.data()), static_cast<std::streamsize>(len))) return false;
    record(head[0], Cursor{content.data(), content.size(), 0, name, offset + 9}, st, on_message);
    offset += 9 + len;
  }
}

namespace {
std::vector<fs::path> mcap_files(const fs::path& dir) {
  std::vector<fs::path> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".mcap") found.push_back(e.path());
  return found;
}
}  // namespace

bool is_bag_dir(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir, ec) && (fs::exists(dir / "metadata.yaml", ec) || !mcap_files(dir).empty());
}

fs::path bag_file(const fs::path& dir) {
  std::ifstream meta(dir / "metadata.yaml");
  std::string line;
  bool in_paths = false;
  while (std::getline(meta, line)) {
    if (line.find("relative_file_paths:") != std::string::npos) {
      in_paths = true;
      continue;
    }
    const auto dash = line.find("- ");
    if (in_paths && dash != std::string::npos) {
      const fs::path f = dir / line.substr(dash + 2);
      if (fs::exists(f)) return f;
      throw std::runtime_error((dir / "metadata.yaml").string() + ": names " + f.string() + ", which is not there");
    }
  }
  const std::vector<fs::path> found = mcap_files(dir);
  if (found.size() == 1) return found.front();
  throw std::runtime_error(dir.string() + ": not a bag (no metadata.yaml naming its file, and " +
                           std::to_string(found.size()) + " .mcap files)");
}

}  // namespace follow::bag
