#include "scenario/scenario.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <sstream>

namespace hbmpc::scenario {
namespace {

// One scenario key: how to set it from a YAML node, and what is allowed (for messages).
struct Key {
  std::string allowed;
  // prefix: the file (or the --set argument); key: the key's full name, e.g.
  // planner_settings.horizon.
  std::function<void(Scenario*, const YAML::Node&, const std::string& prefix,
                     const std::string& key)>
      set;
};

std::string Where(const std::string& prefix, const std::string& key) {
  return prefix + ": key '" + key + "'";
}

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw ScenarioError(where + ": " + what);
}

std::string Text(const YAML::Node& node) {
  std::ostringstream out;
  out << node;
  return out.str();
}

double Number(const YAML::Node& node, const std::string& where) {
  double value = 0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::isfinite(value)) {
    Fail(where, "'" + Text(node) + "' is not a finite number");
  }
  return value;
}

int64_t Integer(const YAML::Node& node, const std::string& where) {
  int64_t value = 0;
  if (!node.IsScalar() || !YAML::convert<int64_t>::decode(node, value)) {
    Fail(where, "'" + Text(node) + "' is not an integer");
  }
  return value;
}

Key Choice(std::string Scenario::*field, std::vector<std::string> options) {
  std::string allowed;
  for (const auto& o : options) allowed += (allowed.empty() ? "" : " | ") + o;
  return {allowed, [field, options, allowed](Scenario* s, const YAML::Node& n,
                                             const std::string& prefix, const std::string& key) {
            const std::string where = Where(prefix, key);
            if (!n.IsScalar()) Fail(where, "expected one of " + allowed);
            const std::string v = n.as<std::string>();
            if (std::find(options.begin(), options.end(), v) == options.end()) {
              Fail(where, "'" + v + "' is not one of " + allowed);
            }
            s->*field = v;
          }};
}

Key Path(std::string Scenario::*field) {
  return {"a scene name or path", [field](Scenario* s, const YAML::Node& n,
                                          const std::string& prefix, const std::string& key) {
            if (!n.IsScalar()) Fail(Where(prefix, key), "expected a scene name or path");
            s->*field = n.as<std::string>();
          }};
}

template <class T>
Key Ranged(T Scenario::*field, double lo, double hi, const std::string& allowed) {
  return {allowed,
          [=](Scenario* s, const YAML::Node& n, const std::string& prefix, const std::string& key) {
            const std::string where = Where(prefix, key);
            const double v =
                std::is_integral_v<T> ? static_cast<double>(Integer(n, where)) : Number(n, where);
            if (v < lo || v > hi) Fail(where, Text(n) + " is outside " + allowed);
            s->*field = static_cast<T>(v);
          }};
}

Key NumberMap(std::map<std::string, double> Scenario::*field) {
  return {"a map of name: number", [field](Scenario* s, const YAML::Node& n,
                                           const std::string& prefix, const std::string& key) {
            if (!n.IsMap()) Fail(Where(prefix, key), "expected a map of name: number");
            for (const auto& entry : n) {
              const std::string name = entry.first.as<std::string>();
              (s->*field)[name] = Number(entry.second, Where(prefix, key + "." + name));
            }
          }};
}

Key Schedule(std::vector<task_manager::WalkGoal> Scenario::*field) {
  const std::string allowed =
      "a list of {at: s, speed: m/s, direction: degrees}, or the text \"0:1:0,8:0.6:30\"";
  return {allowed, [field, allowed](Scenario* s, const YAML::Node& n, const std::string& prefix,
                                    const std::string& key) {
            const std::string where = Where(prefix, key);
            std::vector<task_manager::WalkGoal> schedule;
            try {
              if (n.IsScalar()) {
                schedule = task_manager::ParseWalkSchedule(n.as<std::string>());
              } else if (n.IsSequence()) {
                for (size_t i = 0; i < n.size(); ++i) {
                  const YAML::Node& e = n[i];
                  const std::string at = Where(prefix, key + "[" + std::to_string(i) + "]");
                  if (!e.IsMap()) Fail(at, "expected {at: s, speed: m/s, direction: degrees}");
                  for (const auto& field_node : e) {
                    const std::string name = field_node.first.as<std::string>();
                    if (name != "at" && name != "speed" && name != "direction") {
                      Fail(at, "unknown field '" + name + "' (allowed: at, speed, direction)");
                    }
                  }
                  if (!e["at"] || !e["speed"]) Fail(at, "needs at least 'at' and 'speed'");
                  task_manager::WalkGoal g;
                  g.from_time = Number(e["at"], at + ".at");
                  g.speed = Number(e["speed"], at + ".speed");
                  if (e["direction"]) g.direction_deg = Number(e["direction"], at + ".direction");
                  schedule.push_back(g);
                }
                // An empty list is no schedule (what ToYaml writes for one).
                if (!schedule.empty()) task_manager::ValidateWalkSchedule(schedule);
              } else {
                Fail(where, "expected " + allowed);
              }
            } catch (const std::invalid_argument& e) {
              Fail(where, e.what());
            }
            s->*field = schedule;
          }};
}

