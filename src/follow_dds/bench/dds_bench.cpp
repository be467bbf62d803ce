// Transport benchmark: one-way latency and throughput of a 128x128 rgb8 sensor_msgs/Image
// and of a 16-byte message between two processes over Fast DDS, with the workspace's
// default transport profile (shared memory + UDPv4) and ROS default QoS.
//
//   follow_dds_bench [--messages N] [--burst M] [--domain D] [--json FILE]
//
// The driver spawns itself as the receiver; both stamp with CLOCK_MONOTONIC, which is
// one clock for every process on the host, so one-way latency is measured directly.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "follow_bench/msg/ProbePubSubTypes.h"
#include "follow_dds/domain.hpp"
#include "follow_dds/participant.hpp"
#include "follow_dds/process.hpp"
#include "sensor_msgs/msg/ImagePubSubTypes.h"

namespace {

using namespace std::chrono_literals;
using follow::dds::Participant;
using follow::dds::ParticipantOptions;
using follow::dds::QosPreset;

constexpr const char* kTopic = "bench/data";

std::uint64_t now_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::steady_clock::now().time_since_epoch())
                                        .count());
}

struct Args {
  std::string role = "driver";
  std::string kind;
  int messages = 2000;
  int burst = 2000;
  int domain = -1;
  std::string json;
  std::string kinds = "image,probe";
};

[[noreturn]] void usage_error(const std::string& what) {
  std::cerr << "follow_dds_bench: " << what
            << " (usage: follow_dds_bench [--messages N>=1000] [--burst M] [--domain D] [--json FILE])\n";
  std::exit(2);
}

int int_flag(const std::string& flag, const char* value, int min, int max) {
  if (value == nullptr) usage_error(flag + " needs a value");
  char* end = nullptr;
  const long v = std::strtol(value, &end, 10);
  if (*value == '\0' || *end != '\0' || v < min || v > max)
    usage_error(flag + " " + value + " is not an integer in [" + std::to_string(min) + ", " +
                std::to_string(max) + "]");
  return static_cast<int>(v);
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    if (f == "--role" && v) { a.role = v; ++i; }
    else if (f == "--kind" && v) { a.kind = v; ++i; }
    else if (f == "--messages") { a.messages = int_flag(f, v, 1000, 1000000); ++i; }
    else if (f == "--burst") { a.burst = int_flag(f, v, 1, 1000000); ++i; }
    else if (f == "--domain") { a.domain = int_flag(f, v, 0, follow::dds::kMaxDomainId); ++i; }
    else if (f == "--json" && v) { a.json = v; ++i; }
    else if (f == "--kinds" && v) { a.kinds = v; ++i; }
    else if (f == "--help" || f == "-h") {
      std::cout << "follow_dds_bench [--messages N] [--burst M] [--domain D] [--json FILE]\n"
                   "  one-way latency (median, p99 over N paced messages, N >= 1000) and\n"
                   "  throughput (M back-to-back messages) of a 128x128 rgb8 Image and a\n"
                   "  16-byte message between two processes over Fast DDS.\n";
      std::exit(0);
    } else usage_error("unknown argument '" + f + "'");
  }
  return a;
}

ParticipantOptions options(const Args& a, const char* name) {
  ParticipantOptions o;
  o.name = name;
  if (a.domain >= 0) o.domain_id = a.domain;
  return o;
}

