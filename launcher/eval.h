#pragma once
// `hbmpc eval`: runs a campaign's runs as child `hbmpc run` processes, K at a time, each on a bus
// of its own (every `hbmpc run` enters its own private network namespace, or uses its own port).
// A run is done when DIR/runs/<id>/summary.json records an episode that ran to its end (time
// limit, fall, success or divergence: results); one that was stopped by a signal or aborted (a
// process went silent) is not a result and runs again. Done runs are never repeated, so an
// interrupted campaign resumes where it stopped. A run that is not done is started afresh (its
// folder is cleared first); the child's output goes to DIR/runs/<id>/eval.log.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "launcher/campaign.h"

namespace hbmpc::launcher {

struct EvalOptions {
  std::string out_dir;
  std::string hbmpc_path;  // the `hbmpc` executable the runs use
  // Runs at a time. Each run is at least two busy processes (simulator and planner, which waits
  // on the simulator in lockstep only part of the time), so half the cores is the default.
  int jobs = DefaultJobs();
  bool progress = true;  // a progress bar on stderr

  static int DefaultJobs();
};

struct EvalResult {
  int skipped = 0;  // already done in out_dir
  int ran = 0;
  int failed = 0;  // exited non-zero or left no summary.json
  std::vector<std::string> failed_ids;
};

bool RunDone(const std::string& out_dir, const CampaignRun& run);

// A summary.json whose episode ran to its end (see above); null for one that did not, and for a
// missing or unreadable file.
nlohmann::json ReadResultSummary(const std::string& summary_path);

// Runs what is not done yet; returns when every run finished or a stop signal arrived (then the
// running children are stopped with SIGTERM and reaped).
EvalResult RunCampaign(const Campaign& campaign, const std::vector<CampaignRun>& runs,
                       const EvalOptions& options);

// Copies every done run of `runs` found in `from_dirs` into out_dir/runs (a run found in several
// folders is taken from the first). Returns how many were copied.
int MergeRuns(const std::vector<CampaignRun>& runs, const std::vector<std::string>& from_dirs,
              const std::string& out_dir);

}  // namespace hbmpc::launcher
