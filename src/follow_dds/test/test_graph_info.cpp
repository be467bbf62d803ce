// ros_discovery_info: our hand-made CDR of ParticipantEntitiesInfo against the type Fast
// DDS generates from the IDL (Humble's layout), and a participant's announcement read by a
// typed reader as `ros2 node list` would read it. (The Cyclone DDS peer also decodes it:
// tests/interop.)
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

#include "follow_dds/errors.hpp"
#include "follow_dds/graph_info.hpp"
#include "follow_dds/names.hpp"
#include "follow_dds/participant.hpp"
#include "geometry_msgs/msg/TwistPubSubTypes.h"
#include "rmw_dds_common/msg/ParticipantEntitiesInfoPubSubTypes.h"

namespace follow::dds {
namespace {

using namespace std::chrono_literals;
namespace rdc = rmw_dds_common::msg;

Guid guid(std::uint8_t seed) {
  Guid g{};
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = static_cast<std::uint8_t>(seed + i);
  return g;
}

rdc::Gid gid(const Guid& g) {
  rdc::Gid out;
  std::array<std::uint8_t, 24> data{};
  std::copy(g.begin(), g.end(), data.begin());
  out.data(data);
  return out;
}

TEST(GraphInfo, OurCdrIsTheGeneratedTypesBytesInHumblesLayout) {
  const std::vector<NodeEntities> nodes = {{"/env0", "sim_bridge", {guid(1), guid(2)}, {guid(3)}},
                                           {"/", "a", {}, {guid(9), guid(10), guid(11)}}};
  rdc::ParticipantEntitiesInfo info;
  info.gid(gid(guid(100)));
  for (const auto& n : nodes) {
    rdc::NodeEntitiesInfo e;
    e.node_namespace(n.ns);
    e.node_name(n.name);
    for (const auto& g : n.readers) e.reader_gid_seq().push_back(gid(g));
    for (const auto& g : n.writers) e.writer_gid_seq().push_back(gid(g));
    info.node_entities_info_seq().push_back(e);
  }
  rdc::ParticipantEntitiesInfoPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&info)());
  ASSERT_TRUE(type.serialize(&info, &payload));
  const auto ours = participant_entities_info_cdr(guid(100), nodes, 24);
  ASSERT_LE(ours.size(), payload.length);
  EXPECT_EQ(std::memcmp(ours.data(), payload.data, ours.size()), 0);
  for (std::uint32_t i = static_cast<std::uint32_t>(ours.size()); i < payload.length; ++i)
    EXPECT_EQ(payload.data[i], 0) << "only alignment padding may follow";
  // Iron's layout: 8 bytes fewer for each of the 1 + 6 GIDs, and read back field by field.
  const auto iron = participant_entities_info_cdr(guid(100), nodes, 16);
  EXPECT_EQ(iron.size(), ours.size() - 8 * 7);
  std::size_t at = 4;
  auto u32 = [&] {
    at = 4 + (at - 4 + 3) / 4 * 4;
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(iron[at + static_cast<std::size_t>(i)]) << (8 * i);
    at += 4;
    return v;
  };
  auto gid16 = [&] {
    Guid g{};
    std::copy(iron.begin() + static_cast<long>(at), iron.begin() + static_cast<long>(at + 16), g.begin());
    at += 16;
    return g;
  };
  auto str = [&] {
    const auto n = u32();
    std::string v(iron.begin() + static_cast<long>(at), iron.begin() + static_cast<long>(at + n - 1));
    at += n;
    return v;
  };
  EXPECT_EQ(gid16(), guid(100));
  ASSERT_EQ(u32(), 2u);
  for (const auto& n : nodes) {
    EXPECT_EQ(str(), n.ns);
    EXPECT_EQ(str(), n.name);
    for (const auto* list : {&n.readers, &n.writers}) {
      ASSERT_EQ(u32(), list->size());
      for (const auto& g : *list) EXPECT_EQ(gid16(), g);
    }
  }
  EXPECT_EQ(at, iron.size());
}

TEST(GraphInfo, TheGidLayoutFollowsRosDistro) {
  EXPECT_EQ(gid_size_for_distro(""), 24u);
  EXPECT_EQ(gid_size_for_distro("humble"), 24u);
  EXPECT_EQ(gid_size_for_distro("jazzy"), 16u);
  EXPECT_EQ(gid_size_for_distro("rolling"), 16u);
  try {
    gid_size_for_distro("hunble");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ROS_DISTRO=hunble"), std::string::npos) << e.what();
  }
}

TEST(GraphInfo, AParticipantAnnouncesItsNodeWithEveryReaderAndWriter) {
  ParticipantOptions o;
  o.name = "graph_probe";
  o.domain_id = 100 + static_cast<int>(getpid() % 100);
  o.ros_namespace = "/env7";
  o.localhost_only = true;
  Participant node(o);
  auto w = node.make_writer<geometry_msgs::msg::TwistPubSubType>("cmd_vel", QosPreset::kDefault);
  auto r = node.make_reader<geometry_msgs::msg::TwistPubSubType>("odom_twist", QosPreset::kDefault);
  // A late joiner, as `ros2 node list` is: transient local hands it the latest.
  o.name = "listener";
  o.ros_namespace = "/";
  o.ros_graph = false;
  Participant tool(o);
  eprosima::fastdds::dds::DataReaderQos qos = reader_qos(QosPreset::kLatched, 10);
  auto info = tool.make_reader<rdc::ParticipantEntitiesInfoPubSubType>("/ros_discovery_info", qos);
  info.wait_for_matched(1, 10s);
  rdc::ParticipantEntitiesInfo got;
  bool found = false;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (!found && std::chrono::steady_clock::now() < deadline) {
    info.wait_for_data(1s);
    while (info.take(got))
      found = found || (got.node_entities_info_seq().size() == 1 &&
                        got.node_entities_info_seq()[0].reader_gid_seq().size() == 1 &&
                        got.node_entities_info_seq()[0].writer_gid_seq().size() == 1);
  }
  ASSERT_TRUE(found) << "no announcement with the reader and the writer";
  const auto& n = got.node_entities_info_seq()[0];
  EXPECT_EQ(n.node_name(), "graph_probe");
  EXPECT_EQ(n.node_namespace(), "/env7");
  const auto p = node.native()->guid();
  EXPECT_EQ(std::memcmp(got.gid().data().data(), p.guidPrefix.value, 12), 0) << "the participant's own GUID";
  EXPECT_EQ(got.gid().data()[23], 0);
}

TEST(GraphInfo, ANodeNameRosWouldRefuseIsRefused) {
  ParticipantOptions o;
  o.name = "9lives";
  o.domain_id = 100 + static_cast<int>(getpid() % 100);
  EXPECT_THROW(Participant p(o), InvalidName);
}

}  // namespace
}  // namespace follow::dds
