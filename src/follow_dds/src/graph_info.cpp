#include "follow_dds/graph_info.hpp"

#include <string>

#include "follow_dds/errors.hpp"

namespace follow::dds {

std::size_t gid_size_for_distro(std::string_view d) {
  if (d.empty() || d == "foxy" || d == "galactic" || d == "humble") return 24;
  for (std::string_view later : {"iron", "jazzy", "kilted", "lyrical", "rolling"})
    if (d == later) return 16;
  throw ConfigError("ROS_DISTRO=" + std::string(d) +
                    " is not a ROS 2 distribution this knows (foxy, galactic, humble: 24-byte GIDs; iron, jazzy, "
                    "kilted, lyrical, rolling: 16)");
}

namespace {

// XCDR1 little-endian, aligned from the start of the body (after the encapsulation).
struct Cdr {
  std::vector<std::uint8_t> b{0x00, 0x01, 0x00, 0x00};
  void align(std::size_t n) {
    while ((b.size() - 4) % n != 0) b.push_back(0);
  }
  void u32(std::uint32_t v) {
    align(4);
    for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size() + 1));
    b.insert(b.end(), s.begin(), s.end());
    b.push_back(0);
  }
  void gid(const Guid& g, std::size_t size) {
    b.insert(b.end(), g.begin(), g.end());
    b.insert(b.end(), size - g.size(), 0);
  }
  void gids(const std::vector<Guid>& v, std::size_t size) {
    u32(static_cast<std::uint32_t>(v.size()));
    for (const auto& g : v) gid(g, size);
  }
};

}  // namespace

std::vector<std::uint8_t> participant_entities_info_cdr(const Guid& participant, const std::vector<NodeEntities>& nodes,
                                                        std::size_t gid_size) {
  if (gid_size < 16) throw ConfigError("a Gid holds a 16-byte GUID; " + std::to_string(gid_size) + " bytes is too few");
  Cdr c;
  c.gid(participant, gid_size);
  c.u32(static_cast<std::uint32_t>(nodes.size()));
  for (const auto& n : nodes) {
    c.str(n.ns);
    c.str(n.name);
    c.gids(n.readers, gid_size);
    c.gids(n.writers, gid_size);
  }
  return c.b;
}

}  // namespace follow::dds
