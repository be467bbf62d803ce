#include "orchestrator/bench.hpp"

#include <sys/resource.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "follow_dds/process.hpp"
#include "orchestrator/launch.hpp"
#include "orchestrator/run_dir.hpp"

namespace follow::orchestrator {
namespace fs = std::filesystem;
using Json = nlohmann::json;
using namespace std::chrono_literals;

namespace {

// Runs a benchmark tool, its standard output captured; throws on failure naming it.
std::string run_tool(const std::vector<std::string>& argv, std::chrono::seconds limit) {
  proc::SpawnOptions o;
  o.capture_stdout = true;
  proc::Child c(argv, o);
  const std::string out = c.read_output(limit);
  const auto st = c.wait_for(limit);
  if (!st || !st->ok()) throw std::runtime_error(argv[0] + " failed (" + (st ? st->describe() : "timed out") + ")");
  return out;
}

// The last line of a tool's output that is a JSON object: what it reports for machines.
Json json_of(const std::string& text, const std::string& tool) {
  std::istringstream lines(text);
  Json last;
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line.front() == '{') last = Json::parse(line, nullptr, false);
  if (!last.is_object()) throw std::runtime_error(tool + " printed no JSON line");
  return last;
}

// The DDS result for messages whose label holds `label`, or of `bytes` bytes.
const Json& dds_result(const Json& dds, const std::string& label, std::size_t bytes) {
  for (const auto& r : dds.at("results"))
    if ((!label.empty() && r.at("message").get<std::string>().find(label) != std::string::npos) ||
        (label.empty() && r.at("bytes").get<std::size_t>() == bytes))
      return r;
  throw std::runtime_error("follow_dds_bench reported no " + (label.empty() ? std::to_string(bytes) + "-byte" : label) +
                           " result");
}

// An orchestrator run of `args` into `dir` (emptied first): its environment steps per second.
double run_steps_per_second(const fs::path& dir, std::vector<std::string> args) {
  fs::remove_all(dir);
  args.insert(args.begin(), find_executable("orchestrator", "orchestrator"));
  args.insert(args.end(), {"--out", dir.string()});
  run_tool(args, std::chrono::seconds(600));
  return read_steps_per_second(dir);
}

}  // namespace