const std::map<std::string, Key>& Keys() {
  static const std::map<std::string, Key> keys = {
      {"task", Choice(&Scenario::task, {"stand", "walk", "push"})},
      {"scene", Path(&Scenario::scene)},
      {"protocol", Choice(&Scenario::protocol, {"humanoidbench", "paper", "extended"})},
      {"episode_seconds",
       Ranged(&Scenario::episode_seconds, 0, 1e6, "[0, 1e6] s (0: the protocol's)")},
      {"physics_steps_per_reward",
       Ranged(&Scenario::physics_steps_per_reward, 0, 1e6, "[0, 1e6] (0: the protocol's)")},
      {"reward_variant", Choice(&Scenario::reward_variant, {"humanoidbench", "mjpc_port"})},
      {"planner", Choice(&Scenario::planner, {"ilqg", "sampling", "scripted"})},
      {"planner_settings", NumberMap(&Scenario::planner_settings)},
      {"cost", Choice(&Scenario::cost, {"shaped", "hb"})},
      {"cost_parameters", NumberMap(&Scenario::cost_parameters)},
      {"clock", Choice(&Scenario::clock, {"lockstep", "realtime"})},
      {"realtime_rate",
       Ranged(&Scenario::realtime_rate, 1e-3, 100, "[0.001, 100] sim s per wall s")},
      {"plan_every", Ranged(&Scenario::plan_every, 1, 1e6, "[1, 1e6] physics steps")},
      {"publish_every",
       Ranged(&Scenario::publish_every, 0, 1e6, "[0, 1e6] physics steps (0: by the clock)")},
      {"latency_compensation", Choice(&Scenario::latency_compensation, {"on", "off"})},
      {"split_iteration", Choice(&Scenario::split_iteration, {"on", "off"})},
      {"fresh_state", Choice(&Scenario::fresh_state, {"on", "off"})},
      {"iterations", Ranged(&Scenario::iterations, 1, 1e4, "[1, 10000]")},
      {"plan_delay_steps",
       Ranged(&Scenario::plan_delay_steps, 0, 1e4, "[0, 10000] physics steps (lockstep)")},
      {"threads", Ranged(&Scenario::threads, 0, 1024, "[0, 1024] (0: all hardware threads)")},
      {"seed", Ranged(&Scenario::seed, 0, 9e15, "[0, 9e15]")},
      {"reset_noise", Ranged(&Scenario::reset_noise, 0, 1, "[0, 1]")},
      {"walk_speed", Ranged(&Scenario::walk_speed, 1e-3, 10, "(0, 10] m/s")},
      {"walk_schedule", Schedule(&Scenario::walk_schedule)},
      {"timeout_seconds", Ranged(&Scenario::timeout_seconds, 0, 1e7, "[0, 1e7] s (0: none)")},
  };
  return keys;
}

std::string AllowedKeys() {
  std::string all;
  for (const auto& [name, key] : Keys()) all += (all.empty() ? "" : ", ") + name;
  return all;
}

void Apply(Scenario* s, const std::string& key, const YAML::Node& value,
           const std::string& prefix) {
  const auto it = Keys().find(key);
  if (it == Keys().end()) {
    Fail(Where(prefix, key), "unknown key (allowed: " + AllowedKeys() + ")");
  }
  it->second.set(s, value, prefix, key);
}

