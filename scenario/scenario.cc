#include "scenario/scenario.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "disturbances/spec_json.h"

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

// A YAML value as JSON, the form plant/ reads: plain scalars that read as numbers are numbers,
// quoted ones stay text.
nlohmann::json ToJson(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Scalar: {
      double number = 0;
      if (n.Tag() != "!" && YAML::convert<double>::decode(n, number)) return number;
      return n.Scalar();
    }
    case YAML::NodeType::Sequence: {
      nlohmann::json out = nlohmann::json::array();
      for (const auto& e : n) out.push_back(ToJson(e));
      return out;
    }
    case YAML::NodeType::Map: {
      nlohmann::json out = nlohmann::json::object();
      for (const auto& e : n) out[e.first.as<std::string>()] = ToJson(e.second);
      return out;
    }
    default:
      return nullptr;
  }
}

// JSON as flow YAML that ToJson reads back to the same values (numbers in nlohmann's shortest
// text that reads back as the same double).
void EmitJson(YAML::Emitter& out, const nlohmann::json& j) {
  if (j.is_null()) {
    out << YAML::Null;
  } else if (j.is_object()) {
    out << YAML::Flow << YAML::BeginMap;
    for (const auto& [name, value] : j.items()) {
      out << YAML::Key << name << YAML::Value;
      EmitJson(out, value);
    }
    out << YAML::EndMap;
  } else if (j.is_array()) {
    out << YAML::Flow << YAML::BeginSeq;
    for (const auto& value : j) EmitJson(out, value);
    out << YAML::EndSeq;
  } else if (j.is_string()) {
    out << YAML::DoubleQuoted << j.get<std::string>();
  } else {
    out << j.dump();
  }
}

// A PlantError names its key from the section down ("plant.payload.body: ..."): the scenario's
// message names the file and that key.
[[noreturn]] void FailPlant(const std::string& prefix, const std::string& section,
                            const std::string& what) {
  const size_t colon = what.find(": ");
  if (colon != std::string::npos && what.rfind(section, 0) == 0 && what.find(' ') > colon) {
    Fail(Where(prefix, what.substr(0, colon)), what.substr(colon + 2));
  }
  Fail(Where(prefix, section), what);
}

// A plant: or plant_randomization: section changes the keys it names (a JSON merge patch: null
// drops a key) and keeps the others, so that a file may add to its base's plant and --set to the
// file's; null as the whole section drops them all.
void MergePlant(Scenario* s, const std::string& section, const nlohmann::json& patch,
                const std::string& prefix) {
  const bool ranges = section == "plant_randomization";
  if (!patch.is_null() && !patch.is_object()) {
    Fail(Where(prefix, section),
         std::string("expected a map of ") + (ranges ? "key: [lo, hi]" : "key: value") +
             " (keys: friction, payload, mass_scale, servo_gain_scale, joint_damping_scale, "
             "armature_scale, push_box_mass, push_box_friction; plant/README.md)");
  }
  try {
    if (ranges) {
      nlohmann::json merged = plant::Describe(s->plant_randomization);
      merged.merge_patch(patch);
      s->plant_randomization =
          patch.is_null() ? plant::PlantRandomization{} : plant::PlantRandomizationFromJson(merged);
    } else {
      plant::PlantSpec* spec = section == "planner_model" ? &s->planner_model : &s->plant;
      nlohmann::json merged = plant::Describe(*spec);
      merged.merge_patch(patch);
      *spec = patch.is_null() ? plant::PlantSpec{} : plant::PlantSpecFromJson(merged);
    }
  } catch (const plant::PlantError& e) {
    // The library names its keys "plant.KEY"; a planner_model: section's are its own.
    FailPlant(prefix, section,
              section == "planner_model" ? plant::InSection(e.what(), section) : e.what());
  }
}

// An error of the drawn plant (plant::Draw, or a check of its result) comes from the ranges: the
// fixed keys were checked alone. The library names the spec's key ("plant.payload.body").
std::string OnTopOfPlant(const std::string& what) {
  return plant::InSection(what, "plant_randomization");
}

Key PlantSection(const std::string& section) {
  return {"a map of plant keys (plant/README.md)",
          [section](Scenario* s, const YAML::Node& n, const std::string& prefix,
                    const std::string& /*key*/) { MergePlant(s, section, ToJson(n), prefix); }};
}

