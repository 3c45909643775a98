#include "launcher/campaign.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>

#include "launcher/run_commands.h"
#include "model/model.h"
#include "scenario/scenario.h"

namespace hbmpc::launcher {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void Fail(const std::string& source, const std::string& key, const std::string& what) {
  throw CampaignError(source + ": key '" + key + "': " + what);
}

std::string Scalar(const YAML::Node& node, const std::string& source, const std::string& key) {
  if (!node.IsScalar()) Fail(source, key, "expected a single value (a string or a number)");
  return node.as<std::string>();
}

// A set value as `--set` reads it: a scalar as written, a list or map as flow YAML
// (`random_pushes.every: [4, 8]` becomes `random_pushes.every=[4, 8]`), null as `~` (a section
// dropped: `planner_model: ~` plans on the shipped scene whatever the base says).
std::string SetValue(const YAML::Node& node, const std::string& source, const std::string& key) {
  if (node.IsScalar()) return node.as<std::string>();
  if (node.IsNull()) return "~";
  if (!node.IsSequence() && !node.IsMap()) Fail(source, key, "expected a value, a list or a map");
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

// key: value pairs of a map node as `key=value` overrides, in file order.
std::vector<std::string> Overrides(const YAML::Node& node, const std::string& source,
                                   const std::string& key) {
  if (!node.IsMap()) Fail(source, key, "expected a map of scenario keys to values");
  std::vector<std::string> out;
  for (const auto& entry : node) {
    const std::string name = entry.first.as<std::string>();
    out.push_back(name + "=" + SetValue(entry.second, source, key + "." + name));
  }
  return out;
}

// A non-empty list of distinct scalars.
std::vector<std::string> Values(const YAML::Node& node, const std::string& source,
                                const std::string& where) {
  if (!node.IsSequence() || node.size() == 0) {
    Fail(source, where, "expected a non-empty list of values");
  }
  std::vector<std::string> values;
  for (const auto& v : node) {
    values.push_back(Scalar(v, source, where));
    if (std::count(values.begin(), values.end(), values.back()) > 1) {
      Fail(source, where, "value '" + values.back() + "' is listed twice");
    }
  }
  return values;
}

// Ids list the axes in this order; other keys follow alphabetically, and the seed comes last so
// that a method's seeds sort together.
int AxisRank(const std::string& key) {
  static const std::vector<std::string> order = {"base", "task", "cost", "planner", "protocol"};
  const auto it = std::find(order.begin(), order.end(), key);
  if (it != order.end()) return static_cast<int>(it - order.begin());
  return key == "seed" ? 1000 : 100;
}

// A sweep's part of the id comes after every other axis but the seed.
constexpr int kSweepRank = 999;

void SortAxes(Axes* axes) {
  std::stable_sort(axes->begin(), axes->end(), [](const auto& a, const auto& b) {
    const int ra = AxisRank(a.first), rb = AxisRank(b.first);
    return ra != rb ? ra < rb : (ra == 100 && a.first < b.first);
  });
}

// `prefix` replaces the key in the id (a sweep's name); a base file is named by its stem.
std::string IdPart(const std::string& key, const std::string& value,
                   const std::string& prefix = "") {
  std::string part;
  if (!prefix.empty()) {
    part = prefix + value;
  } else if (key == "base") {
    part = fs::path(value).stem().string();
  } else {
    part = AxisRank(key) < 100 ? value : key + value;
  }
  for (char& c : part) {
    const bool plain = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_';
    if (!plain) c = '_';
  }
  return part;
}

}  // namespace

Campaign LoadCampaign(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw CampaignError(path + ": cannot read the campaign file");
  } catch (const YAML::Exception& e) {
    throw CampaignError(path + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) throw CampaignError(path + ": expected a map with name, base, axes");
  Campaign c;
  c.source = path;
  static const std::set<std::string> known = {"name", "base", "axes", "sweeps", "set", "per_task"};
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    if (!known.count(key)) {
      Fail(path, key, "unknown key; allowed: name, base, axes, sweeps, set, per_task");
    }
  }
  if (!root["name"]) Fail(path, "name", "missing (required)");
  if (!root["axes"] && !root["sweeps"]) Fail(path, "axes", "missing (required without sweeps)");
  c.name = Scalar(root["name"], path, "name");
  const fs::path dir = fs::path(path).parent_path();
  auto scenario_file = [&](const YAML::Node& node, const std::string& where) {
    const fs::path file = dir / Scalar(node, path, where);
    if (!fs::exists(file)) Fail(path, where, "no scenario file at " + file.string());
    return file;
  };
  // An axis `base` (a list of scenario files) is read like the other axes and resolved per run.
  auto read_axes = [&](const YAML::Node& axes, const std::string& where) {
    if (!axes.IsMap() || axes.size() == 0) Fail(path, where, "expected a map of key: [values]");
    Axes out;
    for (const auto& entry : axes) {
      const std::string key = entry.first.as<std::string>();
      out.emplace_back(key, Values(entry.second, path, where + "." + key));
      if (key == "base") {
        for (const auto& v : entry.second) scenario_file(v, where + ".base");
      }
    }
    SortAxes(&out);
    return out;
  };
  if (root["axes"]) c.axes = read_axes(root["axes"], "axes");
  const bool base_axis =
      std::any_of(c.axes.begin(), c.axes.end(), [](const auto& a) { return a.first == "base"; });
  if (root["base"] && base_axis) {
    Fail(path, "base",
         "given both here and as an axis; keep one (the axis gives each run its own)");
  }
  if (!root["base"] && !base_axis) Fail(path, "base", "missing (required unless axes has base)");
  if (root["base"]) {
    c.base = fs::absolute(scenario_file(root["base"], "base")).lexically_normal().string();
  }