// Applies a scenario file's keys to *s, its `base` file's first (a path relative to the file).
void ApplyFile(Scenario* s, const std::string& path, int depth) {
  if (!std::filesystem::exists(path)) {
    throw ScenarioError(path +
                        ": no such scenario file (scenarios/ has stand.yaml, walk.yaml, "
                        "push.yaml, ...)");
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(path + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) throw ScenarioError(path + ": a scenario is a YAML map of key: value");
  if (const YAML::Node base = root["base"]) {
    if (!base.IsScalar()) Fail(Where(path, "base"), "expected the path of another scenario file");
    if (depth >= 8) Fail(Where(path, "base"), "more than 8 levels of base files (a cycle?)");
    const std::filesystem::path base_path =
        std::filesystem::path(path).parent_path() / base.as<std::string>();
    ApplyFile(s, base_path.string(), depth + 1);
  }
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    if (key != "base") Apply(s, key, entry.second, path);
  }
}

}  // namespace

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  Scenario s;
  s.source = path;
  ApplyFile(&s, path, 0);
  for (const std::string& o : overrides) {
    const size_t eq = o.find('=');
    const std::string where = "--set " + o;
    if (eq == std::string::npos || eq == 0) Fail(where, "expected key=value");
    const std::string key = o.substr(0, eq);
    const YAML::Node value = YAML::Load(o.substr(eq + 1));
    const size_t dot = key.find('.');
    const std::string head = key.substr(0, dot);
    if (dot != std::string::npos && (head == "planner_settings" || head == "cost_parameters")) {
      YAML::Node map;
      map[key.substr(dot + 1)] = value;
      Apply(&s, head, map, where);
    } else {
      Apply(&s, key, value, where);
    }
  }
  if (s.task.empty()) throw ScenarioError(path + ": key 'task' is required (stand | walk | push)");
  if (s.scene.empty()) s.scene = s.task;
  if (!s.walk_schedule.empty()) {
    const std::string where = path + ": key 'walk_schedule'";
    if (s.task != "walk") Fail(where, "only task walk has walk goals (task is " + s.task + ")");
    if (s.protocol != "extended") {
      Fail(where, "goals that change need protocol: extended (HumanoidBench's Walk has one goal)");
    }
    for (const char* owned : {"goal.speed", "goal.direction"}) {
      if (s.cost_parameters.count(owned)) {
        Fail(where, std::string("the schedule sets the planner's ") + owned +
                        "; remove cost_parameters." + owned +
                        " (goal.speed_offset aims above the scheduled speed)");
      }
    }
  }
  return s;
}

std::string ToYaml(const Scenario& s) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "task" << YAML::Value << s.task;
  out << YAML::Key << "scene" << YAML::Value << s.scene;
  out << YAML::Key << "protocol" << YAML::Value << s.protocol;
  out << YAML::Key << "episode_seconds" << YAML::Value << s.episode_seconds;
  out << YAML::Key << "physics_steps_per_reward" << YAML::Value << s.physics_steps_per_reward;
  out << YAML::Key << "reward_variant" << YAML::Value << s.reward_variant;
  out << YAML::Key << "planner" << YAML::Value << s.planner;
  out << YAML::Key << "planner_settings" << YAML::Value << YAML::Flow << s.planner_settings;
  out << YAML::Key << "cost" << YAML::Value << s.cost;
  out << YAML::Key << "cost_parameters" << YAML::Value << YAML::Flow << s.cost_parameters;
  out << YAML::Key << "clock" << YAML::Value << s.clock;
  out << YAML::Key << "realtime_rate" << YAML::Value << s.realtime_rate;
  out << YAML::Key << "plan_every" << YAML::Value << s.plan_every;
  out << YAML::Key << "publish_every" << YAML::Value << s.publish_every;
  out << YAML::Key << "iterations" << YAML::Value << s.iterations;
  out << YAML::Key << "plan_delay_steps" << YAML::Value << s.plan_delay_steps;
  out << YAML::Key << "latency_compensation" << YAML::Value << s.latency_compensation;
  out << YAML::Key << "split_iteration" << YAML::Value << s.split_iteration;
  out << YAML::Key << "fresh_state" << YAML::Value << s.fresh_state;
  out << YAML::Key << "threads" << YAML::Value << s.threads;
  out << YAML::Key << "seed" << YAML::Value << s.seed;
  out << YAML::Key << "reset_noise" << YAML::Value << s.reset_noise;
  out << YAML::Key << "walk_speed" << YAML::Value << s.walk_speed;
  out << YAML::Key << "walk_schedule" << YAML::Value << YAML::BeginSeq;
  for (const task_manager::WalkGoal& g : s.walk_schedule) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "at" << YAML::Value << g.from_time
        << YAML::Key << "speed" << YAML::Value << g.speed << YAML::Key << "direction" << YAML::Value
        << g.direction_deg << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "timeout_seconds" << YAML::Value << s.timeout_seconds;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace hbmpc::scenario