// realtime_resources: {priority, cpus, lock_memory}, each a value for every process or a map of
// process (sim, planner, task_manager) to value; a map changes the processes it names.
Key RealtimeResourcesSection() {
  const std::string allowed =
      "a map of priority (none | nice:N | fifo:N), cpus (e.g. \"0,1\" or \"0-3\") and "
      "lock_memory (true | false), each one value or a map of sim, planner, task_manager";
  return {allowed, [allowed](Scenario* s, const YAML::Node& n, const std::string& prefix,
                             const std::string& key) {
            if (!n.IsMap()) Fail(Where(prefix, key), "expected " + allowed);
            const auto processes = s->realtime_resources.ByProcess();
            for (const auto& entry : n) {
              const std::string field = entry.first.as<std::string>();
              if (field != "priority" && field != "cpus" && field != "lock_memory") {
                Fail(Where(prefix, key + "." + field),
                     "unknown key (allowed: priority, cpus, lock_memory)");
              }
              auto set = [&](realtime_resources::Request* request, const YAML::Node& v,
                             const std::string& name) {
                const std::string where = Where(prefix, name);
                if (!v.IsScalar()) Fail(where, "expected one value (" + allowed + ")");
                try {
                  if (field == "priority") {
                    request->priority =
                        realtime_resources::ParsePriority(v.as<std::string>(), where);
                  } else if (field == "cpus") {
                    const std::string text = v.as<std::string>();
                    request->cpus = text.empty() ? std::vector<int>{}
                                                 : realtime_resources::ParseCpuList(text, where);
                  } else if (!YAML::convert<bool>::decode(v, request->lock_memory)) {
                    Fail(where, "'" + Text(v) + "' is not true or false");
                  }
                } catch (const std::invalid_argument& e) {
                  throw ScenarioError(e.what());
                }
              };
              const std::string name = key + "." + field;
              if (!entry.second.IsMap()) {
                for (const auto& [process, request] : processes) set(request, entry.second, name);
                continue;
              }
              for (const auto& per : entry.second) {
                const std::string process = per.first.as<std::string>();
                const auto it = std::find_if(processes.begin(), processes.end(),
                                             [&](const auto& p) { return p.first == process; });
                if (it == processes.end()) {
                  Fail(Where(prefix, name + "." + process),
                       "unknown process (allowed: sim, planner, task_manager)");
                }
                set(it->second, per.second, name + "." + process);
              }
            }
          }};
}

bool IsDisturbanceSection(const std::string& name) {
  return name == "pushes" || name == "random_pushes" || name == "velocity_kicks";
}

// A random_pushes: or velocity_kicks: section changes the keys it names (a JSON merge patch, as
// plant:) and keeps the others; pushes: is a list and replaced whole; null drops the section.
void MergeDisturbances(Scenario* s, const std::string& section, const nlohmann::json& patch,
                       const std::string& prefix) {
  nlohmann::json merged = disturbances::Describe(s->disturbances);
  if (section == "pushes") {
    if (!patch.is_null() && !patch.is_array()) {
      Fail(Where(prefix, section),
           "expected a list of {at, body, force, duration} (disturbances/README.md), e.g. "
           "[{at: 6, body: pelvis, force: [0, 150, 0], duration: 0.1}]");
    }
    merged[section] = patch;
  } else {
    if (!patch.is_null() && !patch.is_object()) {
      Fail(Where(prefix, section),
           section == "random_pushes"
               ? "expected a map {every: [lo, hi], impulse, duration, body, start} "
                 "(disturbances/README.md)"
               : "expected a map {every: [lo, hi], max_dv_xy, max_dv_z, body, start} "
                 "(disturbances/README.md)");
    }
    merged[section].merge_patch(patch);
  }
  try {
    s->disturbances = disturbances::DisturbanceSpecFromJson(merged);
  } catch (const disturbances::DisturbanceError& e) {
    FailPlant(prefix, section, e.what());
  }
}

Key DisturbanceSection(const std::string& section) {
  return {
      "disturbances (disturbances/README.md)",
      [section](Scenario* s, const YAML::Node& n, const std::string& prefix,
                const std::string& /*key*/) { MergeDisturbances(s, section, ToJson(n), prefix); }};
}

// sensor_noise: off | default | a map of keys, which changes the keys it names (of the value so
// far, or of the defaults) and keeps the others; null drops it (no sensor messages).
void MergeSensorNoise(Scenario* s, const nlohmann::json& patch, const std::string& prefix) {
  if (patch.is_null()) {
    s->sensor_noise.reset();
    return;
  }
  try {
    s->sensor_noise =
        sensors::NoiseSpecFromJson(patch, s->sensor_noise.value_or(sensors::NoiseSpec{}));
  } catch (const sensors::NoiseError& e) {
    FailPlant(prefix, "sensor_noise", e.what());
  }
}

Key SensorNoiseSection() {
  return {"off | default | a map of sensor noise keys (sensors/README.md)",
          [](Scenario* s, const YAML::Node& n, const std::string& prefix,
             const std::string& /*key*/) { MergeSensorNoise(s, ToJson(n), prefix); }};
}