  if (root["sweeps"]) {
    const YAML::Node sweeps = root["sweeps"];
    if (!sweeps.IsMap() || sweeps.size() == 0) {
      Fail(path, "sweeps", "expected a map of name: {key, values, nominal, set, axes}");
    }
    for (const auto& entry : sweeps) {
      Sweep sweep;
      sweep.name = entry.first.as<std::string>();
      const std::string where = "sweeps." + sweep.name;
      const bool plain = !sweep.name.empty() &&
                         std::all_of(sweep.name.begin(), sweep.name.end(), [](unsigned char ch) {
                           return std::islower(ch) || std::isdigit(ch) || ch == '_';
                         });
      if (!plain) Fail(path, where, "a sweep's name is part of run ids: use a-z, 0-9 and _");
      const YAML::Node body = entry.second;
      if (!body.IsMap()) Fail(path, where, "expected a map with key, values, nominal, set, axes");
      static const std::set<std::string> sweep_keys = {"key", "values", "nominal", "set", "axes"};
      for (const auto& field : body) {
        const std::string name = field.first.as<std::string>();
        if (!sweep_keys.count(name)) {
          Fail(path, where + "." + name, "unknown key; allowed: key, values, nominal, set, axes");
        }
      }
      if (!body["key"])
        Fail(path, where + ".key", "missing (required: the scenario key it varies)");
      if (!body["values"]) Fail(path, where + ".values", "missing (required: its magnitudes)");
      sweep.key = Scalar(body["key"], path, where + ".key");
      for (const auto& [axis, values] : c.axes) {
        if (axis == sweep.key) {
          Fail(path, where + ".key",
               "'" + sweep.key + "' is also an axis; a sweep varies its key alone (drop the axis)");
        }
      }
      sweep.values = Values(body["values"], path, where + ".values");
      if (body["nominal"]) {
        sweep.nominal = Scalar(body["nominal"], path, where + ".nominal");
        if (c.axes.empty()) {
          Fail(path, where + ".nominal",
               "needs axes: the unperturbed runs are named by their axis values (e.g. axes: "
               "{seed: [0]})");
        }
        if (std::count(sweep.values.begin(), sweep.values.end(), *sweep.nominal)) {
          Fail(path, where + ".nominal",
               "'" + *sweep.nominal +
                   "' is also in values; the unperturbed runs stand for it (drop it from values)");
        }
      }
      if (body["set"]) sweep.set = Overrides(body["set"], path, where + ".set");
      if (body["axes"]) {
        sweep.axes = read_axes(body["axes"], where + ".axes");
        std::string allowed;
        for (const auto& [axis, values] : c.axes) allowed += (allowed.empty() ? "" : ", ") + axis;
        for (const auto& [axis, values] : sweep.axes) {
          const bool common = std::any_of(c.axes.begin(), c.axes.end(),
                                          [&](const auto& a) { return a.first == axis; });
          if (!common) {
            Fail(path, where + ".axes." + axis,
                 "a sweep's axes replace the campaign's axes of the same key; allowed: " +
                     (allowed.empty() ? std::string("none (the campaign has no axes)") : allowed));
          }
        }
      }
      c.sweeps.push_back(std::move(sweep));
    }
  }
  if (root["set"]) c.set = Overrides(root["set"], path, "set");
  if (root["per_task"]) {
    if (!root["per_task"].IsMap()) Fail(path, "per_task", "expected a map of task: {key: value}");
    for (const auto& entry : root["per_task"]) {
      const std::string task = entry.first.as<std::string>();
      if (task != "stand" && task != "walk" && task != "push") {
        Fail(path, "per_task." + task, "unknown task; allowed: stand | walk | push");
      }
      c.per_task[task] = Overrides(entry.second, path, "per_task." + task);
    }
  }
  // Every run must be a valid scenario; report the first that is not. What needs the scene (the
  // plant's bodies, a cadence the clock can keep, e.g. plan_delay_steps in real time) is checked
  // too, once per scene; a scene that does not load is the run's failure, not the campaign's.
  std::set<std::string> ids;
  std::map<std::string, model::ModelPtr> scenes;
  for (const CampaignRun& run : ExpandRuns(c)) {
    if (!ids.insert(run.id).second) throw CampaignError(path + ": two runs have the id " + run.id);
    try {
      const scenario::Scenario s = scenario::LoadScenario(run.base, run.overrides);
      if (!scenes.count(s.scene)) {
        try {
          scenes[s.scene] = model::LoadModel(model::ResolveScene(s.scene));
        } catch (const std::exception&) {
          scenes[s.scene] = nullptr;
        }
      }
      if (const mjModel* scene = scenes[s.scene].get()) {
        scenario::CheckPlantFitsScene(s, scene);
        scenario::CheckDisturbancesFitScene(s, scene);
        ResolveCadence(s, scene->opt.timestep);
      }
    } catch (const scenario::ScenarioError& e) {
      throw CampaignError(path + ": run " + run.id + ": " + e.what());
    }
  }
  return c;
}

