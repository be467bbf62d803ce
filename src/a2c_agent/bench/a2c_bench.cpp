// a2c_bench: what the learner costs on this machine, without simulation or DDS: batched
// inference latency with LSTM state, the A2C update of one T x N rollout, and the
// machine's own peaks measured in the same run (a large single-precision GEMM and the
// network's widest convolution), so that the update's FLOP rate reads as a share of what
// the cores can do. Prints a table and, with --json, one JSON object.
#include <CLI/CLI.hpp>
#include <malloc.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "a2c_agent/a2c.hpp"
#include "a2c_agent/allocator.hpp"

namespace {
using Clock = std::chrono::steady_clock;

struct Figure {
  double median_ms = 0, p90_ms = 0;
};

template <class F>
Figure time_it(int repeats, F&& f) {
  for (int i = 0; i < 3; ++i) f();  // warm-up
  std::vector<double> ms;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = Clock::now();
    f();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return {ms[ms.size() / 2], ms[ms.size() * 9 / 10]};
}

// Minor page faults of the whole process so far.
long minor_faults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"a2c_bench: inference and update cost of the paper's network"};
  int threads = 2, envs = 8, rollout = 20, repeats = 30;
  bool json = false, glibc_defaults = false, arena_per_thread = false, bf16_update = false;
  app.add_flag("--glibc-malloc-defaults", glibc_defaults,
               "leave glibc's allocator as it is (to measure what a2c::keep_freed_memory buys)");
  app.add_flag("--arena-per-thread", arena_per_thread,
               "raise the thresholds but leave each thread its own arena (to measure what one arena buys)");
  app.add_flag("--bf16-update", bf16_update, "the update's forward pass in bfloat16 (a2c_agent --bf16-update)");
  app.add_option("--threads", threads, "LibTorch threads")->capture_default_str()->check(CLI::Range(1, 64));
  app.add_option("--envs", envs, "batch of environments")->capture_default_str()->check(CLI::Range(1, 256));
  app.add_option("--rollout", rollout, "T")->capture_default_str()->check(CLI::Range(1, 1000));
  app.add_option("--repeats", repeats, "timed repetitions")->capture_default_str()->check(CLI::Range(3, 100000));
  app.add_flag("--json", json, "print JSON");
  CLI11_PARSE(app, argc, argv);
  if (!glibc_defaults && !follow::a2c::keep_freed_memory()) {  // what a2c_agent does at start
    std::fprintf(stderr, "a2c_bench: glibc refused a malloc setting\n");
    return 1;
  }
  // glibc's default limit (8 arenas a core; mallopt refuses 0), before any thread starts.
  if (arena_per_thread) mallopt(M_ARENA_MAX, 8 * static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  torch::set_num_threads(threads);
  torch::manual_seed(1);
  follow::a2c::A2CConfig cfg;
  cfg.rollout = rollout;
  cfg.bf16_update = bf16_update;
  follow::a2c::Learner learner(follow::a2c::A2CNet(follow::a2c::NetConfig{}), cfg);
  if (!learner.bf16_declined().empty()) {
    std::fprintf(stderr, "a2c_bench: --bf16-update: %s; the update runs in 32 bits\n",
                 learner.bf16_declined().c_str());
    bf16_update = false;  // what is measured, and what the figures say
  }
  auto& net = learner.net();
  const auto n = static_cast<std::int64_t>(envs);
  auto infer = [&](std::int64_t batch) {
    // As a2c_agent acts: rgb8 frames made the network's input, under InferenceMode.
    c10::InferenceMode g;
    const auto frames = torch::randint(0, 256, {batch, 128, 128, 3}, torch::kInt64).to(torch::kUInt8);
    auto state = net->initial_state(batch);
    return time_it(repeats, [&] { state = net->step(follow::a2c::frames_to_input(frames, net->config()), state).state; });
  };
  const Figure one = infer(1), many = infer(n);
  // The machine's peaks: a 2048^3 GEMM, and the second convolution (32 -> 32 channels,
  // 3x3/2, 64x64 in) over the rollout's T x N frames, forward only.
  const Figure gemm = [&] {
    const auto a = torch::rand({2048, 2048}), b = torch::rand({2048, 2048});
    return time_it(std::max(3, repeats / 5), [&] { torch::mm(a, b); });
  }();
  const double gemm_gflops = 2.0 * 2048.0 * 2048.0 * 2048.0 / gemm.median_ms / 1e6;
  const Figure conv = [&] {
    torch::nn::Conv2d c(torch::nn::Conv2dOptions(32, 32, 3).stride(2).padding(1));
    const auto x = torch::rand({rollout * n, 32, 64, 64}).contiguous(at::MemoryFormat::ChannelsLast);
    return time_it(std::max(3, repeats / 5), [&] {
      c10::InferenceMode g;
      c->forward(x);
    });
  }();
  const double conv_gflops = 2.0 * static_cast<double>(rollout * n) * 32 * 32 * 32 * 288 / conv.median_ms / 1e6;
  follow::a2c::Rollout r(rollout, n, 128, 128);
  r.frames = torch::randint(0, 256, r.frames.sizes(), torch::kInt64).to(torch::kUInt8);
  r.actions = torch::randint(0, 3, {rollout, n}, torch::kInt64);
  r.initial = net->initial_state(n);
  r.last_frames = torch::randint(0, 256, r.last_frames.sizes(), torch::kInt64).to(torch::kUInt8);
  // As a2c_agent updates: the learner's critic bootstraps from the frames after the rollout.
  const int update_repeats = std::max(3, repeats / 5);
  const Figure update = time_it(update_repeats, [&] { learner.update(r, {}); });
  // As a2c_agent runs it: on a thread of its own (its UpdateWorker), with the page faults
  // that costs where each thread has an arena of its own (--arena-per-thread,
  // --glibc-malloc-defaults). Three updates first, so that the count is of updates that
  // reuse their memory, not of the thread's first.
  Figure worker_update;
  long faults_before = 0, faults_after = 0;
  std::thread([&] {
    for (int i = 0; i < 3; ++i) learner.update(r, {});
    faults_before = minor_faults();
    worker_update = time_it(update_repeats, [&] { learner.update(r, {}); });
    faults_after = minor_faults();
  }).join();
  const double worker_faults = static_cast<double>(faults_after - faults_before) / (update_repeats + 3);
  const double samples = static_cast<double>(rollout * n);
  // The update's arithmetic: forward and backward through every sample (a backward costs
  // two forwards, less the first convolution's input gradient), and the critic's
  // bootstrap forward of the N frames after the rollout.
  const follow::a2c::NetConfig nc = net->config();
  const double fwd = follow::a2c::forward_flops(nc);
  const double update_flops = samples * (3.0 * fwd - follow::a2c::first_conv_flops(nc)) + static_cast<double>(n) * fwd;
  const double update_gflops = update_flops / update.median_ms / 1e6;
  const double inference_gflops = fwd * static_cast<double>(n) / many.median_ms / 1e6;
  // One environment step costs a batched forward share plus its share of the update, made
  // on its own thread as a2c_agent makes it.
  const double per_step_ms = many.median_ms / static_cast<double>(n) + worker_update.median_ms / samples;
  if (json) {
    std::printf("{\"malloc_thresholds_raised\":%s,\"threads\":%d,\"envs\":%d,\"rollout\":%d,\"inference_batch1_ms\":%.3f,"
                "\"inference_batch%d_ms\":%.3f,\"inference_batch_ms\":%.3f,\"inference_gflops\":%.2f,"
                "\"update_ms\":%.2f,\"update_ms_per_sample\":%.3f,\"update_gflop\":%.3f,\"update_gflops\":%.2f,"
                "\"gemm_gflops\":%.2f,\"conv_gflops\":%.2f,\"update_share_of_gemm_peak\":%.3f,"
                "\"learner_steps_per_s\":%.0f,\"worker_update_ms\":%.2f,\"worker_update_minor_faults\":%.0f,"
                "\"bf16_update\":%s}\n",
                glibc_defaults ? "false" : "true", threads, envs, rollout, one.median_ms, envs, many.median_ms,
                many.median_ms, inference_gflops, update.median_ms, update.median_ms / samples, update_flops / 1e9,
                update_gflops, gemm_gflops, conv_gflops, update_gflops / gemm_gflops, 1000.0 / per_step_ms,
                worker_update.median_ms, worker_faults, bf16_update ? "true" : "false");
    return 0;
  }
  std::printf("paper network, %d LibTorch threads, %s, median (p90) of %d\n", threads,
              glibc_defaults     ? "glibc's allocator as it is"
              : arena_per_thread ? "thresholds raised, an arena a thread"
                                 : "freed memory kept (a2c::keep_freed_memory)",
              repeats);
  std::printf("  inference, batch 1, LSTM state:   %7.3f ms (%.3f)\n", one.median_ms, one.p90_ms);
  std::printf("  inference, batch %-3d              %7.3f ms (%.3f), %.1f GFLOP/s\n", envs, many.median_ms,
              many.p90_ms, inference_gflops);
  std::printf("  A2C update, T=%d x N=%d%s:    %7.1f ms (%.1f), %.3f ms a sample, %.2f GFLOP, %.1f GFLOP/s\n",
              rollout, envs, bf16_update ? ", bf16" : "      ", update.median_ms, update.p90_ms, update.median_ms / samples, update_flops / 1e9,
              update_gflops);
  std::printf("  the same on a thread of its own:   %7.1f ms (%.1f), %.0f minor page faults an update\n",
              worker_update.median_ms, worker_update.p90_ms, worker_faults);
  std::printf("  GEMM 2048^3 peak:                  %7.1f GFLOP/s; the update reaches %.2f of it\n", gemm_gflops,
              update_gflops / gemm_gflops);
  std::printf("  convolution 32->32 3x3/2 on 64x64, batch %d: %.1f GFLOP/s\n", rollout * envs, conv_gflops);
  std::printf("  learner alone:                     %7.0f environment steps/s\n", 1000.0 / per_step_ms);
  return 0;
}
