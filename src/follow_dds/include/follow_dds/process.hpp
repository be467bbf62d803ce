#pragma once
// Child processes for the tools that run nodes: spawn with extra environment, capture
// output, wait with a timeout, and always reap.
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace follow::proc {

struct SpawnOptions {
  /// "NAME=VALUE" entries added to (or replacing in) the parent's environment.
  std::vector<std::string> env;
  /// Capture the child's stdout into a pipe, read with read_output().
  bool capture_stdout = false;
  /// Append the child's stdout and stderr to this file (when not capturing stdout).
  std::string log_file;
};

/// How a child ended.
struct ExitStatus {
  int code = -1;    ///< exit code when it exited
  int signal = 0;   ///< terminating signal when it was killed
  bool exited() const { return signal == 0; }
  bool ok() const { return signal == 0 && code == 0; }
  std::string describe() const;
};

/// A spawned child. Destruction kills (SIGKILL) and reaps a child still running.
class Child {
 public:
  /// Starts argv[0] (searched in PATH when it has no '/'); throws std::runtime_error
  /// naming the program when it cannot be started.
  Child(const std::vector<std::string>& argv, const SpawnOptions& options = {});
  ~Child();
  Child(Child&& other) noexcept;
  Child& operator=(Child&& other) noexcept;
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  pid_t pid() const { return pid_; }
  /// Non-blocking: the exit status when the child has ended.
  std::optional<ExitStatus> poll();
  /// Waits up to `timeout`; nothing when still running then.
  std::optional<ExitStatus> wait_for(std::chrono::duration<double> timeout);
  /// Sends `signal`; harmless when already ended.
  void signal(int signal);
  /// SIGTERM, then SIGKILL after `grace`; returns the final status.
  ExitStatus stop(std::chrono::duration<double> grace = std::chrono::seconds(2));
  /// Reads whatever captured stdout is available until EOF or `timeout` (the whole
  /// output of a child that has exited).
  std::string read_output(std::chrono::duration<double> timeout);

 private:
  pid_t pid_ = -1;
  int stdout_fd_ = -1;
  std::optional<ExitStatus> status_;
  std::string program_;
};

/// The directory holding the running executable (from /proc/self/exe).
std::string executable_dir();

}  // namespace follow::proc