bool IsPlantSection(const std::string& name) {
  return name == "plant" || name == "plant_randomization" || name == "planner_model";
}

// The sections whose keys --set may name one at a time (plant.friction, random_pushes.impulse).
bool IsMergedSection(const std::string& name) {
  return IsPlantSection(name) || name == "random_pushes" || name == "velocity_kicks" ||
         name == "sensor_noise";
}

void MergeSection(Scenario* s, const std::string& section, const nlohmann::json& patch,
                  const std::string& prefix) {
  if (IsDisturbanceSection(section)) return MergeDisturbances(s, section, patch, prefix);
  if (section == "sensor_noise") return MergeSensorNoise(s, patch, prefix);
  MergePlant(s, section, patch, prefix);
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
      {"state_source", Choice(&Scenario::state_source, {"truth", "estimator"})},
      {"iterations", Ranged(&Scenario::iterations, 1, 1e4, "[1, 10000]")},
      {"plan_delay_steps",
       Ranged(&Scenario::plan_delay_steps, 0, 1e4, "[0, 10000] physics steps (lockstep)")},
      {"threads", Ranged(&Scenario::threads, 0, 1024, "[0, 1024] (0: all hardware threads)")},
      {"seed", Ranged(&Scenario::seed, 0, 9e15, "[0, 9e15]")},
      {"reset_noise", Ranged(&Scenario::reset_noise, 0, 1, "[0, 1]")},
      {"walk_speed", Ranged(&Scenario::walk_speed, 1e-3, 10, "(0, 10] m/s")},
      {"walk_schedule", Schedule(&Scenario::walk_schedule)},
      {"timeout_seconds", Ranged(&Scenario::timeout_seconds, 0, 1e7, "[0, 1e7] s (0: none)")},
      {"plant", PlantSection("plant")},
      {"plant_randomization", PlantSection("plant_randomization")},
      {"planner_model", PlantSection("planner_model")},
      {"realtime_resources", RealtimeResourcesSection()},
      {"plan_budget_ms",
       Ranged(&Scenario::plan_budget_ms, 0, 1e4, "[0, 10000] ms (0: off; realtime only)")},
      {"pushes", DisturbanceSection("pushes")},
      {"random_pushes", DisturbanceSection("random_pushes")},
      {"velocity_kicks", DisturbanceSection("velocity_kicks")},
      {"sensor_noise", SensorNoiseSection()},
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
  // Consecutive plant.* (or plant_randomization.*, random_pushes.*, ...) overrides make one patch,
  // so that a payload's keys may come one --set at a time (a body alone is not yet a payload).
  std::string section_head, section_where;
  nlohmann::json section_patch;
  auto flush_section = [&] {
    if (!section_head.empty()) MergeSection(&s, section_head, section_patch, section_where);
    section_head.clear();
  };
  for (const std::string& o : overrides) {
    const size_t eq = o.find('=');
    const std::string where = "--set " + o;
    if (eq == std::string::npos || eq == 0) Fail(where, "expected key=value");
    const std::string key = o.substr(0, eq);
    const YAML::Node value = YAML::Load(o.substr(eq + 1));
    const size_t dot = key.find('.');
    const std::string head = key.substr(0, dot);
    if (head != section_head || dot == std::string::npos) flush_section();
    if (dot != std::string::npos && head == "pushes") {
      Fail(where,
           "pushes is a list: set it whole, e.g. --set 'pushes=[{at: 6, body: pelvis, "
           "force: [0, 150, 0], duration: 0.1}]'");
    }
    if (dot != std::string::npos && IsMergedSection(head)) {
      if (section_head.empty()) {
        section_head = head;
        section_where = where;
        section_patch = nlohmann::json::object();
      } else {
        section_where += " " + where;
      }
      nlohmann::json* at = &section_patch;
      for (size_t from = dot + 1;;) {
        const size_t next = key.find('.', from);
        const std::string part = key.substr(from, next - from);
        if (part.empty()) Fail(where, "expected " + head + ".KEY[.SUBKEY]=value");
        if (!at->is_object()) *at = nlohmann::json::object();
        at = &(*at)[part];
        if (next == std::string::npos) break;
        from = next + 1;
      }
      *at = ToJson(value);
    } else if (dot != std::string::npos &&
               (head == "planner_settings" || head == "cost_parameters")) {
      YAML::Node map;
      map[key.substr(dot + 1)] = value;
      Apply(&s, head, map, where);
    } else if (dot != std::string::npos && head == "realtime_resources") {
      // realtime_resources.FIELD[.PROCESS]=value
      const std::string rest = key.substr(dot + 1);
      const size_t dot2 = rest.find('.');
      YAML::Node map;
      if (dot2 == std::string::npos) {
        map[rest] = value;
      } else {
        map[rest.substr(0, dot2)][rest.substr(dot2 + 1)] = value;
      }
      Apply(&s, head, map, where);
    } else {
      Apply(&s, key, value, where);
    }
  }
  flush_section();
  // The ranges drawn on top of the fixed keys must make a plant too (a servo group ranged while
  // an overlapping one is fixed does not); what needs the scene is CheckPlantFitsScene's.
  try {
    DrawnPlant(s);
  } catch (const plant::PlantError& e) {
    FailPlant(path, "plant_randomization", OnTopOfPlant(e.what()));
  }
  if (s.task.empty()) throw ScenarioError(path + ": key 'task' is required (stand | walk | push)");
  if (s.scene.empty()) s.scene = s.task;
  if (s.plan_budget_ms > 0 && (s.clock != "realtime" || s.planner == "scripted")) {
    Fail(path + ": key 'plan_budget_ms'",
         "degrades a realtime planner's iterations, so it needs clock realtime and planner ilqg "
         "or sampling (got clock " +
             s.clock + ", planner " + s.planner + "); set it to 0");
  }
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
  out << YAML::Key << "state_source" << YAML::Value << s.state_source;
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
  out << YAML::Key << "plant" << YAML::Value;
  EmitJson(out, plant::Describe(s.plant));
  out << YAML::Key << "plant_randomization" << YAML::Value;
  EmitJson(out, plant::Describe(s.plant_randomization));
  out << YAML::Key << "planner_model" << YAML::Value;
  EmitJson(out, plant::Describe(s.planner_model));
  out << YAML::Key << "realtime_resources" << YAML::Value << YAML::BeginMap;
  const auto processes = s.realtime_resources.ByProcess();
  for (const char* field : {"priority", "cpus", "lock_memory"}) {
    out << YAML::Key << field << YAML::Value << YAML::Flow << YAML::BeginMap;
    for (const auto& [process, q] : processes) {
      out << YAML::Key << process << YAML::Value;
      if (field == std::string("priority")) out << realtime_resources::ToString(q->priority);
      if (field == std::string("cpus")) out << realtime_resources::FormatCpuList(q->cpus);
      if (field == std::string("lock_memory")) out << q->lock_memory;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::Key << "plan_budget_ms" << YAML::Value << s.plan_budget_ms;
  const nlohmann::json disturbances = disturbances::Describe(s.disturbances);
  for (const char* section : {"pushes", "random_pushes", "velocity_kicks"}) {
    out << YAML::Key << section << YAML::Value;
    EmitJson(out, disturbances[section]);
  }
  // Only when set: absent means no sensor messages, which a file says by leaving the key out.
  if (s.sensor_noise) {
    out << YAML::Key << "sensor_noise" << YAML::Value;
    EmitJson(out, sensors::Describe(*s.sensor_noise));
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

void CheckPlantFitsScene(const Scenario& s, const mjModel* scene) {
  try {
    plant::ValidatePlantSpec(s.plant, scene);
  } catch (const plant::PlantError& e) {
    FailPlant(s.source, "plant", e.what());
  }
  // What the ranges need of the model (their payload body, their servo groups, the box) is the
  // same for every seed; the drawn values are within ranges LoadScenario checked.
  try {
    plant::ValidatePlantSpec(DrawnPlant(s), scene);
  } catch (const plant::PlantError& e) {
    FailPlant(s.source, "plant_randomization", OnTopOfPlant(e.what()));
  }
  try {
    plant::ValidatePlantSpec(s.planner_model, scene);
  } catch (const plant::PlantError& e) {
    FailPlant(s.source, "planner_model", plant::InSection(e.what(), "planner_model"));
  }
}

void CheckCpusFitThisMachine(const Scenario& s) {
  const std::vector<int> allowed = realtime_resources::AllowedCpus();
  for (const auto& [process, request] : s.realtime_resources.ByProcess()) {
    try {
      realtime_resources::CheckCpusAllowed(
          request->cpus, allowed,
          Where(s.source, std::string("realtime_resources.cpus.") + process));
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(e.what());
    }
  }
}

void CheckDisturbancesFitScene(const Scenario& s, const mjModel* scene) {
  if (s.disturbances.IsEmpty()) return;
  try {
    disturbances::Validate(s.disturbances, scene);
  } catch (const disturbances::DisturbanceError& e) {
    const std::string what = e.what();
    const std::string section = what.substr(0, what.find_first_of(".[:"));
    FailPlant(s.source, IsDisturbanceSection(section) ? section : "pushes", what);
  }
}

plant::PlantSpec DrawnPlant(const Scenario& s) {
  return plant::Draw(s.plant_randomization, static_cast<uint64_t>(s.seed), s.plant);
}

}  // namespace hbmpc::scenario
