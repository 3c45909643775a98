#include "realtime_resources/realtime_resources.h"

#include <dirent.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

namespace hbmpc::realtime_resources {
namespace {

constexpr int kMaxCpu = 1023;  // CPU_SETSIZE − 1

const char* PriorityForms() {
  return "none | nice:N with N in [-20, 19] | fifo:N with N in [1, 99]";
}

// A whole decimal integer (sign allowed) or nothing.
bool ParseInt(const std::string& text, int* out) {
  if (text.empty() || text.size() > 6) return false;
  size_t i = (text[0] == '-' || text[0] == '+') ? 1 : 0;
  if (i == text.size()) return false;
  for (size_t j = i; j < text.size(); ++j) {
    if (text[j] < '0' || text[j] > '9') return false;
  }
  *out = std::stoi(text);
  return true;
}

std::string ErrnoName(int e) {
  switch (e) {
    case EPERM:
      return "EPERM";
    case EACCES:
      return "EACCES";
    case ENOMEM:
      return "ENOMEM";
    case EAGAIN:
      return "EAGAIN";
    case EINVAL:
      return "EINVAL";
    case ESRCH:
      return "ESRCH";
    default:
      return "errno " + std::to_string(e);
  }
}

std::string Errno(int e) { return ErrnoName(e) + " (" + std::strerror(e) + ")"; }

int Result(int rc) { return rc == 0 ? 0 : errno; }

}  // namespace

Priority ParsePriority(const std::string& text, const std::string& what) {
  const auto fail = [&]() -> Priority {
    throw std::invalid_argument(what + ": '" + text +
                                "' is not a priority (allowed: " + PriorityForms() + ")");
  };
  if (text == "none") return {};
  const size_t colon = text.find(':');
  if (colon == std::string::npos) return fail();
  const std::string kind = text.substr(0, colon);
  int value = 0;
  if (!ParseInt(text.substr(colon + 1), &value)) return fail();
  if (kind == "nice" && value >= -20 && value <= 19) return {Priority::Kind::kNice, value};
  if (kind == "fifo" && value >= 1 && value <= 99) return {Priority::Kind::kFifo, value};
  return fail();
}

std::string ToString(const Priority& p) {
  switch (p.kind) {
    case Priority::Kind::kNone:
      return "none";
    case Priority::Kind::kNice:
      return "nice:" + std::to_string(p.value);
    case Priority::Kind::kFifo:
      return "fifo:" + std::to_string(p.value);
  }
  return "none";
}

std::vector<int> ParseCpuList(const std::string& text, const std::string& what) {
  const auto fail = [&](const std::string& why) {
    throw std::invalid_argument(what + ": '" + text + "' is not a CPU list (" + why +
                                "; e.g. 0,1 or 0-3 or 0-1,3)");
  };
  if (text.empty()) fail("empty");
  std::set<int> cpus;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    const size_t dash = item.find('-');
    int lo = 0, hi = 0;
    const bool ok = dash == std::string::npos ? ParseInt(item, &lo) && (hi = lo, true)
                                              : ParseInt(item.substr(0, dash), &lo) &&
                                                    ParseInt(item.substr(dash + 1), &hi);
    if (!ok || item[0] == '-' || item[0] == '+' ||
        (dash != std::string::npos && (item[dash + 1] == '-' || item[dash + 1] == '+'))) {
      fail("item '" + item + "' is neither N nor N-M");
    }
    if (lo > hi) fail("range '" + item + "' runs backwards");
    if (hi > kMaxCpu) fail("CPU " + std::to_string(hi) + " is beyond " + std::to_string(kMaxCpu));
    for (int c = lo; c <= hi; ++c) cpus.insert(c);
  }
  if (text.back() == ',') fail("a trailing comma");
  return {cpus.begin(), cpus.end()};
}