// Message traits: how a kind is stamped and sized.
struct ImageKind {
  using PubSub = sensor_msgs::msg::ImagePubSubType;
  static sensor_msgs::msg::Image make() {
    sensor_msgs::msg::Image m;
    m.height(128);
    m.width(128);
    m.encoding("rgb8");
    m.step(128 * 3);
    m.data().assign(128 * 128 * 3, 127);
    m.header().frame_id("camera");
    return m;
  }
  static void stamp(sensor_msgs::msg::Image& m, std::uint64_t seq, std::uint64_t t) {
    m.header().stamp().sec(static_cast<int32_t>(seq));
    m.header().stamp().nanosec(0);
    std::memcpy(m.data().data(), &t, sizeof t);
  }
  static std::pair<std::uint64_t, std::uint64_t> read(const sensor_msgs::msg::Image& m) {
    std::uint64_t t = 0;
    std::memcpy(&t, m.data().data(), sizeof t);
    return {static_cast<std::uint64_t>(m.header().stamp().sec()), t};
  }
  static std::size_t payload_bytes() { return 128 * 128 * 3; }
  static const char* label() { return "sensor_msgs/Image 128x128 rgb8"; }
};

struct ProbeKind {
  using PubSub = follow_bench::msg::ProbePubSubType;
  static follow_bench::msg::Probe make() { return {}; }
  static void stamp(follow_bench::msg::Probe& m, std::uint64_t seq, std::uint64_t t) {
    m.seq(seq);
    m.send_ns(t);
  }
  static std::pair<std::uint64_t, std::uint64_t> read(const follow_bench::msg::Probe& m) {
    return {m.seq(), m.send_ns()};
  }
  static std::size_t payload_bytes() { return 16; }
  static const char* label() { return "16-byte message"; }
};

template <class Kind>
int run_receiver(const Args& a) {
  Participant participant(options(a, "bench_receiver"));
  // Deep enough for the whole burst: throughput without overwritten samples.
  auto reader = participant.make_reader<typename Kind::PubSub>(
      kTopic, follow::dds::reader_qos(QosPreset::kDefault, a.messages + a.burst));
  std::vector<double> latency_us;
  latency_us.reserve(static_cast<std::size_t>(a.messages));
  int burst_seen = 0;
  std::uint64_t burst_first = 0, burst_last = 0;
  auto msg = Kind::make();
  const int total = a.messages + a.burst;
  int seen = 0;
  while (seen < total) {
    if (!reader.wait_for_data(10s)) break;  // sender gone: report what arrived
    while (reader.take(msg)) {
      const std::uint64_t t = now_ns();
      const auto [seq, sent] = Kind::read(msg);
      ++seen;
      if (seq < static_cast<std::uint64_t>(a.messages)) {
        latency_us.push_back(static_cast<double>(t - sent) / 1e3);
      } else {
        if (burst_seen++ == 0) burst_first = sent;
        burst_last = t;
      }
    }
  }
  std::sort(latency_us.begin(), latency_us.end());
  auto pct = [&](double p) {
    if (latency_us.empty()) return -1.0;
    return latency_us[static_cast<std::size_t>(p * static_cast<double>(latency_us.size() - 1))];
  };
  std::printf("%zu %.3f %.3f %d %.6f\n", latency_us.size(), pct(0.5), pct(0.99), burst_seen,
              static_cast<double>(burst_last - burst_first) / 1e9);
  return 0;
}

struct Result {
  std::string label;
  std::size_t bytes = 0;
  std::size_t latency_n = 0;
  double median_us = 0, p99_us = 0;
  int burst_n = 0;
  double burst_s = 0;
  double msgs_per_s() const { return burst_s > 0 ? burst_n / burst_s : 0; }
  double mb_per_s() const { return msgs_per_s() * static_cast<double>(bytes) / 1e6; }
};

