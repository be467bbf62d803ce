// A Cyclone DDS participant that talks to our Fast DDS code as a ROS 2 node on
// rmw_cyclonedds would: types compiled by idlc from the same ROS-style IDL, registered
// under ROS's DDS type names, on rt/ topics with ROS QoS.
//
//   cyclone_peer --mode receive|publish|list|camera|nodes --domain D [--timeout S]
//
// receive: takes one sample of each message our side publishes, checks every field
//          against interop_values.hpp, prints one line per topic; exit 0 when all match.
// publish: writes geometry_msgs/Twist on rt/cmd_vel every 20 ms until the timeout.
// list:    prints the topics it discovers as `ros2 topic list -t` shows them.
// camera:  a camera driver: sensor_msgs/Image 320x240 bgr8 on rt/interop_camera/image_raw,
//          best effort, every 100 ms with advancing stamps, until the timeout.
// nodes:   reads ros_discovery_info as `ros2 node list` does (Humble's Gid layout) and
//          prints each participant's nodes with their reader and writer counts, and each
//          discovered participant's GUID and user data.
#include <dds/dds.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "geometry_msgs/msg/PoseStamped.h"
#include "geometry_msgs/msg/Twist.h"
#include "interop_values.hpp"
#include "nav_msgs/msg/Odometry.h"
#include "rmw_dds_common/msg/ParticipantEntitiesInfo.h"
#include "rosgraph_msgs/msg/Clock.h"
#include "sensor_msgs/msg/Image.h"
#include "tf2_msgs/msg/TFMessage.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Checker {
  const char* topic;
  int mismatches = 0;
  void fail(const std::string& field, const std::string& expected, const std::string& got) {
    if (mismatches++ < 8)
      std::printf("MISMATCH %s %s: expected %s, got %s\n", topic, field.c_str(), expected.c_str(), got.c_str());
  }
  void num(const std::string& field, double expected, double got) {
    if (!(expected == got)) fail(field, std::to_string(expected), std::to_string(got));
  }
  void str(const std::string& field, const char* expected, const char* got) {
    if (got == nullptr || std::strcmp(expected, got) != 0) fail(field, expected, got ? got : "(null)");
  }
  void vec3(const std::string& field, const double (&e)[3], double x, double y, double z) {
    num(field + ".x", e[0], x); num(field + ".y", e[1], y); num(field + ".z", e[2], z);
  }
  void quat(const std::string& field, const double (&e)[4], const geometry_msgs_msg_Quaternion& q) {
    num(field + ".x", e[0], q.x); num(field + ".y", e[1], q.y);
    num(field + ".z", e[2], q.z); num(field + ".w", e[3], q.w);
  }
  void header(const std_msgs_msg_Header& h, const char* frame) {
    num("header.stamp.sec", interop::kStampSec, h.stamp.sec);
    num("header.stamp.nanosec", interop::kStampNanosec, h.stamp.nanosec);
    str("header.frame_id", frame, h.frame_id);
  }
};

// idlc names types "pkg::msg::Name"; ROS on DDS names them "pkg::msg::dds_::Name_".
std::unique_ptr<dds_topic_descriptor_t> ros_descriptor(const dds_topic_descriptor_t& base,
                                                       std::string& storage) {
  std::string name = base.m_typename;
  const auto cut = name.rfind("::");
  storage = name.substr(0, cut) + "::dds_::" + name.substr(cut + 2) + "_";
  auto d = std::make_unique<dds_topic_descriptor_t>(base);
  d->m_typename = storage.c_str();
  return d;
}

struct Endpoint {
  std::string type_name;
  std::unique_ptr<dds_topic_descriptor_t> descriptor;
  dds_entity_t topic = 0;
  dds_entity_t entity = 0;
};

void make_endpoint(Endpoint& e, dds_entity_t participant, const dds_topic_descriptor_t& base,
                   const char* dds_topic, bool reliable, int depth, bool writer, bool transient_local = false) {
  e.descriptor = ros_descriptor(base, e.type_name);
  e.topic = dds_create_topic(participant, e.descriptor.get(), dds_topic, nullptr, nullptr);
  if (e.topic < 0) {
    std::fprintf(stderr, "cyclone_peer: dds_create_topic %s: %s\n", dds_topic, dds_strretcode(-e.topic));
    std::exit(3);
  }
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_SECS(1));
  dds_qset_durability(qos, transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, depth);
  e.entity = writer ? dds_create_writer(participant, e.topic, qos, nullptr)
                    : dds_create_reader(participant, e.topic, qos, nullptr);
  dds_delete_qos(qos);
  if (e.entity < 0) {
    std::fprintf(stderr, "cyclone_peer: endpoint on %s: %s\n", dds_topic, dds_strretcode(-e.entity));
    std::exit(3);
  }
}

