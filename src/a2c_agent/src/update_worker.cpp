#include "update_worker.hpp"

#include <utility>

namespace follow::a2c {

UpdateWorker::UpdateWorker() : thread_([this] { loop(); }) {}

UpdateWorker::~UpdateWorker() {
  {
    std::lock_guard<std::mutex> l(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

bool UpdateWorker::busy() {
  std::lock_guard<std::mutex> l(mutex_);
  return busy_;
}

void UpdateWorker::start(std::function<UpdateStats()> job) {
  {
    std::lock_guard<std::mutex> l(mutex_);
    job_ = std::move(job);
    busy_ = true;
  }
  wake_.notify_all();
}

UpdateWorker::Result UpdateWorker::wait(const std::function<void()>& meanwhile, std::chrono::milliseconds period) {
  std::unique_lock<std::mutex> l(mutex_);
  while (!done_.wait_for(l, period, [&] { return !busy_; }))
    if (meanwhile) {
      l.unlock();
      meanwhile();
      l.lock();
    }
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  return result_;
}

void UpdateWorker::loop() {
  std::unique_lock<std::mutex> l(mutex_);
  for (;;) {
    wake_.wait(l, [&] { return quit_ || job_; });
    if (!job_) return;
    auto job = std::move(job_);
    job_ = nullptr;
    l.unlock();
    Result r;
    std::exception_ptr error;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      r.stats = job();
    } catch (...) {
      error = std::current_exception();
    }
    r.took = std::chrono::steady_clock::now() - t0;
    l.lock();
    result_ = r;
    error_ = error;
    busy_ = false;
    done_.notify_all();
  }
}

}  // namespace follow::a2c
