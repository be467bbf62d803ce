#include <gtest/gtest.h>

#include <cstdlib>

#include "follow_dds/domain.hpp"
#include "follow_dds/errors.hpp"
#include "follow_dds/participant.hpp"
#include "follow_dds/qos.hpp"

namespace follow::dds {
namespace {
namespace fdds = eprosima::fastdds::dds;

class EnvGuard {
 public:
  explicit EnvGuard(const char* name) : name_(name) {
    if (const char* v = std::getenv(name)) saved_ = v;
  }
  ~EnvGuard() {
    if (saved_) setenv(name_, saved_->c_str(), 1); else unsetenv(name_);
  }
 private:
  const char* name_;
  std::optional<std::string> saved_;
};

TEST(Domain, FlagWinsOverEnvironment) {
  EnvGuard guard("ROS_DOMAIN_ID");
  setenv("ROS_DOMAIN_ID", "7", 1);
  EXPECT_EQ(resolve_domain_id(std::nullopt), 7);
  EXPECT_EQ(resolve_domain_id(12), 12);
  unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(resolve_domain_id(std::nullopt), 0);
}

TEST(Domain, OutOfRangeOrGarbageIsAClearError) {
  EnvGuard guard("ROS_DOMAIN_ID");
  setenv("ROS_DOMAIN_ID", "233", 1);
  try {
    resolve_domain_id(std::nullopt);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ROS_DOMAIN_ID=233"), std::string::npos) << e.what();
  }
  setenv("ROS_DOMAIN_ID", "twelve", 1);
  EXPECT_THROW(resolve_domain_id(std::nullopt), ConfigError);
  setenv("ROS_DOMAIN_ID", "12x", 1);
  EXPECT_THROW(resolve_domain_id(std::nullopt), ConfigError);
  EXPECT_THROW(resolve_domain_id(-1), ConfigError);
  EXPECT_EQ(parse_domain_id("232", "--domain"), 232);
}

TEST(Domain, ParticipantRefusesBadDomainBeforeTouchingTheNetwork) {
  ParticipantOptions options;
  options.domain_id = 400;
  EXPECT_THROW(Participant participant(options), ConfigError);
}

TEST(Qos, PresetsMirrorRos) {
  const auto def = writer_qos(QosPreset::kDefault);
  EXPECT_EQ(def.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(def.durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(def.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(def.history().depth, 10);

  const auto sensor = reader_qos(QosPreset::kSensorData);
  EXPECT_EQ(sensor.reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(sensor.durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(sensor.history().depth, 5);

  const auto clock = reader_qos(QosPreset::kClock);
  EXPECT_EQ(clock.reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(clock.history().depth, 1);

  const auto latched = writer_qos(QosPreset::kLatched);
  EXPECT_EQ(latched.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(writer_qos(QosPreset::kDefault, 3).history().depth, 3);
}

TEST(Transport, ProfileNamesParse) {
  EXPECT_EQ(parse_transport_profile("default"), TransportProfile::kDefault);
  EXPECT_EQ(parse_transport_profile("udp"), TransportProfile::kUdpOnly);
  EXPECT_THROW(parse_transport_profile("tcp"), ConfigError);
}

}  // namespace
}  // namespace follow::dds
