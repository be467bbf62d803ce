#include "orchestrator/bench.hpp"

#include <sys/resource.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "follow_dds/process.hpp"
#include "follow_dds/security.hpp"
#include "orchestrator/launch.hpp"
#include "orchestrator/run_dir.hpp"

namespace follow::orchestrator {
namespace fs = std::filesystem;
using Json = nlohmann::json;
using namespace std::chrono_literals;

namespace {

// Runs a benchmark tool, its standard output captured; throws on failure naming it.
std::string run_tool(const std::vector<std::string>& argv, std::chrono::seconds limit,
                     const std::vector<std::string>& env = {}) {
  proc::SpawnOptions o;
  o.capture_stdout = true;
  o.env = env;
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
double run_steps_per_second(const fs::path& dir, std::vector<std::string> args, const std::vector<std::string>& env) {
  fs::remove_all(dir);
  args.insert(args.begin(), find_executable("orchestrator", "orchestrator"));
  args.insert(args.end(), {"--out", dir.string()});
  run_tool(args, std::chrono::seconds(600), env);
  return read_steps_per_second(dir);
}

// One run through the graph: its rate and where its CPU time went.
struct GraphRun {
  double steps_per_s = 0.0;
  std::map<std::string, double> cpu_ms;  // a step, by node kind, and "all"
  double cpu(const std::string& node) const {
    const auto it = cpu_ms.find(node);
    return it == cpu_ms.end() ? 0.0 : it->second;
  }
  // The environments' share: everything but the policy.
  double environment_cpu() const { return cpu("all") - cpu("policy"); }
};

GraphRun graph_run(const fs::path& dir, const std::vector<std::string>& args, const std::vector<std::string>& env = {}) {
  GraphRun g;
  g.steps_per_s = run_steps_per_second(dir, args, env);
  g.cpu_ms = read_cpu_ms_per_step(dir);
  return g;
}

std::string cpu_row(const GraphRun& g) {
  char b[256];
  std::snprintf(b, sizeof b, "%.2f ms: sim_bridge %.2f, actor_driver %.2f, reward_monitor %.2f, policy %.2f, orchestrator %.2f",
                g.cpu("all"), g.cpu("sim_bridge"), g.cpu("actor_driver"), g.cpu("reward_monitor"), g.cpu("policy"),
                g.cpu("orchestrator"));
  return b;
}

Json cpu_json(const GraphRun& g) {
  Json j = Json::object();
  for (const auto& [k, v] : g.cpu_ms) j[k] = v;
  return j;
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
  if (std::find(counts.begin(), counts.end(), 4) == counts.end()) counts.push_back(4);  // the evaluation's comparison
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  try {
    std::fprintf(stderr, "bench: DDS transport...\n");
    const Json dds = json_of(run_tool({find_executable("follow_dds", "follow_dds_bench"), "--messages", "2000"}, 300s),
                             "follow_dds_bench");
    std::fprintf(stderr, "bench: simulator...\n");
    const Json sim = json_of(run_tool({find_executable("sim_bridge", "sim_bench"), "--frames", "500", "--steps", "200"}, 300s),
                             "sim_bench");
    std::fprintf(stderr, "bench: learner and the machine's GEMM peak...\n");
    const Json learner =
        json_of(run_tool({find_executable("a2c_agent", "a2c_bench"), "--envs", "8", "--json"}, 600s), "a2c_bench");
    std::fprintf(stderr, "bench: follow_deploy, frame in to command out...\n");
    const Json deploy = json_of(run_tool({find_executable("follow_deploy", "deploy_bench"), "--frames", "300"}, 300s),
                                "deploy_bench");
    std::map<int, GraphRun> graph;
    for (int n : counts) {
      std::fprintf(stderr, "bench: %d environment(s) through DDS, oracle, %d episodes...\n", n, episodes);
      graph[n] = graph_run(out / ("envs" + std::to_string(n)), {"eval", "test_base_square", "--policy", "oracle",
                                                                "--episodes", std::to_string(episodes), "--envs",
                                                                std::to_string(n)});
    }
    // Recording's cost: the 4-environment oracle run again with a bag of every topic.
    std::fprintf(stderr, "bench: 4 environment(s) through DDS, oracle, %d episodes, recorded (--record)...\n", episodes);
    const fs::path recorded_dir = out / "envs4-record";
    const GraphRun recorded = graph_run(recorded_dir, {"eval", "test_base_square", "--policy", "oracle", "--episodes",
                                                       std::to_string(episodes), "--envs", "4", "--record"});
    std::uintmax_t bag_bytes = 0;
    for (const auto& f : fs::directory_iterator(recorded_dir / "bag")) bag_bytes += fs::file_size(f.path());
    const double bytes_per_episode = static_cast<double>(bag_bytes) / episodes;
    // DDS-Security's cost: one environment with every participant secured (a keystore of
    // its own), beside the same run unsecured.
    std::fprintf(stderr, "bench: 1 environment through DDS, oracle, %d episodes, DDS-Security off, then on...\n", episodes);
    const fs::path keystore = out / "keystore";
    fs::remove_all(keystore);
    follow::dds::create_keystore(keystore);
    const std::vector<std::string> one = {"eval", "test_base_square", "--policy", "oracle", "--episodes",
                                          std::to_string(episodes), "--envs", "1"};
    const GraphRun unsecured = graph_run(out / "envs1-unsecured", one);
    const GraphRun secured = graph_run(out / "envs1-secure", one,
                                       {"ROS_SECURITY_ENABLE=true", "ROS_SECURITY_STRATEGY=Enforce",
                                        "ROS_SECURITY_KEYSTORE=" + fs::absolute(keystore).string()});
    // The learned policy through the graph, and training: the learner and 8 environments
    // sharing the machine's cores, with the update beside the acting and synchronous.
    std::fprintf(stderr, "bench: the shipped policy through DDS, 4 env(s), %d episodes...\n", episodes);
    const GraphRun policy = graph_run(out / "policy", {"eval", "test_base_square", "--policy", shipped_policy(),
                                                       "--episodes", std::to_string(episodes), "--envs", "4"});
    std::fprintf(stderr, "bench: training through DDS, the paper's A2C (--recipe paper), 8 env(s), the update beside the acting, %ld steps...\n",
                 train_steps);
    // The paper's A2C on train_base_square, named: the default recipe is staged and
    // generates worlds first, which would time the generation, not the training.
    const std::vector<std::string> paper_training = {"train", "--recipe", "paper", "--steps", std::to_string(train_steps),
                                                     "--episodes", "1000000", "--envs", "8"};
    std::vector<std::string> overlapped = paper_training;
    overlapped.push_back("--overlap-update");
    const GraphRun train = graph_run(out / "train", overlapped);
    std::fprintf(stderr, "bench: the same, synchronous (the default), 8 env(s), %ld steps...\n", train_steps);
    const GraphRun train_sync = graph_run(out / "train-synchronous", paper_training);
    struct rusage children {};
    getrusage(RUSAGE_CHILDREN, &children);
    const double in_process = 1000.0 / sim.at("env_step_ms").at("median").get<double>();
    const Json& image = dds_result(dds, "sensor_msgs", 0);
    const Json& small = dds_result(dds, "", 16);
    const double learner_rate = learner.at("learner_steps_per_s").get<double>();
    const double oracle4 = graph.at(4).steps_per_s;
    const double peak_rss = children.ru_maxrss / 1024.0;
    // What the ratios could reach with every core busy, from each stage's measured CPU time
    // a step: the learner alone keeps `cores` busy for 1/learner_rate s a step.
    const double train_ceiling =
        1000.0 / (1000.0 / learner_rate + train.environment_cpu() / cores) / learner_rate;
    const double eval_ceiling =
        1000.0 * cores / (graph.at(4).environment_cpu() + policy.cpu("policy")) / oracle4;
    struct Ratio {
      const char* what;
      double value, target, ceiling;
      bool at_most;
    };
    const std::vector<Ratio> ratios = {
        {"training through DDS, A2C, 8 envs, the update beside the acting, over the learner alone",
         train.steps_per_s / learner_rate, 0.85, train_ceiling, false},
        {"the same, synchronous A2C (the default)", train_sync.steps_per_s / learner_rate, 0.85, train_ceiling, false},
        {"evaluation through DDS, the shipped policy, over the oracle graph, 4 envs", policy.steps_per_s / oracle4, 0.80,
         eval_ceiling, false},
        {"the A2C update's FLOP rate over the machine's GEMM peak", learner.at("update_share_of_gemm_peak").get<double>(),
         0.70, 0.0, false},
        {"peak RSS of the largest process, GiB", peak_rss / 1024.0, 1.0, 0.0, true},
    };
    std::printf("| ratio, measured in this run | value | target | with every core busy |\n|---|---|---|---|\n");
    for (const auto& r : ratios) {
      const bool met = r.at_most ? r.value <= r.target : r.value >= r.target;
      char ceiling[16] = "-";
      if (r.ceiling > 0) std::snprintf(ceiling, sizeof ceiling, "%.2f", r.ceiling);
      std::printf("| %s | %.2f | %s %.2f (%s) | %s |\n", r.what, r.value, r.at_most ? "<=" : ">=", r.target,
                  met ? "met" : "not met", ceiling);
    }
    std::printf("\n| figure | value |\n|---|---|\n");
    std::printf("| render 128x128 rgb8 (OSMesa, one thread), median | %.3f ms |\n",
                sim.at("render_ms").at("median").get<double>());
    std::printf("| physics, one 0.5 s control step, median | %.3f ms |\n",
                sim.at("physics_step_ms").at("median").get<double>());
    std::printf("| DDS one-way latency, 128x128 Image, median / p99 | %.0f / %.0f us |\n",
                image.at("one_way_median_us").get<double>(), image.at("one_way_p99_us").get<double>());
    std::printf("| DDS one-way latency, 16-byte message, median / p99 | %.0f / %.0f us |\n",
                small.at("one_way_median_us").get<double>(), small.at("one_way_p99_us").get<double>());
    std::printf("| environment steps/s in one process, no DDS (physics + render) | %.0f |\n", in_process);
    for (const auto& [n, g] : graph)
      std::printf("| environment steps/s through the DDS graph, oracle, %d env(s) | %.0f (%.1fx below one process, %.0fx the paper's 4.6) |\n",
                  n, g.steps_per_s, in_process / g.steps_per_s, g.steps_per_s / 4.6);
    std::printf("| environment steps/s through the DDS graph, oracle, 4 env(s), recorded (--record) / not | %.0f / %.0f (%.2fx), %.1f MB of bag an episode |\n",
                recorded.steps_per_s, oracle4, recorded.steps_per_s / oracle4, bytes_per_episode / 1e6);
    std::printf("| environment steps/s through the DDS graph, oracle, 1 env, DDS-Security on / off | %.0f / %.0f (%.2fx) |\n",
                secured.steps_per_s, unsecured.steps_per_s, secured.steps_per_s / unsecured.steps_per_s);
    std::printf("| environment steps/s through the DDS graph, the shipped policy, 4 env(s) | %.0f |\n", policy.steps_per_s);
    std::printf("| training steps/s through the DDS graph, A2C, 8 env(s), update beside the acting (--overlap-update) | %.0f (%.0f min for 250k steps) |\n",
                train.steps_per_s, 250000.0 / train.steps_per_s / 60.0);
    std::printf("| training steps/s through the DDS graph, A2C, 8 env(s), synchronous (the paper's, the default) | %.0f |\n",
                train_sync.steps_per_s);
    std::printf("| CPU a step, oracle, 4 env(s) | %s |\n", cpu_row(graph.at(4)).c_str());
    std::printf("| CPU a step, the shipped policy, 4 env(s) | %s |\n", cpu_row(policy).c_str());
    std::printf("| CPU a step, training, 8 env(s) | %s |\n", cpu_row(train).c_str());
    std::printf("| policy inference, batch 1 / batch 8, with LSTM state | %.2f / %.2f ms (%.1f GFLOP/s at batch 8) |\n",
                learner.at("inference_batch1_ms").get<double>(), learner.at("inference_batch8_ms").get<double>(),
                learner.at("inference_gflops").get<double>());
    std::printf("| A2C update, T=20 x N=8 | %.0f ms (%.2f ms a sample), %.1f GFLOP at %.1f GFLOP/s |\n",
                learner.at("update_ms").get<double>(), learner.at("update_ms_per_sample").get<double>(),
                learner.at("update_gflop").get<double>(), learner.at("update_gflops").get<double>());
    std::printf("| machine peaks: GEMM 2048^3 / convolution 32->32 3x3/2, %d threads | %.1f / %.1f GFLOP/s |\n",
                learner.at("threads").get<int>(), learner.at("gemm_gflops").get<double>(),
                learner.at("conv_gflops").get<double>());
    std::printf("| learner alone (inference + update) | %.0f environment steps/s |\n", learner_rate);
    std::printf("| follow_deploy, 640x480 bgr8 frame in to command out through DDS, median / p99 | %.1f / %.1f ms (aim 5 / 20) |\n",
                deploy.at("median_ms").get<double>(), deploy.at("p99_ms").get<double>());
    std::printf("| peak RSS of the largest process | %.0f MiB |\n", peak_rss);
    Json js;
    js["sim"] = sim;
    js["dds"] = dds;
    js["learner"] = learner;
    js["deploy"] = deploy;
    js["cores"] = cores;
    js["in_process_steps_per_s"] = in_process;
    js["graph"] = Json::array();
    for (const auto& [n, g] : graph)
      js["graph"].push_back({{"envs", n}, {"steps_per_s", g.steps_per_s}, {"cpu_ms_per_step", cpu_json(g)}});
    js["recording"] = {{"envs", 4},
                       {"steps_per_s", recorded.steps_per_s},
                       {"unrecorded_steps_per_s", oracle4},
                       {"bag_bytes_per_episode", bytes_per_episode},
                       {"cpu_ms_per_step", cpu_json(recorded)}};
    js["security"] = {{"envs", 1},
                      {"steps_per_s", secured.steps_per_s},
                      {"unsecured_steps_per_s", unsecured.steps_per_s},
                      {"cpu_ms_per_step", cpu_json(secured)}};
    js["policy_graph_steps_per_s"] = policy.steps_per_s;
    js["policy_graph_cpu_ms_per_step"] = cpu_json(policy);
    js["training_steps_per_s"] = train.steps_per_s;
    js["training_cpu_ms_per_step"] = cpu_json(train);
    js["synchronous_training_steps_per_s"] = train_sync.steps_per_s;
    js["synchronous_training_cpu_ms_per_step"] = cpu_json(train_sync);
    js["paper_steps_per_s"] = 4.6;
    js["peak_rss_mib"] = peak_rss;
    js["ratios"] = {{"training_over_learner", train.steps_per_s / learner_rate},
                    {"synchronous_training_over_learner", train_sync.steps_per_s / learner_rate},
                    {"evaluation_over_oracle", policy.steps_per_s / oracle4},
                    {"update_over_gemm_peak", learner.at("update_share_of_gemm_peak").get<double>()},
                    {"training_ceiling", train_ceiling},
                    {"evaluation_ceiling", eval_ceiling}};
    std::ofstream(out / "bench.json") << js.dump() << "\n";
    std::printf("\n%s\n", js.dump().c_str());
  } catch (const Json::exception& e) {
    throw std::runtime_error(std::string("bench: a tool's JSON lacks a figure (") + e.what() + ")");
  }
  return 0;
}

}  // namespace follow::orchestrator
