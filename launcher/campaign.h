#pragma once
// Evaluation campaigns: a cross product of scenario keys over one base scenario, and optionally
// sweeps (one perturbation at a time) unioned with it. YAML:
//
//   name: smoke                       # required; names the report
//   base: ../scenarios/stand.yaml     # relative to this file; required unless axes has `base`
//   axes:                             # every run takes one value of each axis
//     task: [stand, walk]
//     cost: [shaped, hb]
//     seed: [0, 1, 2]
//   set: {episode_seconds: 1}         # optional; applied to every run, before per_task
//   per_task:                         # optional; applied to the runs of that task, last
//     push: {planner: sampling, iterations: 5, planner_settings.horizon: 1.0}
//
// An axis `base: [../scenarios/walk.yaml, ../scenarios/walk_realtime.yaml]` gives each run its
// own base scenario file (relative to this file; the id part is the file's stem): the shipped
// scenarios' settings as they are, lockstep and realtime side by side.
//
//   sweeps:                           # optional; each a perturbation varied alone
//     friction:                       # the name: [a-z0-9_], the run id part (friction0.5)
//       key: plant.friction           # required; one scenario key, not one of the axes
//       values: [0.8, 0.5, 0.3]       # required; its magnitudes
//       nominal: 1.0                  # optional; the magnitude the unperturbed runs have
//       set: {plant.payload.body: torso_link}   # optional; after `set` and key=value
//       axes: {base: [../scenarios/walk.yaml]}  # optional; replaces axes of the same key
//
// The runs are the union of the axes' cross product without any sweep (the unperturbed runs;
// only when axes are given and some sweep has `nominal`, or there are no sweeps) and, per sweep,
// the product of the axes (with its replacements) and its values. An unperturbed run stands at
// every sweep's nominal magnitude in the report, so it is run once, not once per sweep.
//
// Axis and set/per_task keys are scenario keys (scenario/scenario.h; map entries as
// `planner_settings.horizon`); a value may be a list or map (written as flow YAML). Every run is
// validated as `hbmpc run` would. Errors name the file, the key and what is allowed. A run's id
// is made of its axis values in a fixed key order (base, task, cost, planner, protocol, other keys
// alphabetically, the sweep, seed), so it stays the same when axes are reordered or grown;
// resuming and merging rely on that.

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hbmpc::launcher {

struct CampaignError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A perturbation's magnitude that a run stands for, for the report's Robustness section: a sweep's
// run its own value, an unperturbed run each sweep's nominal, and a run of a plain axis over a
// perturbation key (plant., plant_randomization., random_pushes., velocity_kicks., pushes,
// plan_delay_steps) that axis's value, named by the key.
struct SweepPoint {
  std::string sweep;  // the sweep's name, or the axis key
  std::string key;    // the scenario key
  std::string value;  // the magnitude, as written
};

struct CampaignRun {
  std::string id;                                  // stable; also the folder DIR/runs/<id>
  std::map<std::string, std::string> axis_values;  // axis (or sweep) key -> value, as written
  std::vector<std::string> overrides;  // key=value, in the order `hbmpc run` applies them
  std::string base;                    // absolute path of the run's base scenario
  std::vector<SweepPoint> points;
};

using Axes = std::vector<std::pair<std::string, std::vector<std::string>>>;  // in id order

struct Sweep {
  std::string name, key;
  std::vector<std::string> values;
  std::optional<std::string> nominal;
  std::vector<std::string> set;
  Axes axes;  // replacements of the campaign's axes of the same key
};

// True for the scenario keys the report treats as perturbations (SweepPoint).
bool IsPerturbationKey(const std::string& key);

struct Campaign {
  std::string source;
  std::string name;
  std::string base;  // absolute path of the base scenario; empty when `base` is an axis
  Axes axes;
  std::vector<Sweep> sweeps;
  std::vector<std::string> set;
  std::map<std::string, std::vector<std::string>> per_task;
};

Campaign LoadCampaign(const std::string& path);

// Every run, in a stable order: the unperturbed runs, then each sweep's in file order (within each,
// axes in id order, values as listed).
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
