#include "disturbances/spec_json.h"

#include <algorithm>
#include <string>
#include <vector>

namespace hbmpc::disturbances {
namespace {

using nlohmann::json;

void OnlyKeys(const json& j, const std::string& key, const std::vector<std::string>& allowed) {
  if (!j.is_object()) throw DisturbanceError(key + ": expected an object, got " + j.dump());
  for (const auto& [name, value] : j.items()) {
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw DisturbanceError(key + "." + name + ": unknown key; allowed: " + list);
    }
  }
}

bool Present(const json& j, const char* name) { return j.contains(name) && !j[name].is_null(); }

double Number(const json& j, const std::string& key) {
  if (!j.is_number()) throw DisturbanceError(key + ": expected a number, got " + j.dump());
  return j.get<double>();
}

std::string Name(const json& j, const std::string& key) {
  if (!j.is_string()) throw DisturbanceError(key + ": expected a body name, got " + j.dump());
  return j.get<std::string>();
}

Interval Every(const json& j, const std::string& key) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number()) {
    throw DisturbanceError(key + ": expected [lo, hi] (s), got " + j.dump());
  }
  return {j[0].get<double>(), j[1].get<double>()};
}

std::array<double, 3> Vector(const json& j, const std::string& key) {
  if (!j.is_array() || j.size() != 3) {
    throw DisturbanceError(key + ": expected [x, y, z], got " + j.dump());
  }
  return {Number(j[0], key), Number(j[1], key), Number(j[2], key)};
}

}  // namespace

json Describe(const DisturbanceSpec& spec) {
  json j;
  j["pushes"] = json::array();
  for (const ScheduledPush& p : spec.pushes) {
    j["pushes"].push_back({{"at", p.at},
                           {"body", p.body},
                           {"force", {p.force[0], p.force[1], p.force[2]}},
                           {"duration", p.duration}});
  }
  if (spec.random_pushes) {
    const RandomPushes& r = *spec.random_pushes;
    j["random_pushes"] = {{"every", {r.every.lo, r.every.hi}},
                          {"impulse", r.impulse},
                          {"duration", r.duration},
                          {"body", r.body},
                          {"start", r.start}};
  } else {
    j["random_pushes"] = nullptr;
  }
  if (spec.velocity_kicks) {
    const VelocityKicks& k = *spec.velocity_kicks;
    j["velocity_kicks"] = {{"every", {k.every.lo, k.every.hi}},
                           {"max_dv_xy", k.max_dv_xy},
                           {"max_dv_z", k.max_dv_z},
                           {"body", k.body},
                           {"start", k.start}};
  } else {
    j["velocity_kicks"] = nullptr;
  }
  return j;
}

DisturbanceSpec DisturbanceSpecFromJson(const json& j) {
  OnlyKeys(j, "disturbances", {"pushes", "random_pushes", "velocity_kicks"});
  DisturbanceSpec spec;
  if (Present(j, "pushes")) {
    if (!j["pushes"].is_array()) {
      throw DisturbanceError("pushes: expected a list of {at, body, force, duration}");
    }
    for (size_t i = 0; i < j["pushes"].size(); ++i) {
      const json& p = j["pushes"][i];
      const std::string key = "pushes[" + std::to_string(i) + "]";
      OnlyKeys(p, key, {"at", "body", "force", "duration"});
      for (const char* required : {"at", "force"}) {
        if (!Present(p, required)) throw DisturbanceError(key + "." + required + ": missing");
      }
      ScheduledPush push;
      push.at = Number(p["at"], key + ".at");
      push.force = Vector(p["force"], key + ".force");
      if (Present(p, "body")) push.body = Name(p["body"], key + ".body");
      if (Present(p, "duration")) push.duration = Number(p["duration"], key + ".duration");
      spec.pushes.push_back(push);
    }
  }
  if (Present(j, "random_pushes")) {
    const json& r = j["random_pushes"];
    OnlyKeys(r, "random_pushes", {"every", "impulse", "duration", "body", "start"});
    for (const char* required : {"every", "impulse"}) {
      if (!Present(r, required))
        throw DisturbanceError(std::string("random_pushes.") + required + ": missing");
    }
    RandomPushes value;
    value.every = Every(r["every"], "random_pushes.every");
    value.impulse = Number(r["impulse"], "random_pushes.impulse");
    if (Present(r, "duration")) value.duration = Number(r["duration"], "random_pushes.duration");
    if (Present(r, "body")) value.body = Name(r["body"], "random_pushes.body");
    if (Present(r, "start")) value.start = Number(r["start"], "random_pushes.start");
    spec.random_pushes = value;
  }
  if (Present(j, "velocity_kicks")) {
    const json& k = j["velocity_kicks"];
    OnlyKeys(k, "velocity_kicks", {"every", "max_dv_xy", "max_dv_z", "body", "start"});
    for (const char* required : {"every", "max_dv_xy"}) {
      if (!Present(k, required))
        throw DisturbanceError(std::string("velocity_kicks.") + required + ": missing");
    }
    VelocityKicks value;
    value.every = Every(k["every"], "velocity_kicks.every");
    value.max_dv_xy = Number(k["max_dv_xy"], "velocity_kicks.max_dv_xy");
    if (Present(k, "max_dv_z")) value.max_dv_z = Number(k["max_dv_z"], "velocity_kicks.max_dv_z");
    if (Present(k, "body")) value.body = Name(k["body"], "velocity_kicks.body");
    if (Present(k, "start")) value.start = Number(k["start"], "velocity_kicks.start");
    spec.velocity_kicks = value;
  }
  Validate(spec);
  return spec;
}

}  // namespace hbmpc::disturbances