template <class Kind>
Result run_sender(const Args& a, const std::string& kind) {
  Participant participant(options(a, "bench_sender"));
  // ROS default reliability; the history holds the whole burst and heartbeats come often
  // enough that repairs and acknowledgments do not wait for the 3 s default period.
  auto qos = follow::dds::writer_qos(QosPreset::kDefault, a.messages + a.burst);
  qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0.02);
  auto writer = participant.make_writer<typename Kind::PubSub>(kTopic, qos);
  std::vector<std::string> argv = {follow::proc::executable_dir() + "/follow_dds_bench", "--role",
                                   "receiver", "--kind", kind, "--messages",
                                   std::to_string(a.messages), "--burst", std::to_string(a.burst)};
  if (a.domain >= 0) { argv.push_back("--domain"); argv.push_back(std::to_string(a.domain)); }
  follow::proc::SpawnOptions spawn;
  spawn.capture_stdout = true;
  follow::proc::Child receiver(argv, spawn);
  writer.wait_for_matched(1, 20s);
  std::this_thread::sleep_for(200ms);  // let the reader side finish matching too

  auto msg = Kind::make();
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < a.messages; ++i) {  // paced at 1 kHz: latency without queueing
    next += 1ms;
    std::this_thread::sleep_until(next);
    Kind::stamp(msg, static_cast<std::uint64_t>(i), now_ns());
    writer.write(msg);
  }
  writer.wait_for_acknowledgments(5s);
  for (int i = 0; i < a.burst; ++i) {  // back to back
    Kind::stamp(msg, static_cast<std::uint64_t>(a.messages + i), now_ns());
    writer.write(msg);
  }
  writer.wait_for_acknowledgments(20s);

  const auto status = receiver.wait_for(30s);
  const std::string out = receiver.read_output(1s);
  if (!status || !status->ok())
    throw std::runtime_error("receiver for " + kind + " " +
                             (status ? status->describe() : std::string("did not finish")));
  Result r;
  r.label = Kind::label();
  r.bytes = Kind::payload_bytes();
  std::istringstream in(out);
  if (!(in >> r.latency_n >> r.median_us >> r.p99_us >> r.burst_n >> r.burst_s))
    throw std::runtime_error("receiver for " + kind + " printed '" + out + "'");
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Args a = parse(argc, argv);
    if (a.role == "receiver") {
      if (a.kind == "image") return run_receiver<ImageKind>(a);
      if (a.kind == "probe") return run_receiver<ProbeKind>(a);
      usage_error("unknown --kind '" + a.kind + "'");
    }
    std::vector<Result> results;
    if (a.kinds.find("image") != std::string::npos) results.push_back(run_sender<ImageKind>(a, "image"));
    if (a.kinds.find("probe") != std::string::npos) results.push_back(run_sender<ProbeKind>(a, "probe"));
    std::printf("Fast DDS, two processes, default transport (SHM + UDPv4), ROS default QoS\n");
    std::printf("%-32s %8s %7s %12s %9s %12s %9s\n", "message", "bytes", "n", "median_us", "p99_us",
                "burst_msg/s", "MB/s");
    for (const auto& r : results)
      std::printf("%-32s %8zu %7zu %12.1f %9.1f %12.0f %9.1f\n", r.label.c_str(), r.bytes,
                  r.latency_n, r.median_us, r.p99_us, r.msgs_per_s(), r.mb_per_s());
    std::ostringstream json;
    json << "{\"benchmark\":\"dds_transport\",\"results\":[";
    for (std::size_t i = 0; i < results.size(); ++i) {
      const auto& r = results[i];
      json << (i ? "," : "") << "{\"message\":\"" << r.label << "\",\"bytes\":" << r.bytes
           << ",\"latency_samples\":" << r.latency_n << ",\"one_way_median_us\":" << r.median_us
           << ",\"one_way_p99_us\":" << r.p99_us << ",\"burst_messages\":" << r.burst_n
           << ",\"throughput_msgs_per_s\":" << r.msgs_per_s()
           << ",\"throughput_mb_per_s\":" << r.mb_per_s() << "}";
    }
    json << "]}";
    std::printf("%s\n", json.str().c_str());
    if (!a.json.empty()) std::ofstream(a.json) << json.str() << "\n";
    for (const auto& r : results)
      if (r.latency_n < static_cast<std::size_t>(a.messages)) {
        std::fprintf(stderr, "follow_dds_bench: %s: only %zu of %d latency samples arrived\n",
                     r.label.c_str(), r.latency_n, a.messages);
        return 1;
      }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "follow_dds_bench: %s\n", e.what());
    return 1;
  }
}