bool IsPerturbationKey(const std::string& key) {
  for (const char* prefix :
       {"plant.", "plant_randomization.", "random_pushes.", "velocity_kicks.", "sensor_noise."}) {
    if (key.rfind(prefix, 0) == 0) return true;
  }
  return key == "pushes" || key == "plan_delay_steps" || key == "plant" ||
         key == "plant_randomization" || key == "random_pushes" || key == "velocity_kicks" ||
         key == "sensor_noise";
}

namespace {

// The runs of one cross product: the axes, and a sweep's values (if any) just before the seed.
std::vector<CampaignRun> Product(const Campaign& campaign, const Axes& axes, const Sweep* sweep) {
  struct Dimension {
    std::string key, id_prefix;
    int rank;
    std::vector<std::string> values;
  };
  std::vector<Dimension> dims;
  for (const auto& [key, values] : axes) dims.push_back({key, "", AxisRank(key), values});
  if (sweep) {
    dims.push_back({sweep->key, sweep->name, kSweepRank, sweep->values});
    std::stable_sort(dims.begin(), dims.end(),
                     [](const Dimension& a, const Dimension& b) { return a.rank < b.rank; });
  }
  std::vector<CampaignRun> runs(1);
  for (const Dimension& dim : dims) {
    std::vector<CampaignRun> grown;
    for (const CampaignRun& partial : runs) {
      for (const std::string& value : dim.values) {
        CampaignRun run = partial;
        run.axis_values[dim.key] = value;
        if (!run.id.empty()) run.id += '-';
        run.id += IdPart(dim.key, value, dim.id_prefix);
        grown.push_back(run);
      }
    }
    runs = std::move(grown);
  }
  const fs::path dir = fs::path(campaign.source).parent_path();
  std::map<std::string, std::string> base_task;  // base file -> its task
  for (CampaignRun& run : runs) {
    const auto base_axis = run.axis_values.find("base");
    run.base = base_axis == run.axis_values.end()
                   ? campaign.base
                   : fs::absolute(dir / base_axis->second).lexically_normal().string();
    for (const auto& [key, value] : run.axis_values) {
      if (key == "base" || (sweep && key == sweep->key)) continue;
      run.overrides.push_back(key + "=" + value);
      if (IsPerturbationKey(key)) run.points.push_back({key, key, value});
    }
    run.overrides.insert(run.overrides.end(), campaign.set.begin(), campaign.set.end());
    // The sweep's key after the campaign's set (the more specific wins) and its own set right
    // after it, so that a section's keys (plant.payload.*, random_pushes.*) make one patch.
    if (sweep) {
      run.overrides.push_back(sweep->key + "=" + run.axis_values.at(sweep->key));
      run.overrides.insert(run.overrides.end(), sweep->set.begin(), sweep->set.end());
      run.points.push_back({sweep->name, sweep->key, run.axis_values.at(sweep->key)});
    }
    const auto task_axis = run.axis_values.find("task");
    if (!base_task.count(run.base)) base_task[run.base] = scenario::LoadScenario(run.base).task;
    const std::string task =
        task_axis != run.axis_values.end() ? task_axis->second : base_task[run.base];
    const auto extra = campaign.per_task.find(task);
    if (extra != campaign.per_task.end()) {
      run.overrides.insert(run.overrides.end(), extra->second.begin(), extra->second.end());
    }
  }
  return runs;
}

// The campaign's axes with a sweep's replacements.
Axes SweepAxes(const Campaign& campaign, const Sweep& sweep) {
  Axes axes = campaign.axes;
  for (auto& [key, values] : axes) {
    for (const auto& [replaced, new_values] : sweep.axes) {
      if (replaced == key) values = new_values;
    }
  }
  return axes;
}

}  // namespace