// Takes one sample and hands it to `check`; true when one was taken.
template <class T, class F>
bool take_one(dds_entity_t reader, F&& check) {
  void* samples[1] = {nullptr};
  dds_sample_info_t info[1];
  const dds_return_t n = dds_take(reader, samples, info, 1, 1);
  if (n <= 0) return false;
  const bool valid = info[0].valid_data;
  if (valid) check(*static_cast<const T*>(samples[0]));
  dds_return_loan(reader, samples, n);
  return valid;
}

int receive(dds_entity_t participant, double timeout_s) {
  using namespace interop;
  Endpoint twist, image, odom, clock, pose, tf;
  make_endpoint(twist, participant, geometry_msgs_msg_Twist_desc, "rt/interop/cmd_vel", true, 10, false);
  make_endpoint(image, participant, sensor_msgs_msg_Image_desc, "rt/interop/camera/image_raw", true, 10, false);
  make_endpoint(odom, participant, nav_msgs_msg_Odometry_desc, "rt/interop/odom", true, 10, false);
  make_endpoint(clock, participant, rosgraph_msgs_msg_Clock_desc, "rt/clock", false, 1, false);
  make_endpoint(pose, participant, geometry_msgs_msg_PoseStamped_desc, "rt/interop/person/pose", true, 10, false);
  make_endpoint(tf, participant, tf2_msgs_msg_TFMessage_desc, "rt/tf", true, 10, false);

  struct Slot { Endpoint* e; const char* name; bool done; int mismatches; };
  Slot slots[] = {{&twist, "/interop/cmd_vel", false, 0}, {&image, "/interop/camera/image_raw", false, 0},
                  {&odom, "/interop/odom", false, 0},     {&clock, "/clock", false, 0},
                  {&pose, "/interop/person/pose", false, 0}, {&tf, "/tf", false, 0}};
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  int left = 6;
  while (left > 0 && Clock::now() < deadline) {
    for (Slot& s : slots) {
      if (s.done) continue;
      Checker c{s.name};
      bool got = false;
      if (s.e == &twist) {
        got = take_one<geometry_msgs_msg_Twist>(s.e->entity, [&](const geometry_msgs_msg_Twist& m) {
          c.vec3("linear", kTwistLinear, m.linear.x, m.linear.y, m.linear.z);
          c.vec3("angular", kTwistAngular, m.angular.x, m.angular.y, m.angular.z);
        });
      } else if (s.e == &image) {
        got = take_one<sensor_msgs_msg_Image>(s.e->entity, [&](const sensor_msgs_msg_Image& m) {
          c.header(m.header, kImageFrame);
          c.num("height", kImageHeight, m.height);
          c.num("width", kImageWidth, m.width);
          c.str("encoding", kImageEncoding, m.encoding);
          c.num("is_bigendian", 0, m.is_bigendian);
          c.num("step", kImageStep, m.step);
          c.num("data.size", static_cast<double>(kImageBytes), m.data._length);
          for (std::size_t i = 0; i < m.data._length && i < kImageBytes; ++i)
            if (m.data._buffer[i] != image_byte(i))
              c.num("data[" + std::to_string(i) + "]", image_byte(i), m.data._buffer[i]);
        });
      } else if (s.e == &odom) {
        got = take_one<nav_msgs_msg_Odometry>(s.e->entity, [&](const nav_msgs_msg_Odometry& m) {
          c.header(m.header, kOdomFrame);
          c.str("child_frame_id", kOdomChild, m.child_frame_id);
          const auto& p = m.pose.pose;
          c.vec3("pose.pose.position", kOdomPosition, p.position.x, p.position.y, p.position.z);
          c.quat("pose.pose.orientation", kOdomOrientation, p.orientation);
          for (std::size_t i = 0; i < 36; ++i) {
            c.num("pose.covariance[" + std::to_string(i) + "]", pose_covariance(i), m.pose.covariance[i]);
            c.num("twist.covariance[" + std::to_string(i) + "]", twist_covariance(i), m.twist.covariance[i]);
          }
          const auto& t = m.twist.twist;
          c.vec3("twist.twist.linear", kOdomLinear, t.linear.x, t.linear.y, t.linear.z);
          c.vec3("twist.twist.angular", kOdomAngular, t.angular.x, t.angular.y, t.angular.z);
        });
      } else if (s.e == &clock) {
        got = take_one<rosgraph_msgs_msg_Clock>(s.e->entity, [&](const rosgraph_msgs_msg_Clock& m) {
          c.num("clock.sec", kStampSec, m.clock.sec);
          c.num("clock.nanosec", kStampNanosec, m.clock.nanosec);
        });
      } else if (s.e == &pose) {
        got = take_one<geometry_msgs_msg_PoseStamped>(s.e->entity, [&](const geometry_msgs_msg_PoseStamped& m) {
          c.header(m.header, kPoseFrame);
          c.vec3("pose.position", kPosePosition, m.pose.position.x, m.pose.position.y, m.pose.position.z);
          c.quat("pose.orientation", kPoseOrientation, m.pose.orientation);
        });
      } else {
        got = take_one<tf2_msgs_msg_TFMessage>(s.e->entity, [&](const tf2_msgs_msg_TFMessage& m) {
          c.num("transforms.size", kTfCount, m.transforms._length);
          for (std::size_t i = 0; i < m.transforms._length && i < kTfCount; ++i) {
            const auto& t = m.transforms._buffer[i];
            const std::string f = "transforms[" + std::to_string(i) + "]";
            c.header(t.header, kTfParent[i]);
            c.str(f + ".child_frame_id", kTfChild[i], t.child_frame_id);
            c.vec3(f + ".translation", kTfTranslation[i], t.transform.translation.x,
                   t.transform.translation.y, t.transform.translation.z);
            c.quat(f + ".rotation", kTfRotation[i], t.transform.rotation);
          }
        });
      }
      if (got) {
        s.done = true;
        s.mismatches = c.mismatches;
        --left;
        std::printf("%s %s [%s]\n", c.mismatches == 0 ? "OK" : "BAD", s.name, s.e->type_name.c_str());
        std::fflush(stdout);
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  int bad = 0;
  for (const Slot& s : slots) {
    if (!s.done) std::printf("MISSING %s: no sample within %.1f s\n", s.name, timeout_s);
    bad += (!s.done || s.mismatches != 0) ? 1 : 0;
  }
  return bad == 0 ? 0 : 1;
}

int publish(dds_entity_t participant, double timeout_s) {
  Endpoint twist;
  make_endpoint(twist, participant, geometry_msgs_msg_Twist_desc, "rt/cmd_vel", true, 10, true);
  geometry_msgs_msg_Twist m{};
  m.linear = {interop::kPeerTwistLinear[0], interop::kPeerTwistLinear[1], interop::kPeerTwistLinear[2]};
  m.angular = {interop::kPeerTwistAngular[0], interop::kPeerTwistAngular[1], interop::kPeerTwistAngular[2]};
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < deadline) {
    dds_write(twist.entity, &m);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return 0;
}

int camera(dds_entity_t participant, double timeout_s) {
  Endpoint image;
  make_endpoint(image, participant, sensor_msgs_msg_Image_desc, "rt/interop_camera/image_raw", false, 5, true);
  constexpr std::uint32_t kW = 320, kH = 240;
  std::string pixels(kW * kH * 3, '\0');
  for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<char>((i * 13) >> 4);
  sensor_msgs_msg_Image m{};
  m.header.frame_id = const_cast<char*>("head_front_camera_rgb_optical_frame");
  m.height = kH;
  m.width = kW;
  m.encoding = const_cast<char*>("bgr8");
  m.step = kW * 3;
  m.data._length = m.data._maximum = static_cast<std::uint32_t>(pixels.size());
  m.data._buffer = reinterpret_cast<std::uint8_t*>(pixels.data());
  m.data._release = false;
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  for (std::int32_t i = 1; Clock::now() < deadline; ++i) {
    m.header.stamp.sec = i / 10;
    m.header.stamp.nanosec = static_cast<std::uint32_t>((i % 10) * 100000000);
    dds_write(image.entity, &m);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return 0;
}

// As `ros2 topic list -t` prints: "/name [pkg/msg/Type]", for rt/ topics with ROS types.
int list(dds_entity_t participant, double duration_s) {
  const dds_entity_t readers[2] = {
      dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
      dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr)};
  std::set<std::string> lines;
  const auto deadline = Clock::now() + std::chrono::duration<double>(duration_s);
  while (Clock::now() < deadline) {
    for (dds_entity_t r : readers) {
      void* samples[16] = {nullptr};
      dds_sample_info_t info[16];
      const dds_return_t n = dds_take(r, samples, info, 16, 16);
      for (dds_return_t i = 0; i < n; ++i) {
        if (!info[i].valid_data) continue;
        const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
        const std::string topic = ep->topic_name, type = ep->type_name;
        const auto mark = type.find("::dds_::");
        if (topic.rfind("rt/", 0) != 0 || mark == std::string::npos || type.back() != '_') continue;
        std::string ros_type = type.substr(0, mark) + "/" + type.substr(mark + 8, type.size() - mark - 9);
        ros_type.replace(ros_type.find("::"), 2, "/");
        lines.insert(topic.substr(2) + " [" + ros_type + "]");
      }
      if (n > 0) dds_return_loan(r, samples, n);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (const auto& l : lines) std::printf("%s\n", l.c_str());
  return 0;
}

std::string hex(const std::uint8_t* p, std::size_t n) {
  std::string out;
  char b[3];
  for (std::size_t i = 0; i < n; ++i) {
    std::snprintf(b, sizeof b, "%02x", p[i]);
    out += b;
  }
  return out;
}

int nodes(dds_entity_t participant, double duration_s) {
  Endpoint info;
  make_endpoint(info, participant, rmw_dds_common_msg_ParticipantEntitiesInfo_desc, "rt/ros_discovery_info", true, 64,
                false, true);
  const dds_entity_t parts = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr);
  std::map<std::string, std::vector<std::string>> latest;  // participant GID -> its nodes' lines
  std::set<std::string> participants;
  const auto deadline = Clock::now() + std::chrono::duration<double>(duration_s);
  while (Clock::now() < deadline) {
    void* samples[16] = {nullptr};
    dds_sample_info_t si[16];
    dds_return_t n = dds_take(info.entity, samples, si, 16, 16);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!si[i].valid_data) continue;
      const auto* m = static_cast<const rmw_dds_common_msg_ParticipantEntitiesInfo*>(samples[i]);
      std::vector<std::string> lines;
      for (std::uint32_t k = 0; k < m->node_entities_info_seq._length; ++k) {
        const auto& e = m->node_entities_info_seq._buffer[k];
        const std::string ns = e.node_namespace;
        lines.push_back("NODE " + (ns == "/" ? "" : ns) + "/" + e.node_name + " readers " +
                        std::to_string(e.reader_gid_seq._length) + " writers " + std::to_string(e.writer_gid_seq._length) +
                        " participant " + hex(m->gid.data, 16) + " padding " + hex(m->gid.data + 16, 8));
      }
      latest[hex(m->gid.data, 16)] = lines;
    }
    if (n > 0) dds_return_loan(info.entity, samples, n);
    n = dds_take(parts, samples, si, 16, 16);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!si[i].valid_data) continue;
      const auto* p = static_cast<const dds_builtintopic_participant_t*>(samples[i]);
      void* data = nullptr;
      size_t size = 0;
      std::string user;
      if (dds_qget_userdata(p->qos, &data, &size) && data != nullptr) {
        user.assign(static_cast<const char*>(data), size);
        dds_free(data);
      }
      participants.insert("PARTICIPANT " + hex(p->key.v, 16) + " userdata " + user);
    }
    if (n > 0) dds_return_loan(parts, samples, n);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (const auto& p : participants) std::printf("%s\n", p.c_str());
  for (const auto& [gid, lines] : latest)
    for (const auto& l : lines) std::printf("%s\n", l.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string mode;
  int domain = -1;
  double timeout_s = 20.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string f = argv[i];
    if (f == "--mode") mode = argv[i + 1];
    else if (f == "--domain") domain = std::atoi(argv[i + 1]);
    else if (f == "--timeout") timeout_s = std::atof(argv[i + 1]);
  }
  if (mode.empty() || domain < 0 || domain > 232 || !(timeout_s > 0)) {
    std::fprintf(stderr, "usage: cyclone_peer --mode receive|publish|list|camera|nodes --domain D [--timeout S]\n");
    return 2;
  }
  const dds_entity_t dom = dds_create_domain(static_cast<dds_domainid_t>(domain), interop::kCycloneConfig);
  if (dom < 0) {
    std::fprintf(stderr, "cyclone_peer: dds_create_domain: %s\n", dds_strretcode(-dom));
    return 3;
  }
  const dds_entity_t participant = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (participant < 0) {
    std::fprintf(stderr, "cyclone_peer: dds_create_participant: %s\n", dds_strretcode(-participant));
    return 3;
  }
  int rc = 2;
  if (mode == "receive") rc = receive(participant, timeout_s);
  else if (mode == "publish") rc = publish(participant, timeout_s);
  else if (mode == "list") rc = list(participant, timeout_s);
  else if (mode == "camera") rc = camera(participant, timeout_s);
  else if (mode == "nodes") rc = nodes(participant, timeout_s);
  else std::fprintf(stderr, "cyclone_peer: unknown mode '%s'\n", mode.c_str());
  std::fflush(stdout);
  dds_delete(dom);
  return rc;
}
