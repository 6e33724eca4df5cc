// A supervised child process: fork/exec with its output in a log file, dying
// with its parent (PR_SET_PDEATHSIG), stopped politely (SIGTERM, wait, then
// SIGKILL after a timeout) so no process outlives the run that started it.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace mapunc::run {

struct ExitStatus {
  bool exited = false;  // normal exit (code valid) vs killed by a signal
  int code = 0;
  int signal = 0;
  bool Success() const { return exited && code == 0; }
  std::string Describe() const;  // "exit 0", "killed by SIGKILL"
};

class ChildProcess {
 public:
  /// Starts argv[0] (a path) with argv; stdout and stderr go to `log_path`
  /// (appended; "" keeps the parent's). `extra_env` entries are "NAME=value".
  /// Throws std::runtime_error when the program cannot be started.
  ChildProcess(std::string name, const std::vector<std::string>& argv, const std::string& log_path,
               const std::vector<std::string>& extra_env = {});
  /// Stops the process if it still runs (Stop with the default timeout).
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  const std::string& name() const { return name_; }
  pid_t pid() const { return pid_; }
  /// Non-blocking: reaps the child if it has exited.
  bool Running();
  /// Waits up to `timeout` for the child to exit on its own.
  std::optional<ExitStatus> WaitFor(std::chrono::milliseconds timeout);
  /// Sends a signal (no-op once reaped).
  void Signal(int sig);
  /// SIGTERM, wait up to `timeout`, then SIGKILL and reap. Returns how it ended
  /// and sets *killed when SIGKILL was needed.
  ExitStatus Stop(std::chrono::milliseconds timeout = std::chrono::seconds(10),
                  bool* killed = nullptr);
  /// The exit status once reaped.
  const std::optional<ExitStatus>& status() const { return status_; }

 private:
  std::string name_;
  pid_t pid_ = -1;
  std::optional<ExitStatus> status_;
};

}  // namespace mapunc::run
