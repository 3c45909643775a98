#pragma once
// What a realtime process (sim_server, mpc_server, task_manager) asks of the OS, as robotics stacks
// do, and the report of what it got:
//   --priority fifo:N | nice:N | none   SCHED_FIFO at N (1–99), or SCHED_OTHER at nice N (−20–19),
//                                       or the inherited scheduling (default, today's behaviour);
//   --cpus LIST                         CPU affinity, e.g. "0,1", "0-3", "0-1,3" (default: as
//                                       inherited); every CPU must be in the allowed set;
//   --lock-memory                       mlockall(MCL_CURRENT | MCL_FUTURE): no page faults to disk.
// Apply sets them on the calling thread; on Linux threads created after it inherit the policy,
// priority, nice value and affinity (pthread's default PTHREAD_INHERIT_SCHED), so a main applies
// them before it starts any thread (mpc_server's pool) and ReadThreads checks every thread got
// them. What cannot be had is no error: SCHED_FIFO refused (EPERM: no CAP_SYS_NICE, or a zero
// RLIMIT_RTPRIO) falls back to nice, a refused nice leaves the inherited one, a refused mlockall
// leaves memory unlocked — each with a warning that says why and what it fell back to. Bad values
// (a priority out of range, a malformed list, a CPU not allowed) are errors naming the flag.
// The OS calls go through SystemCalls so that tests can refuse them.

#include <functional>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace hbmpc::realtime_resources {

struct Priority {
  enum class Kind { kNone, kNice, kFifo };
  Kind kind = Kind::kNone;
  int value = 0;  // the nice value or the SCHED_FIFO priority
  bool operator==(const Priority&) const = default;
};

// The nice value a refused SCHED_FIFO falls back to: above normal work, as a lab would renice.
constexpr int kFallbackNice = -10;

// "none" | "nice:N" (N in [-20, 19]) | "fifo:N" (N in [1, 99]). Throws std::invalid_argument
// naming `what` (the flag or scenario key) and the allowed forms.
Priority ParsePriority(const std::string& text, const std::string& what);
std::string ToString(const Priority& priority);  // the form ParsePriority reads

// "0,1", "0-3", "0-1,3": the CPUs, sorted, each once. Throws std::invalid_argument naming `what`
// for an empty list, a malformed item, a reversed range or a CPU beyond 1023.
std::vector<int> ParseCpuList(const std::string& text, const std::string& what);
std::string FormatCpuList(const std::vector<int>& cpus);  // "0-1,3"; "" for none
// Throws std::invalid_argument naming `what` and the allowed set when a CPU is not in `allowed`.
void CheckCpusAllowed(const std::vector<int>& cpus, const std::vector<int>& allowed,
                      const std::string& what);

struct Request {
  Priority priority;
  std::vector<int> cpus;  // empty: as inherited
  bool lock_memory = false;
  bool IsDefault() const {
    return priority.kind == Priority::Kind::kNone && cpus.empty() && !lock_memory;
  }
};

// What the thread (or process) has, read back from the OS.
struct Granted {
  std::string policy;  // "fifo", "other", or another policy's name
  int fifo_priority = 0;
  int nice = 0;
  std::vector<int> cpus;
  bool memory_locked = false;
  std::vector<std::string> warnings;  // what was asked and not had, and what was done instead
};

// The OS calls, each returning 0 or an errno value (never -1). tid 0: the calling thread.
struct SystemCalls {
  std::function<int(int tid, int fifo_priority)> set_fifo;  // sched_setscheduler(SCHED_FIFO)
  std::function<int(int tid, int nice)> set_nice;           // setpriority(PRIO_PROCESS, tid)
  std::function<int(int tid, const std::vector<int>& cpus)> set_affinity;
  std::function<int()> lock_all;  // mlockall(MCL_CURRENT | MCL_FUTURE)
  // Read back.
  std::function<int(int tid, std::string* policy, int* fifo_priority)> get_policy;
  std::function<int(int tid, int* nice)> get_nice;
  std::function<int(int tid, std::vector<int>* cpus)> get_affinity;
  std::function<bool()> memory_locked;         // VmLck > 0 in /proc/self/status
  std::function<std::vector<int>()> tids;      // /proc/self/task
  std::function<std::string()> memlock_limit;  // RLIMIT_MEMLOCK, for the warning's fix
};
const SystemCalls& Linux();

// The CPUs this process may run on (sched_getaffinity): what --cpus is checked against.
std::vector<int> AllowedCpus();

// Applies the request to the calling thread and reads back what it got. Never throws for what
// the OS refuses (see above); CheckCpusAllowed first for a clear error.
Granted Apply(const Request& request, const SystemCalls& sys = Linux());
// What the calling thread has now.
Granted Read(const SystemCalls& sys = Linux());

// Every thread of the process, against the calling thread's policy, priority, nice and affinity:
// {"threads": N, "threads_alike": M}, M < N naming a thread that did not inherit them.
nlohmann::json ReadThreads(const SystemCalls& sys = Linux());

// {"requested": {"priority": "fifo:50", "cpus": "0", "lock_memory": true},
//  "granted": {"policy": "fifo", "fifo_priority": 50, "nice": 0, "cpus": "0", "memory_locked":
//  true}, "warnings": [...]}
nlohmann::json ToJson(const Request& request, const Granted& granted);

// The start-up report's marker: a process logs kReportMarker + ToJson(...).dump() once, and
// `hbmpc run` reads it back from the process's log into summary.json (FindReport).
constexpr const char* kReportMarker = "realtime resources: ";
// The JSON after the first kReportMarker in a log's text; null when there is none or it is not
// JSON.
nlohmann::json FindReport(const std::string& log_text);

}  // namespace hbmpc::realtime_resources
