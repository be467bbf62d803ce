#pragma once
// What ROS 2 tools read to show nodes: every participant publishes, on
// `ros_discovery_info`, an rmw_dds_common/msg/ParticipantEntitiesInfo naming its nodes and
// the GIDs of each node's readers and writers (reliable, transient local, keep last 1), and
// says `enclave=/;` in its user data. `ros2 node list` and `ros2 node info` are made from it.
//
// The Gid's layout differs between distributions: 24 bytes in Humble (and Foxy, Galactic),
// 16 from Iron on, under the same type name. A reader of the other layout cannot decode
// it, so one is chosen per process: ROS_DISTRO when set (as ROS 2's setup files set it),
// else Humble's, the distribution of the TIAGo stack follow_deploy targets.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace follow::dds {

inline constexpr const char* kParticipantEntitiesInfoType = "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_";
inline constexpr const char* kRosDiscoveryTopic = "ros_discovery_info";

using Guid = std::array<std::uint8_t, 16>;  ///< an RTPS GUID: prefix (12), entity id (4)

/// Bytes of a Gid for `ros_distro` ("humble", "jazzy", ...; empty: Humble's): 24 up to
/// Humble, 16 after. Throws ConfigError for a name that is no ROS 2 distribution.
std::size_t gid_size_for_distro(std::string_view ros_distro);

struct NodeEntities {
  std::string ns;    ///< "/env0"
  std::string name;  ///< "sim_bridge"
  std::vector<Guid> readers, writers;
};

/// The CDR (little-endian, with its encapsulation header) of a ParticipantEntitiesInfo:
/// the participant's GUID and its nodes, each GUID a Gid of `gid_size` bytes (the GUID,
/// then zeros).
std::vector<std::uint8_t> participant_entities_info_cdr(const Guid& participant, const std::vector<NodeEntities>& nodes,
                                                        std::size_t gid_size);

}  // namespace follow::dds