int run_bench(int episodes, const std::string& env_list, long train_steps, const fs::path& out) {
  fs::create_directories(out);
  std::vector<int> counts;
  std::stringstream list(env_list);
  for (std::string item; std::getline(list, item, ',');) {
    try {
      counts.push_back(std::stoi(item));
    } catch (const std::exception&) {
      throw std::runtime_error("--envs " + env_list + ": not a list of counts like 1,2,4");
    }
    if (counts.back() < 1 || counts.back() > 64) throw std::runtime_error("--envs " + env_list + ": counts go from 1 to 64");
  }
  try {
    std::fprintf(stderr, "bench: DDS transport...\n");
    const Json dds = json_of(run_tool({find_executable("follow_dds", "follow_dds_bench"), "--messages", "2000"}, 300s),
                             "follow_dds_bench");
    std::fprintf(stderr, "bench: simulator...\n");
    const Json sim = json_of(run_tool({find_executable("sim_bridge", "sim_bench"), "--frames", "500", "--steps", "200"}, 300s),
                             "sim_bench");
    std::fprintf(stderr, "bench: learner...\n");
    const Json learner =
        json_of(run_tool({find_executable("a2c_agent", "a2c_bench"), "--envs", "8", "--json"}, 300s), "a2c_bench");
    std::vector<std::pair<int, double>> graph;
    for (int n : counts) {
      std::fprintf(stderr, "bench: %d environment(s) through DDS, oracle, %d episodes...\n", n, episodes);
      graph.emplace_back(n, run_steps_per_second(out / ("envs" + std::to_string(n)),
                                                 {"eval", "test_base_square", "--policy", "oracle", "--episodes",
                                                  std::to_string(episodes), "--envs", std::to_string(n)}));
    }
    // The learned policy through the graph, and training: the learner and 8 environments
    // sharing the machine's cores.
    std::fprintf(stderr, "bench: the shipped policy through DDS, 4 env(s), %d episodes...\n", episodes);
    const double policy_rate = run_steps_per_second(
        out / "policy",
        {"eval", "test_base_square", "--policy", shipped_policy(), "--episodes", std::to_string(episodes), "--envs", "4"});
    std::fprintf(stderr, "bench: training through DDS, 8 env(s), %ld steps...\n", train_steps);
    const double train_rate = run_steps_per_second(
        out / "train", {"train", "--steps", std::to_string(train_steps), "--episodes", "1000000", "--envs", "8"});
    struct rusage children {};
    getrusage(RUSAGE_CHILDREN, &children);
    const double in_process = 1000.0 / sim.at("env_step_ms").at("median").get<double>();
    const Json& image = dds_result(dds, "sensor_msgs", 0);
    const Json& small = dds_result(dds, "", 16);
    std::printf("| figure | value |\n|---|---|\n");
    std::printf("| render 128x128 rgb8 (OSMesa, one thread), median | %.3f ms |\n",
                sim.at("render_ms").at("median").get<double>());
    std::printf("| physics, one 0.5 s control step, median | %.3f ms |\n",
                sim.at("physics_step_ms").at("median").get<double>());
    std::printf("| DDS one-way latency, 128x128 Image, median / p99 | %.0f / %.0f us |\n",
                image.at("one_way_median_us").get<double>(), image.at("one_way_p99_us").get<double>());
    std::printf("| DDS one-way latency, 16-byte message, median / p99 | %.0f / %.0f us |\n",
                small.at("one_way_median_us").get<double>(), small.at("one_way_p99_us").get<double>());
    std::printf("| environment steps/s in one process, no DDS (physics + render) | %.0f |\n", in_process);
    for (const auto& [n, rate] : graph)
      std::printf("| environment steps/s through the DDS graph, oracle, %d env(s) | %.0f (%.1fx below one process, %.0fx the paper's 4.6) |\n",
                  n, rate, in_process / rate, rate / 4.6);
    std::printf("| environment steps/s through the DDS graph, the shipped policy, 4 env(s) | %.0f |\n", policy_rate);
    std::printf("| training steps/s through the DDS graph, A2C, 8 env(s) | %.0f (%.0f min for the shipped policy's 250k steps) |\n",
                train_rate, 250000.0 / train_rate / 60.0);
    std::printf("| policy inference, batch 1 / batch 8, with LSTM state | %.2f / %.2f ms |\n",
                learner.at("inference_batch1_ms").get<double>(), learner.at("inference_batch8_ms").get<double>());
    std::printf("| A2C update, T=20 x N=8 | %.0f ms (%.2f ms a sample) |\n", learner.at("update_ms").get<double>(),
                learner.at("update_ms_per_sample").get<double>());
    std::printf("| learner alone (inference + update) | %.0f environment steps/s |\n",
                learner.at("learner_steps_per_s").get<double>());
    std::printf("| peak RSS of the largest process | %.0f MiB |\n", children.ru_maxrss / 1024.0);
    Json js;
    js["sim"] = sim;
    js["dds"] = dds;
    js["learner"] = learner;
    js["in_process_steps_per_s"] = in_process;
    js["graph"] = Json::array();
    for (const auto& [n, rate] : graph) js["graph"].push_back({{"envs", n}, {"steps_per_s", rate}});
    js["policy_graph_steps_per_s"] = policy_rate;
    js["training_steps_per_s"] = train_rate;
    js["paper_steps_per_s"] = 4.6;
    js["peak_rss_mib"] = children.ru_maxrss / 1024.0;
    std::ofstream(out / "bench.json") << js.dump() << "\n";
    std::printf("\n%s\n", js.dump().c_str());
  } catch (const Json::exception& e) {
    throw std::runtime_error(std::string("bench: a tool's JSON lacks a figure (") + e.what() + ")");
  }
  return 0;
}

}  // namespace follow::orchestrator
