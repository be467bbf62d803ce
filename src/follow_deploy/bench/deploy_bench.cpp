// deploy_bench: frame-in to command-out latency of follow_deploy, through DDS. It spawns
// the installed node on a domain of its own, publishes camera frames (640x480 bgr8 by
// default, the TIAGo head camera's) one at a time, and times each frame's write to the
// arrival of the velocity command the node publishes for it. The node runs as on a robot
// (the person detector included), with commands only at policy steps so that each
// command answers one frame.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>
#include <vector>

#include "follow_dds/participant.hpp"
#include "follow_dds/process.hpp"
#include "follow_dds/waiter.hpp"
#include "follow_node/convert.hpp"
#include "follow_msgs/msg/DeployStatusPubSubTypes.h"
#include "geometry_msgs/msg/TwistPubSubTypes.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"

int main(int argc, char** argv) {
  using Clock = std::chrono::steady_clock;
  using namespace std::chrono_literals;
  CLI::App app{"deploy_bench: follow_deploy's frame-in to command-out latency through DDS"};
  int frames = 300, width = 640, height = 480, domain = 1 + static_cast<int>(getpid() % 99);
  double gap = 0.1;
  std::string encoding = "bgr8", policy;
  bool no_detector = false;
  int threads = 1;
  app.add_option("--threads", threads, "the node's LibTorch and OpenCV threads")->capture_default_str()->check(CLI::Range(1, 64));
  app.add_option("--frames", frames, "frames timed")->capture_default_str()->check(CLI::Range(10, 100000));
  app.add_option("--width", width)->capture_default_str()->check(CLI::Range(16, 4096));
  app.add_option("--height", height)->capture_default_str()->check(CLI::Range(16, 4096));
  app.add_option("--encoding", encoding)->capture_default_str()->check(CLI::IsMember({"rgb8", "bgr8", "rgba8", "bgra8", "mono8"}));
  app.add_option("--gap", gap, "s between frames")->capture_default_str()->check(CLI::Range(0.02, 5.0));
  app.add_option("--domain", domain)->capture_default_str()->check(CLI::Range(0, 232));
  app.add_option("--policy", policy, "policy file (default: the node's)");
  app.add_flag("--no-detector", no_detector, "run the node without its person detector");
  CLI11_PARSE(app, argc, argv);

  const std::string exe = (std::filesystem::path(follow::proc::executable_dir()) / "follow_deploy").string();
  std::vector<std::string> argv_node = {exe, "--domain", std::to_string(domain), "--camera-topic", "/bench/camera",
                                        "--cmd-topic", "/bench/cmd_vel", "--publish-rate", "0", "--control-period",
                                        std::to_string(gap / 2), "--frame-timeout", "5", "--estop-topic", "/bench/estop",
                                        "--reset-topic", "/bench/reset", "--status-topic", "/bench/status"};
  if (!policy.empty()) argv_node.insert(argv_node.end(), {"--policy", policy});
  if (no_detector) argv_node.push_back("--no-detector");
  argv_node.insert(argv_node.end(), {"--threads", std::to_string(threads)});
  follow::proc::SpawnOptions so;
  so.log_file = "/dev/null";
  try {
    follow::dds::ParticipantOptions po;
    po.name = "deploy_bench";
    po.domain_id = domain;
    follow::dds::Participant p(po);
    auto image = p.make_writer<sensor_msgs::msg::ImagePubSubType>("/bench/camera", follow::dds::QosPreset::kSensorData);
    auto cmd = p.make_reader<geometry_msgs::msg::TwistPubSubType>("/bench/cmd_vel", follow::dds::QosPreset::kDefault, 64);
    auto status = p.make_reader<follow_msgs::msg::DeployStatusPubSubType>("/bench/status", follow::dds::QosPreset::kDefault, 64);
    std::vector<double> node_ms;  // the node's own share, as its status reports it (once a second)
    follow::dds::Waiter waiter;
    waiter.add(cmd);
    follow::proc::Child node(argv_node, so);
    image.wait_for_matched(1, 60s);
    cmd.wait_for_matched(1, 60s);
    std::this_thread::sleep_for(500ms);  // both sides' matching settled

    const int ch = encoding == "mono8" ? 1 : (encoding == "rgba8" || encoding == "bgra8" ? 4 : 3);
    sensor_msgs::msg::Image img;
    img.header().frame_id("head_front_camera_rgb_optical_frame");
    img.width(static_cast<std::uint32_t>(width));
    img.height(static_cast<std::uint32_t>(height));
    img.encoding(encoding);
    img.step(static_cast<std::uint32_t>(width * ch));
    img.data().resize(static_cast<std::size_t>(width) * height * ch);
    for (std::size_t i = 0; i < img.data().size(); ++i) img.data()[i] = static_cast<std::uint8_t>((i * 7) & 0xFF);

    std::vector<double> ms;
    int lost = 0;
    geometry_msgs::msg::Twist t;
    for (int i = 0; i < frames + 5; ++i) {  // the first 5 warm the node up
      while (cmd.take(t)) {}
      img.header().stamp(follow::node::to_time(static_cast<std::int64_t>(i + 1) * 100000000LL));
      const auto sent = Clock::now();
      image.write(img);
      bool got = false;
      while (Clock::now() - sent < 2s) {
        if (cmd.take(t)) {
          got = true;
          break;
        }
        waiter.wait(10ms);
      }
      const double lat = std::chrono::duration<double, std::milli>(Clock::now() - sent).count();
      if (i >= 5) {
        if (got) ms.push_back(lat);
        else ++lost;
      }
      follow_msgs::msg::DeployStatus s;
      while (status.take(s))
        if (i >= 5 && s.policy_steps() > 5) node_ms.push_back(s.step_ms());
      if (auto st = node.poll()) throw std::runtime_error("follow_deploy " + st->describe());
      std::this_thread::sleep_until(sent + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(gap)));
    }
    node.stop(5s);
    if (ms.empty()) throw std::runtime_error("no command came back for any frame");
    std::sort(ms.begin(), ms.end());
    std::sort(node_ms.begin(), node_ms.end());
    const double node_median = node_ms.empty() ? 0.0 : node_ms[node_ms.size() / 2];
    auto q = [&](double f) { return ms[std::min(ms.size() - 1, static_cast<std::size_t>(f * static_cast<double>(ms.size())))]; };
    std::printf("deploy_bench: %d %dx%d %s frames, detector %s, %d thread(s): frame-in to command-out median %.2f ms, p90 %.2f, p99 %.2f, max %.2f; %d without a command; inside the node (take to write, %zu samples) median %.2f ms\n",
                frames, width, height, encoding.c_str(), no_detector ? "off" : "on", threads, q(0.5), q(0.9), q(0.99), ms.back(), lost,
                node_ms.size(), node_median);
    std::printf("{\"frames\": %d, \"width\": %d, \"height\": %d, \"encoding\": \"%s\", \"detector\": %s, \"median_ms\": %.3f, \"p90_ms\": %.3f, \"p99_ms\": %.3f, \"max_ms\": %.3f, \"lost\": %d, \"node_median_ms\": %.3f, \"threads\": %d}\n",
                frames, width, height, encoding.c_str(), no_detector ? "false" : "true", q(0.5), q(0.9), q(0.99), ms.back(), lost,
                node_median, threads);
    return lost == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "deploy_bench: %s\n", e.what());
    return 1;
  }
}
