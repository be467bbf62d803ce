// a2c_agent: the command line of the learned policy's node (agent_node.hpp).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <optional>

#include "a2c_agent/a2c.hpp"
#include "a2c_agent/allocator.hpp"
#include "agent_node.hpp"
#include "follow_node/node_main.hpp"

int main(int argc, char** argv) {
  // LibTorch with glibc's defaults hands big tensors back to the OS and faults them in
  // again on every use (3-8x slower updates), the more so on the update's own thread.
  if (!follow::a2c::keep_freed_memory())
    std::fprintf(stderr, "a2c_agent: glibc refused a malloc setting; tensors may be faulted in on every use\n");
  CLI::App app{"a2c_agent: the conv-LSTM actor-critic of the paper, trained by A2C over DDS"};
  follow::a2c::Options o;
  follow::node::NodeFlags flags{"a2c_agent", {}, {}, "default", {}};
  int threads = 2;
  app.add_option("--mode", o.mode, "train | eval")->capture_default_str()->check(CLI::IsMember({"train", "eval"}));
  follow::node::add_node_flags(app, flags, true);
  app.add_option("--out", o.out, "train: folder for checkpoints, policy files and train_log.csv");
  app.add_option("--policy", o.policy, "eval: the policy file to act with");
  app.add_option("--episode-log", o.episode_log, "append each finished episode's record (hash, actions) here");
  bool check = false;
  app.add_flag("--check", check, "eval: load the policy file, say what it holds, and exit");
  std::string export_half;
  app.add_option("--export-half", export_half,
                 "eval: write the --policy file again with 16-bit weights (half the size) here, and exit");
  app.add_flag("--sample", o.sample,
               "eval: sample actions instead of taking the most likely (seeded per episode from the RESET's seed)");
  app.add_option("--seed", o.training.seed, "train: the initial weights (draws of actions are seeded per episode "
                 "from the RESET's seed)")->capture_default_str();
  std::string config;
  auto* config_flag = app.add_option("--config", config,
                                     "train: the training options in one file (RUN/agent_config.json, as `orchestrator "
                                     "train` writes it), in place of the flags below")
                          ->check(CLI::ExistingFile);
  follow::a2c::add_training_flags(app, o.training);
  app.add_option("--teacher-world", o.training.teacher_worlds,
                 "learning only: the world file of each environment (one for all, or one per namespace); the "
                 "teacher then keeps clear of its walls and obstacles")
      ->delimiter(',')
      ->check(CLI::ExistingFile);
  app.add_option("--teacher-pool", o.training.teacher_pool,
                 "learning only: a scenario pool file; the teacher keeps clear of the world of the scenario each "
                 "episode plays (its RESET names it)")
      ->check(CLI::ExistingFile)
      ->excludes("--teacher-world");
  app.add_option("--act-groups", o.act_groups,
                 "eval: groups of environments that take turns, one simulating while another is inferred in one "
                 "forward pass (default: 1, all of them in one forward pass)")
      ->check(CLI::Range(0, 64));
  app.add_option("--threads", threads, "LibTorch threads")->capture_default_str()->check(CLI::Range(1, 64));
  CLI11_PARSE(app, argc, argv);
  if (*config_flag) {  // the file's reader checks what it reads
    try {
      // A --resume on the command line wins over the file's: a restarted learner goes on
      // from its last checkpoint.
      const std::string resume = o.training.resume;
      o.training = follow::a2c::read_training_options(config);
      if (!resume.empty()) o.training.resume = resume;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "a2c_agent: --config %s\n", e.what());
      return 2;
    }
  } else if (const std::string why = follow::a2c::check_training_options(o.training); !why.empty()) {
    std::fprintf(stderr, "a2c_agent: %s\n", why.c_str());
    return 2;
  }
  if (flags.namespaces.empty()) flags.namespaces.push_back("/");
  if (o.mode == "eval" && o.policy.empty()) {
    std::fprintf(stderr, "a2c_agent: --mode eval needs --policy FILE\n");
    return 2;
  }
  if (o.mode == "train" && o.out.empty()) {
    std::fprintf(stderr, "a2c_agent: --mode train needs --out DIR\n");
    return 2;
  }
  if (check || !export_half.empty()) {
    try {
      auto net = follow::a2c::load_policy(o.policy);
      std::printf("%s: %s\n", o.policy.c_str(), net->describe().c_str());
      if (!export_half.empty()) {
        follow::a2c::save_policy(net, export_half, true);
        std::printf("%s: %ju bytes, 16-bit weights\n", export_half.c_str(),
                    static_cast<std::uintmax_t>(std::filesystem::file_size(export_half)));
      }
      return 0;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "a2c_agent: %s\n", e.what());
      return 1;
    }
  }
  torch::set_num_threads(threads);
  return follow::node::run_node(flags, true, [&](follow::dds::Participant& p) {
    return follow::a2c::run_agent(p, flags.namespaces, o);
  });
}