std::vector<CampaignRun> ExpandRuns(const Campaign& campaign) {
  const bool any_nominal = std::any_of(campaign.sweeps.begin(), campaign.sweeps.end(),
                                       [](const Sweep& s) { return s.nominal.has_value(); });
  std::vector<CampaignRun> runs;
  if (campaign.sweeps.empty() || any_nominal) {
    runs = Product(campaign, campaign.axes, nullptr);
  }
  // An unperturbed run stands at the nominal of every sweep whose (replaced) axes include it.
  for (const Sweep& sweep : campaign.sweeps) {
    if (!sweep.nominal) continue;
    for (const CampaignRun& covered : Product(campaign, SweepAxes(campaign, sweep), nullptr)) {
      for (CampaignRun& run : runs) {
        if (run.id == covered.id) run.points.push_back({sweep.name, sweep.key, *sweep.nominal});
      }
    }
  }
  for (const Sweep& sweep : campaign.sweeps) {
    for (CampaignRun& run : Product(campaign, SweepAxes(campaign, sweep), &sweep)) {
      runs.push_back(std::move(run));
    }
  }
  return runs;
}

std::vector<CampaignRun> ShardRuns(const std::vector<CampaignRun>& runs, int index, int count) {
  std::vector<CampaignRun> shard;
  for (size_t i = static_cast<size_t>(index - 1); i < runs.size();
       i += static_cast<size_t>(count)) {
    shard.push_back(runs[i]);
  }
  return shard;
}

std::pair<int, int> ParseShard(const std::string& text) {
  int index = 0, count = 0;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> index >> slash >> count) || slash != '/' || !in.eof() || count < 1 || index < 1 ||
      index > count) {
    throw CampaignError("--shard '" + text + "': expected I/N with 1 <= I <= N, e.g. 1/2");
  }
  return {index, count};
}

std::vector<std::string> RunCommand(const Campaign& /*campaign*/, const CampaignRun& run,
                                    const std::string& hbmpc_path, const std::string& out_dir) {
  std::vector<std::string> argv = {hbmpc_path, "run", run.base};
  for (const std::string& o : run.overrides) {
    argv.push_back("--set");
    argv.push_back(o);
  }
  argv.push_back("--out");
  argv.push_back((fs::path(out_dir) / "runs" / run.id).string());
  argv.push_back("--quiet");
  return argv;
}

std::string ShellLine(const std::vector<std::string>& argv) {
  std::string line;
  for (const std::string& a : argv) {
    const bool plain = !a.empty() && std::all_of(a.begin(), a.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) ||
             std::string("/._-=+:,").find(c) != std::string::npos;
    });
    std::string quoted = "'";
    for (char c : a) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    if (!line.empty()) line += ' ';
    line += plain ? a : quoted + "'";
  }
  return line;
}

}  // namespace hbmpc::launcher
