#pragma once
// Child processes for the launcher and scenario tests: started with posix_spawn, stopped with a
// signal, reaped with a deadline, and never left behind (the destructor kills what still runs).

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace hbmpc::launcher {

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

// A short command run to its end: its exit status (128 + signal; 124 when it ran past the timeout
// and was killed) and what it wrote to stdout and stderr, together in order.
struct Finished {
  int status = 0;
  std::string output;
};
// Throws std::runtime_error naming argv[0] when it cannot be started.
Finished RunToEnd(const std::vector<std::string>& argv, double timeout_s);

}  // namespace hbmpc::launcher
