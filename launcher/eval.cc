#include "launcher/eval.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include "bus/stop_signal.h"
#include "launcher/child_process.h"

namespace hbmpc::launcher {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

fs::path RunDir(const std::string& out_dir, const CampaignRun& run) {
  return fs::path(out_dir) / "runs" / run.id;
}

std::string Duration(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof(text), "%ldh%02ldm", s / 3600, s / 60 % 60);
  } else {
    std::snprintf(text, sizeof(text), "%ldm%02lds", s / 60, s % 60);
  }
  return text;
}

// A bar redrawn in place on a terminal; in a log file, one line whenever the counts change.
class ProgressBar {
 public:
  void Show(int done, int total, int failed, int running, double elapsed_s, int finished_now) {
    constexpr int kWidth = 30;
    const int filled = total == 0 ? kWidth : done * kWidth / total;
    const std::string bar = std::string(filled, '#') + std::string(kWidth - filled, '.');
    // Time per run at the current parallelism, from the runs finished by this invocation only
    // (skipped ones took no time here).
    const std::string eta =
        finished_now == 0 ? "?" : Duration(elapsed_s / finished_now * (total - done));
    char counts[160];
    std::snprintf(counts, sizeof(counts), "[%s] %d/%d done, %d running, %d failed", bar.c_str(),
                  done, total, running, failed);
    if (terminal_) {
      std::fprintf(stderr, "\r%s, ETA %s   ", counts, eta.c_str());
    } else if (counts != last_) {
      std::fprintf(stderr, "%s, ETA %s\n", counts, eta.c_str());
    }
    last_ = counts;
    std::fflush(stderr);
  }
  void Finish() {
    if (terminal_) std::fprintf(stderr, "\n");
  }

 private:
  bool terminal_ = isatty(STDERR_FILENO) != 0;
  std::string last_;
};

}  // namespace

int EvalOptions::DefaultJobs() {
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  return std::max(1, static_cast<int>(cores / 2));
}

nlohmann::json ReadResultSummary(const std::string& summary_path) {
  std::ifstream in(summary_path);
  if (!in) return nullptr;
  nlohmann::json summary = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!summary.is_object()) return nullptr;
  const std::string ended_by = summary.value("terminated_by", "");
  const bool result = ended_by == "time_limit" || ended_by == "fell" || ended_by == "success" ||
                      ended_by == "diverged";
  return result ? summary : nullptr;
}

bool RunDone(const std::string& out_dir, const CampaignRun& run) {
  return !ReadResultSummary((RunDir(out_dir, run) / "summary.json").string()).is_null();
}

EvalResult RunCampaign(const Campaign& campaign, const std::vector<CampaignRun>& runs,
                       const EvalOptions& options) {
  bus::InstallStopSignals();
  EvalResult result;
  std::vector<const CampaignRun*> pending;
  for (const CampaignRun& run : runs) {
    if (RunDone(options.out_dir, run)) {
      ++result.skipped;
    } else {
      pending.push_back(&run);
    }
  }
  struct Active {
    const CampaignRun* run;
    std::unique_ptr<Process> process;
  };
  std::vector<Active> active;
  size_t next = 0;
  const auto start = Clock::now();
  const int total = static_cast<int>(runs.size());
  const int jobs = std::max(1, options.jobs);
  ProgressBar progress;
  auto finish = [&](Active& a, int status) {
    ++result.ran;
    if (status != 0 || !RunDone(options.out_dir, *a.run)) {
      ++result.failed;
      result.failed_ids.push_back(a.run->id);
    }
  };
  while ((next < pending.size() || !active.empty()) && !bus::StopRequested()) {
    for (auto it = active.begin(); it != active.end();) {
      if (const auto status = it->process->Wait(0.0)) {
        finish(*it, *status);
        it = active.erase(it);
      } else {
        ++it;
      }
    }
    while (next < pending.size() && static_cast<int>(active.size()) < jobs) {
      const CampaignRun* run = pending[next++];
      const fs::path dir = RunDir(options.out_dir, *run);
      fs::remove_all(dir);
      fs::create_directories(dir);
      active.push_back({run, std::make_unique<Process>(
                                 RunCommand(campaign, *run, options.hbmpc_path, options.out_dir),
                                 (dir / "eval.log").string())});
    }
    if (options.progress) {
      const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
      progress.Show(result.skipped + result.ran, total, result.failed,
                    static_cast<int>(active.size()), elapsed, result.ran);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  // Stopped early: each child `hbmpc run` stops its own processes on SIGTERM.
  for (Active& a : active) finish(a, a.process->Stop(30.0));
  if (options.progress) progress.Finish();
  return result;
}

int MergeRuns(const std::vector<CampaignRun>& runs, const std::vector<std::string>& from_dirs,
              const std::string& out_dir) {
  int copied = 0;
  for (const CampaignRun& run : runs) {
    if (RunDone(out_dir, run)) continue;
    for (const std::string& from : from_dirs) {
      if (!RunDone(from, run)) continue;
      const fs::path target = RunDir(out_dir, run);
      fs::remove_all(target);
      fs::create_directories(target.parent_path());
      fs::copy(RunDir(from, run), target, fs::copy_options::recursive);
      ++copied;
      break;
    }
  }
  return copied;
}

}  // namespace hbmpc::launcher