std::string FormatCpuList(const std::vector<int>& cpus) {
  std::string out;
  for (size_t i = 0; i < cpus.size();) {
    size_t j = i;
    while (j + 1 < cpus.size() && cpus[j + 1] == cpus[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += std::to_string(cpus[i]);
    if (j > i) {
      out += '-';
      out += std::to_string(cpus[j]);
    }
    i = j + 1;
  }
  return out;
}

void CheckCpusAllowed(const std::vector<int>& cpus, const std::vector<int>& allowed,
                      const std::string& what) {
  for (int c : cpus) {
    if (!std::binary_search(allowed.begin(), allowed.end(), c)) {
      throw std::invalid_argument(what + ": CPU " + std::to_string(c) +
                                  " is not in this process's allowed set " +
                                  FormatCpuList(allowed) + " (nproc, taskset -p $$)");
    }
  }
}

const SystemCalls& Linux() {
  static const SystemCalls calls = [] {
    SystemCalls s;
    s.set_fifo = [](int tid, int priority) {
      sched_param param{};
      param.sched_priority = priority;
      return Result(sched_setscheduler(tid, SCHED_FIFO, &param));
    };
    // On Linux setpriority(PRIO_PROCESS, tid) is per thread, like sched_setscheduler.
    s.set_nice = [](int tid, int nice) { return Result(setpriority(PRIO_PROCESS, tid, nice)); };
    s.set_affinity = [](int tid, const std::vector<int>& cpus) {
      cpu_set_t set;
      CPU_ZERO(&set);
      for (int c : cpus) CPU_SET(c, &set);
      return Result(sched_setaffinity(tid, sizeof(set), &set));
    };
    s.lock_all = [] { return Result(mlockall(MCL_CURRENT | MCL_FUTURE)); };
    s.get_policy = [](int tid, std::string* policy, int* priority) {
      const int p = sched_getscheduler(tid);
      if (p < 0) return errno;
      sched_param param{};
      if (sched_getparam(tid, &param) != 0) return errno;
      switch (p) {
        case SCHED_OTHER:
          *policy = "other";
          break;
        case SCHED_FIFO:
          *policy = "fifo";
          break;
        case SCHED_RR:
          *policy = "rr";
          break;
        case SCHED_BATCH:
          *policy = "batch";
          break;
        case SCHED_IDLE:
          *policy = "idle";
          break;
        default:
          *policy = "policy " + std::to_string(p);
      }
      *priority = param.sched_priority;
      return 0;
    };
    s.get_nice = [](int tid, int* nice) {
      errno = 0;
      const int n = getpriority(PRIO_PROCESS, tid);
      if (n == -1 && errno != 0) return errno;
      *nice = n;
      return 0;
    };
    s.get_affinity = [](int tid, std::vector<int>* cpus) {
      cpu_set_t set;
      CPU_ZERO(&set);
      if (sched_getaffinity(tid, sizeof(set), &set) != 0) return errno;
      cpus->clear();
      for (int c = 0; c <= kMaxCpu; ++c) {
        if (CPU_ISSET(c, &set)) cpus->push_back(c);
      }
      return 0;
    };
    s.memory_locked = [] {
      std::ifstream status("/proc/self/status");
      for (std::string line; std::getline(status, line);) {
        if (line.rfind("VmLck:", 0) == 0) return std::stol(line.substr(6)) > 0;
      }
      return false;
    };
    s.tids = [] {
      std::vector<int> tids;
      if (DIR* dir = opendir("/proc/self/task")) {
        while (const dirent* e = readdir(dir)) {
          if (e->d_name[0] != '.') tids.push_back(std::atoi(e->d_name));
        }
        closedir(dir);
      }
      std::sort(tids.begin(), tids.end());
      return tids;
    };
    s.memlock_limit = [] {
      rlimit limit{};
      if (getrlimit(RLIMIT_MEMLOCK, &limit) != 0) return std::string("unknown");
      if (limit.rlim_cur == RLIM_INFINITY) return std::string("unlimited");
      return std::to_string(limit.rlim_cur / 1024) + " KiB";
    };
    return s;
  }();
  return calls;
}

std::vector<int> AllowedCpus() {
  std::vector<int> cpus;
  Linux().get_affinity(0, &cpus);
  return cpus;
}

Granted Read(const SystemCalls& sys) {
  Granted g;
  if (const int e = sys.get_policy(0, &g.policy, &g.fifo_priority))
    g.policy = "unknown " + Errno(e);
  sys.get_nice(0, &g.nice);
  sys.get_affinity(0, &g.cpus);
  g.memory_locked = sys.memory_locked();
  return g;
}

Granted Apply(const Request& request, const SystemCalls& sys) {
  std::vector<std::string> warnings;
  const Priority& p = request.priority;
  const std::string asked = "--priority " + ToString(p);
  if (p.kind == Priority::Kind::kFifo) {
    if (const int e = sys.set_fifo(0, p.value)) {
      std::string warning =
          asked + ": SCHED_FIFO refused, " + Errno(e) +
          (e == EPERM ? ": needs root, CAP_SYS_NICE or `ulimit -r " + std::to_string(p.value) + "`"
                      : "") +
          "; fell back to nice " + std::to_string(kFallbackNice);
      if (const int e2 = sys.set_nice(0, kFallbackNice)) {
        warning += ", refused too (" + Errno(e2) + "): the inherited scheduling stays";
      }
      warnings.push_back(warning);
    }
  } else if (p.kind == Priority::Kind::kNice) {
    if (const int e = sys.set_nice(0, p.value)) {
      warnings.push_back(asked + ": refused, " + Errno(e) +
                         (e == EACCES || e == EPERM
                              ? ": a lower nice needs root, CAP_SYS_NICE or RLIMIT_NICE"
                              : "") +
                         "; the inherited nice stays");
    }
  }
  if (!request.cpus.empty()) {
    if (const int e = sys.set_affinity(0, request.cpus)) {
      warnings.push_back("--cpus " + FormatCpuList(request.cpus) + ": refused, " + Errno(e) +
                         "; the inherited affinity stays");
    }
  }
  if (request.lock_memory) {
    if (const int e = sys.lock_all()) {
      warnings.push_back("--lock-memory: mlockall(MCL_CURRENT | MCL_FUTURE) failed, " + Errno(e) +
                         "; RLIMIT_MEMLOCK is " + sys.memlock_limit() +
                         ": raise it (`ulimit -l unlimited`, memlock in "
                         "/etc/security/limits.conf) or give CAP_IPC_LOCK; memory stays unlocked");
    }
  }
  Granted g = Read(sys);
  g.warnings = std::move(warnings);
  return g;
}

nlohmann::json ReadThreads(const SystemCalls& sys) {
  const Granted self = Read(sys);
  const std::vector<int> tids = sys.tids();
  int alike = 0;
  std::vector<int> different;
  for (int tid : tids) {
    std::string policy;
    int priority = 0, nice = 0;
    std::vector<int> cpus;
    const bool read = sys.get_policy(tid, &policy, &priority) == 0 &&
                      sys.get_nice(tid, &nice) == 0 && sys.get_affinity(tid, &cpus) == 0;
    if (read && policy == self.policy && priority == self.fifo_priority && nice == self.nice &&
        cpus == self.cpus) {
      ++alike;
    } else {
      different.push_back(tid);
    }
  }
  nlohmann::json out = {{"threads", tids.size()}, {"threads_alike", alike}};
  if (!different.empty()) out["threads_different"] = different;
  return out;
}

nlohmann::json ToJson(const Request& request, const Granted& granted) {
  return {{"requested",
           {{"priority", ToString(request.priority)},
            {"cpus", FormatCpuList(request.cpus)},
            {"lock_memory", request.lock_memory}}},
          {"granted",
           {{"policy", granted.policy},
            {"fifo_priority", granted.fifo_priority},
            {"nice", granted.nice},
            {"cpus", FormatCpuList(granted.cpus)},
            {"memory_locked", granted.memory_locked}}},
          {"warnings", granted.warnings}};
}

nlohmann::json FindReport(const std::string& log_text) {
  const size_t at = log_text.find(kReportMarker);
  if (at == std::string::npos) return nullptr;
  const size_t from = at + std::strlen(kReportMarker);
  const size_t end = log_text.find('\n', from);
  nlohmann::json report = nlohmann::json::parse(
      log_text.substr(from, end == std::string::npos ? std::string::npos : end - from), nullptr,
      false);
  return report.is_discarded() ? nlohmann::json(nullptr) : report;
}

}  // namespace hbmpc::realtime_resources
