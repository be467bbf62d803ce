#pragma once
// One thread that runs the learner's updates, one at a time, beside the thread that acts
// (a2c_agent --overlap-update): start() hands it a job, wait() takes its result.
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

#include "a2c_agent/a2c.hpp"

namespace follow::a2c {

class UpdateWorker {
 public:
  struct Result {
    UpdateStats stats;
    std::chrono::steady_clock::duration took{};
  };
  UpdateWorker();
  ~UpdateWorker();
  UpdateWorker(const UpdateWorker&) = delete;
  UpdateWorker& operator=(const UpdateWorker&) = delete;

  bool busy();
  void start(std::function<UpdateStats()> job);
  /// Waits for the update started last, calling `meanwhile` every `period` (the
  /// heartbeat: an update may take longer than the supervisor's patience); rethrows what
  /// it threw.
  Result wait(const std::function<void()>& meanwhile = {},
              std::chrono::milliseconds period = std::chrono::milliseconds(200));

 private:
  void loop();
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::function<UpdateStats()> job_;
  Result result_;
  std::exception_ptr error_;
  bool busy_ = false, quit_ = false;
  std::thread thread_;  // last: it starts once the rest is built
};

}  // namespace follow::a2c
