// DDS-Security from an SROS2-style keystore: what create_keystore writes checks, and other
// tools read it (openssl verifies the signed documents); every bad file stops a node with
// one line naming it; secured participants talk, and one without credentials is never
// matched with them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "follow_dds/errors.hpp"
#include "follow_dds/participant.hpp"
#include "follow_dds/process.hpp"
#include "follow_dds/security.hpp"
#include "geometry_msgs/msg/TwistPubSubTypes.h"

namespace follow::dds {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The error check_enclave gives, "" when none.
std::string check_error(const fs::path& keystore, const std::string& enclave) {
  try {
    check_enclave(keystore, enclave);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

class Security : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("security_" + std::to_string(getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    for (const char* v : {"ROS_SECURITY_ENABLE", "ROS_SECURITY_KEYSTORE", "ROS_SECURITY_ENCLAVE_OVERRIDE",
                          "ROS_SECURITY_STRATEGY"})
      unsetenv(v);
  }
  void TearDown() override {
    SetUp();
    fs::remove_all(dir_);
  }
  ParticipantOptions options(const char* name, bool secure = true) const {
    ParticipantOptions o;
    o.name = name;
    o.domain_id = 100 + static_cast<int>((getpid() + 11) % 100);
    o.localhost_only = true;
    o.security_from_environment = secure;
    return o;
  }
  fs::path dir_;
};

TEST_F(Security, AKeystoreOfEnclavesChecksAndOpensslVerifiesItsDocuments) {
  create_keystore(dir_ / "ks", {{"/", "/env0/sim_bridge"}, 30, 0, 232});
  EXPECT_EQ(check_error(dir_ / "ks", "/"), "");
  EXPECT_EQ(check_error(dir_ / "ks", "/env0/sim_bridge"), "");
  const fs::path e = dir_ / "ks" / "enclaves" / "env0" / "sim_bridge";
  for (const char* f : {"cert.pem", "key.pem", "identity_ca.cert.pem", "permissions_ca.cert.pem", "governance.p7s",
                        "permissions.xml", "permissions.p7s"})
    EXPECT_TRUE(fs::exists(e / f)) << f;
  EXPECT_NE(slurp(e / "permissions.xml").find("<subject_name>CN=/env0/sim_bridge</subject_name>"), std::string::npos);
  // openssl, as SROS2's documents are checked: the signature and the signed XML.
  follow::proc::SpawnOptions o;
  o.capture_stdout = true;
  for (const char* doc : {"governance.p7s", "permissions.p7s"}) {
    follow::proc::Child v({"openssl", "smime", "-verify", "-in", (e / doc).string(), "-CAfile",
                           (e / "permissions_ca.cert.pem").string()},
                          o);
    const std::string out = v.read_output(20s);
    const auto st = v.wait_for(20s);
    ASSERT_TRUE(st && st->ok()) << doc << ": openssl smime -verify " << (st ? st->describe() : "timed out");
    EXPECT_NE(out.find("<dds"), std::string::npos) << out;
  }
  EXPECT_THROW(create_keystore(dir_ / "ks"), std::runtime_error) << "a keystore is not made over another";
}

TEST_F(Security, EveryBadFileStopsTheNodeNamingIt) {
  create_keystore(dir_ / "ks", {{"/", "/gone", "/tampered"}, 30, 0, 232});
  const fs::path enclaves = dir_ / "ks" / "enclaves";
  // Missing.
  fs::remove(enclaves / "gone" / "permissions.p7s");
  EXPECT_EQ(check_error(dir_ / "ks", "/gone"), (enclaves / "gone" / "permissions.p7s").string() + ": missing");
  // Expired.
  create_enclave(dir_ / "ks", "/old", {{}, -1, 0, 232});
  EXPECT_EQ(check_error(dir_ / "ks", "/old"), (enclaves / "old" / "cert.pem").string() + ": the certificate has expired");
  // A permissions document changed after it was signed.
  std::string p7s = slurp(enclaves / "tampered" / "permissions.p7s");
  const auto at = p7s.find("<topic>*</topic>");
  ASSERT_NE(at, std::string::npos);
  p7s.replace(at, 16, "<topic>x</topic>");
  std::ofstream(enclaves / "tampered" / "permissions.p7s") << p7s;
  const std::string tampered = check_error(dir_ / "ks", "/tampered");
  EXPECT_EQ(tampered.rfind((enclaves / "tampered" / "permissions.p7s").string() +
                               ": its signature does not verify against the permissions CA",
                           0),
            0u)
      << tampered;
  // An identity from another keystore.
  create_keystore(dir_ / "other", {{"/"}, 30, 0, 232});
  fs::copy_file(dir_ / "other" / "enclaves" / "cert.pem", enclaves / "cert.pem", fs::copy_options::overwrite_existing);
  const std::string foreign = check_error(dir_ / "ks", "/");
  EXPECT_EQ(foreign.rfind((enclaves / "cert.pem").string() + ": not signed by the identity CA", 0), 0u) << foreign;
}

TEST_F(Security, TheStrategySaysWhatAMissingEnclaveMeans) {
  create_keystore(dir_ / "ks", {{"/"}, 30, 0, 232});
  setenv("ROS_SECURITY_ENABLE", "true", 1);
  setenv("ROS_SECURITY_KEYSTORE", (dir_ / "ks").c_str(), 1);
  EXPECT_TRUE(security_from_environment("n").has_value());
  setenv("ROS_SECURITY_ENCLAVE_OVERRIDE", "/nowhere", 1);
  setenv("ROS_SECURITY_STRATEGY", "Enforce", 1);
  EXPECT_THROW(security_from_environment("n"), ConfigError);
  EXPECT_THROW(Participant p(options("enforced")), ConfigError) << "never an unsecured participant under Enforce";
  setenv("ROS_SECURITY_STRATEGY", "Permissive", 1);
  EXPECT_FALSE(security_from_environment("n").has_value());
  setenv("ROS_SECURITY_STRATEGY", "Sometimes", 1);
  EXPECT_THROW(security_from_environment("n"), ConfigError);
  unsetenv("ROS_SECURITY_KEYSTORE");
  setenv("ROS_SECURITY_STRATEGY", "Enforce", 1);
  EXPECT_THROW(security_from_environment("n"), ConfigError);
}

TEST_F(Security, SecuredParticipantsTalkAndAStrangerIsNeverMatched) {
  create_keystore(dir_ / "ks", {{"/"}, 30, 0, 232});
  setenv("ROS_SECURITY_ENABLE", "true", 1);
  setenv("ROS_SECURITY_KEYSTORE", (dir_ / "ks").c_str(), 1);
  setenv("ROS_SECURITY_STRATEGY", "Enforce", 1);
  Participant robot(options("robot"));
  Participant driver(options("driver"));
  auto cmd = robot.make_reader<geometry_msgs::msg::TwistPubSubType>("/cmd_vel", QosPreset::kDefault);
  auto drive = driver.make_writer<geometry_msgs::msg::TwistPubSubType>("/cmd_vel", QosPreset::kDefault);
  drive.wait_for_matched(1, 20s);
  cmd.wait_for_matched(1, 20s);
  geometry_msgs::msg::Twist t;
  t.linear().x(0.25);
  ASSERT_TRUE(drive.write(t));
  ASSERT_TRUE(cmd.wait_for_data(10s));
  geometry_msgs::msg::Twist got;
  ASSERT_TRUE(cmd.take(got));
  EXPECT_EQ(got.linear().x(), 0.25);
  // A participant without credentials, on the same topic: never matched, its commands never arrive.
  Participant stranger(options("stranger", false));
  auto rogue = stranger.make_writer<geometry_msgs::msg::TwistPubSubType>("/cmd_vel", QosPreset::kDefault);
  t.linear().x(-1.0);
  const auto until = std::chrono::steady_clock::now() + 4s;
  while (std::chrono::steady_clock::now() < until) {
    rogue.write(t);
    drive.write(got);
    std::this_thread::sleep_for(50ms);
    EXPECT_EQ(rogue.matched(), 0);
    while (cmd.take(got)) EXPECT_EQ(got.linear().x(), 0.25) << "a stranger's command arrived";
  }
  EXPECT_EQ(cmd.matched(), 1) << "only the secured writer";
}

}  // namespace
}  // namespace follow::dds
