#pragma once
// The campaign report: DIR/report.md (markdown tables) and DIR/report_data.json (what the plots
// need), from the summaries in DIR/runs/<id>/summary.json. Everything above the "Table 2" heading
// depends only on the episodes (deterministic in lockstep), so reports of the same campaign made
// on one machine or merged from shards agree there; Table 2 is wall-clock time.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "launcher/campaign.h"

namespace hbmpc::launcher {

struct Spread {
  int n = 0;
  double median = 0, min = 0, max = 0, q1 = 0, q3 = 0;
};

// Quantiles by linear interpolation between order statistics (q at position q·(n−1)).
Spread SpreadOf(std::vector<double> values);

// HumanoidBench scores an episode of 1000 env steps, and its success bars are for that sum. A
// longer episode is scored over its first 1000 rewards, where HumanoidBench's episode would have
// stopped (the paper's Fig. 1 against its Fig. 3); NaN if the summary lacks them.
constexpr int kHumanoidBenchEpisodeSteps = 1000;
double HumanoidBenchEpisodeScore(const nlohmann::json& summary);

// HumanoidBench's success bar and the best published RL score (humanoidbench.md); 0 if unknown.
double SuccessBar(const std::string& task);
double PublishedRlScore(const std::string& task);

// Planner time per episode at the paper's fixed iterations (mpc-port.md, Table 2), for scale: the
// paper's on a MacBook Air M1, and a reference MPC implementation's on a 2-core machine like the
// development one with 2 threads. 0 if unknown.
struct ReferencePlannerSeconds {
  double paper_m1 = 0;
  double reference_two_threads = 0;
};
ReferencePlannerSeconds ReferencePlannerTime(const std::string& task);

// One markdown table; every row must have as many cells as the header.
std::string MarkdownTable(const std::vector<std::string>& header,
                          const std::vector<std::vector<std::string>>& rows);

// A run's plant as summary.json's "plant" (plant::Describe) gives it, the keys that differ from the
// shipped scene only: "friction 0.5, payload 5 kg on torso_link at (0, 0, 0)"; "nominal" for a
// summary without one (or with every key at its default).
std::string PlantText(const nlohmann::json& plant);

struct ReportInput {
  std::string campaign_name;
  std::vector<CampaignRun> runs;
  std::vector<nlohmann::json> summaries;  // one per run, null where the run is not done
  // One per run where given: DIR/runs/<id>/estimation_trace.json (state_source: estimator), null
  // where the run has none. May be left empty.
  std::vector<nlohmann::json> estimation_traces;
};

// The Estimation section's rows: per done run with summary.json's estimation_error (state_source:
// estimator), in campaign order: run, task, method, seed, matched steps, base position RMS and
// max (cm), base height RMS (cm), orientation RMS and max (degrees), base linear velocity RMS and
// max (m/s), base angular velocity RMS and max (rad/s), joint velocity RMS (rad/s).
std::vector<std::vector<std::string>> EstimationRows(const ReportInput& input);

ReportInput ReadRuns(const Campaign& campaign, const std::vector<CampaignRun>& runs,
                     const std::string& out_dir);

// The Robustness section: per perturbation (a sweep, or an axis over a perturbation key; see
// SweepPoint), per line (the task, " realtime" for a realtime clock, or the base file's stem with
// a base axis; plus any other axis but the seed), per magnitude, the done runs' outcomes.
struct RobustnessPoint {
  std::string value;  // the magnitude as written
  double magnitude;   // NaN when not a number
  int runs = 0, falls = 0, successes = 0;
  Spread score;  // the episodes' scores (summary.json "score")
  // Sums and maxima of summary.json's "disturbances" over the runs that have one; has_disturbances
  // false when none has (runs without disturbances, or a sim that does not report them).
  bool has_disturbances = false;
  int disturbances = 0, falls_within_3s = 0;
  double largest_impulse = 0, largest_impulse_survived = 0;
};
struct RobustnessLine {
  std::string line, task, clock;
  std::vector<RobustnessPoint> points;  // ascending magnitude (as listed if any is not a number)
};
struct RobustnessTable {
  std::string perturbation, key;
  std::string figure;  // robustness_<perturbation>.png
  std::vector<RobustnessLine> lines;
};

// Every perturbation of the done runs that some line has at two magnitudes or more, in campaign
// order (one magnitude compares nothing).
std::vector<RobustnessTable> Robustness(const ReportInput& input);

std::string ReportMarkdown(const ReportInput& input, const std::vector<std::string>& figures);
nlohmann::json ReportData(const ReportInput& input);

// Writes report_data.json, runs scripts/report/plots.py (when python3 with matplotlib is there)
// and report.md. Returns the path of report.md.
std::string WriteReport(const ReportInput& input, const std::string& out_dir,
                        const std::string& plot_script);

}  // namespace hbmpc::launcher
