#pragma once
// Evaluation campaigns: a cross product of scenario keys over one base scenario. YAML:
//
//   name: smoke                       # required; names the report
//   base: ../scenarios/stand.yaml     # required; relative to this file
//   axes:                             # required; every run takes one value of each axis
//     task: [stand, walk]
//     cost: [shaped, hb]
//     seed: [0, 1, 2]
//   set: {episode_seconds: 1}         # optional; applied to every run, before per_task
//   per_task:                         # optional; applied to the runs of that task, last
//     push: {planner: sampling, iterations: 5, planner_settings.horizon: 1.0}
//
// Axis and set/per_task keys are scenario keys (scenario/scenario.h; map entries as
// `planner_settings.horizon`); every run is validated as `hbmpc run` would. Errors name the file,
// the key and what is allowed. A run's id is made of its axis values in a fixed key order, so it
// stays the same when axes are reordered or grown; resuming and merging rely on that.

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace hbmpc::launcher {

struct CampaignError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct CampaignRun {
  std::string id;                                  // stable; also the folder DIR/runs/<id>
  std::map<std::string, std::string> axis_values;  // axis key -> value, as written
  std::vector<std::string> overrides;  // key=value, in the order `hbmpc run` applies them
};

struct Campaign {
  std::string source;
  std::string name;
  std::string base;  // absolute path of the base scenario
  std::vector<std::pair<std::string, std::vector<std::string>>> axes;  // in id order
  std::vector<std::string> set;
  std::map<std::string, std::vector<std::string>> per_task;
};

Campaign LoadCampaign(const std::string& path);

// Every run of the cross product, in a stable order (axes in id order, values as listed).
std::vector<CampaignRun> ExpandRuns(const Campaign& campaign);

// Shard `index` (1-based) of `count`: every count-th run starting at index-1, so shards are
// disjoint, cover all runs, and differ in size by at most one.
std::vector<CampaignRun> ShardRuns(const std::vector<CampaignRun>& runs, int index, int count);

// Parses "I/N" (1 <= I <= N); throws CampaignError otherwise.
std::pair<int, int> ParseShard(const std::string& text);

// The argv of one self-contained `hbmpc run` for a run whose results go to out_dir/runs/<id>.
std::vector<std::string> RunCommand(const Campaign& campaign, const CampaignRun& run,
                                    const std::string& hbmpc_path, const std::string& out_dir);

// argv as one POSIX shell line (arguments single-quoted where needed).
std::string ShellLine(const std::vector<std::string>& argv);

}  // namespace hbmpc::launcher
