#include "launcher/campaign.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>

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

// key: value pairs of a map node as `key=value` overrides, in file order.
std::vector<std::string> Overrides(const YAML::Node& node, const std::string& source,
                                   const std::string& key) {
  if (!node.IsMap()) Fail(source, key, "expected a map of scenario keys to values");
  std::vector<std::string> out;
  for (const auto& entry : node) {
    const std::string name = entry.first.as<std::string>();
    out.push_back(name + "=" + Scalar(entry.second, source, key + "." + name));
  }
  return out;
}

// Ids list the axes in this order; other keys follow alphabetically, and the seed comes last so
// that a method's seeds sort together.
int AxisRank(const std::string& key) {
  static const std::vector<std::string> order = {"task", "cost", "planner", "protocol"};
  const auto it = std::find(order.begin(), order.end(), key);
  if (it != order.end()) return static_cast<int>(it - order.begin());
  return key == "seed" ? 1000 : 100;
}

std::string IdPart(const std::string& key, const std::string& value) {
  std::string part = AxisRank(key) < 100 ? value : key + value;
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
  static const std::set<std::string> known = {"name", "base", "axes", "set", "per_task"};
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    if (!known.count(key)) Fail(path, key, "unknown key; allowed: name, base, axes, set, per_task");
  }
  for (const char* required : {"name", "base", "axes"}) {
    if (!root[required]) Fail(path, required, "missing (required)");
  }
  c.name = Scalar(root["name"], path, "name");
  const fs::path base = fs::path(path).parent_path() / Scalar(root["base"], path, "base");
  if (!fs::exists(base)) Fail(path, "base", "no scenario file at " + base.string());
  c.base = fs::absolute(base).lexically_normal().string();

  const YAML::Node axes = root["axes"];
  if (!axes.IsMap() || axes.size() == 0) Fail(path, "axes", "expected a map of key: [values]");
  for (const auto& entry : axes) {
    const std::string key = entry.first.as<std::string>();
    const std::string where = "axes." + key;
    if (!entry.second.IsSequence() || entry.second.size() == 0) {
      Fail(path, where, "expected a non-empty list of values");
    }
    std::vector<std::string> values;
    for (const auto& v : entry.second) {
      values.push_back(Scalar(v, path, where));
      if (std::count(values.begin(), values.end(), values.back()) > 1) {
        Fail(path, where, "value '" + values.back() + "' is listed twice");
      }
    }
    c.axes.emplace_back(key, values);
  }
  std::stable_sort(c.axes.begin(), c.axes.end(), [](const auto& a, const auto& b) {
    const int ra = AxisRank(a.first), rb = AxisRank(b.first);
    return ra != rb ? ra < rb : (ra == 100 && a.first < b.first);
  });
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
  // Every run must be a valid scenario; report the first that is not.
  for (const CampaignRun& run : ExpandRuns(c)) {
    try {
      scenario::LoadScenario(c.base, run.overrides);
    } catch (const scenario::ScenarioError& e) {
      throw CampaignError(path + ": run " + run.id + ": " + e.what());
    }
  }
  return c;
}

std::vector<CampaignRun> ExpandRuns(const Campaign& campaign) {
  std::vector<CampaignRun> runs(1);
  for (const auto& [key, values] : campaign.axes) {
    std::vector<CampaignRun> grown;
    for (const CampaignRun& partial : runs) {
      for (const std::string& value : values) {
        CampaignRun run = partial;
        run.axis_values[key] = value;
        if (!run.id.empty()) run.id += '-';
        run.id += IdPart(key, value);
        grown.push_back(run);
      }
    }
    runs = std::move(grown);
  }
  const std::string base_task = scenario::LoadScenario(campaign.base).task;
  for (CampaignRun& run : runs) {
    for (const auto& [key, value] : run.axis_values) run.overrides.push_back(key + "=" + value);
    run.overrides.insert(run.overrides.end(), campaign.set.begin(), campaign.set.end());
    const auto task_axis = run.axis_values.find("task");
    const std::string task = task_axis != run.axis_values.end() ? task_axis->second : base_task;
    const auto extra = campaign.per_task.find(task);
    if (extra != campaign.per_task.end()) {
      run.overrides.insert(run.overrides.end(), extra->second.begin(), extra->second.end());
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

std::vector<std::string> RunCommand(const Campaign& campaign, const CampaignRun& run,
                                    const std::string& hbmpc_path, const std::string& out_dir) {
  std::vector<std::string> argv = {hbmpc_path, "run", campaign.base};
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
