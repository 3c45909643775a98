#pragma once
// Child processes for scenario tests: started with posix_spawn, stopped with a signal, reaped with
// a deadline, and never left behind (the destructor kills what is still running).

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace hbmpc::scenario {

class Process {
 public:
  // Starts argv[0] (a path) with the given arguments; stdout and stderr go to log_path if given.
  Process(std::vector<std::string> argv, const std::string& log_path = "");
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  pid_t pid() const { return pid_; }
  bool Running();
  void Signal(int signal);
  // Waits up to timeout_s for the process to exit; returns its exit status (or 128 + signal).
  std::optional<int> Wait(double timeout_s);
  // SIGTERM, wait, then SIGKILL if needed; returns the exit status.
  int Stop(double timeout_s = 5.0);

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
};

// $HBMPC_BIN_DIR/<name>, the build's binary folder.
std::string BinPath(const std::string& name);

}  // namespace hbmpc::scenario
